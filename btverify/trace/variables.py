"""What the state names of a trace stand for: the compiled tree's `VariableTable`.

A trace names its variables as the compiler does (`btverify.compiler.variables`); their
meaning is never read back from the names. A trace built by `check` carries the table of
the compilation it was found on (`Trace.meanings`); a trace read from a file gets the
table of its tree compiled again from the recorded copies (`variables_of`), with every
observation a property could have declared (`Compilation.possible`).
"""

from __future__ import annotations

import tempfile

from btverify.compiler import compile_tree
from btverify.compiler.variables import VariableTable
from btverify.document import Location
from btverify.errors import InputError


def compiled_variables(trace, tree, env) -> VariableTable:
    """The variables of `tree` compiled in `env`, with every possible observation; an
    InputError at `trace`'s tree when it no longer compiles."""
    try:
        return compile_tree(tree, env).possible
    except InputError as error:
        raise InputError(f"the trace does not match its tree: {error.message}",
                         Location(trace.tree, 1, 1),
                         hint="was the tree changed since the trace was written?") from None


def variables_of(trace) -> VariableTable:
    """The variables of the tree `trace` was found on, compiled from its recorded
    copies (`Trace.sources`)."""
    from btverify.trace.replay import loaded_from_copies
    with tempfile.TemporaryDirectory(prefix="btverify-trace-") as directory:
        tree, env = loaded_from_copies(trace, directory)
        return compiled_variables(trace, tree, env)
