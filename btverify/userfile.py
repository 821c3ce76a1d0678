"""Reading a file a user named: bounded in size, every failure an `InputError`.

`read_bytes(path, what, limit)` is how every input of btverify (trees, specs, scenarios,
traces) reaches memory. Only a regular file is read, so that a directory, a FIFO with no
writer or a device such as `/dev/zero` is refused at once instead of failing obscurely,
blocking, or filling the memory; and at most `limit` bytes are ever read, whatever the
file claims its size is. A name the operating system cannot take (a NUL character in it)
is an input error like a missing file.
"""

from __future__ import annotations

import os
import stat

from btverify.document import Location
from btverify.errors import InputError

MAX_INPUT_BYTES = 16 * 1024 * 1024
"""The default limit: far above any tree, spec, scenario or trace written by hand."""


def read_bytes(path: str | os.PathLike[str], what: str, limit: int = MAX_INPUT_BYTES,
               referenced_at: Location | None = None, hint: str | None = None,
               oversize_rule: str | None = None) -> bytes:
    """The content of the regular file `path` (a `what`: "spec file", "trace" ...).

    Errors are placed at `referenced_at` (where the name was written, for an import or
    an include) when given, else at the file itself; `hint` says what to do when the
    file cannot be opened. `oversize_rule` is the lint rule of a file over `limit`."""
    name = os.fspath(path)
    where = referenced_at or Location(name, 1)
    try:
        mode = os.stat(name).st_mode
        if stat.S_ISDIR(mode):
            raise InputError(f"cannot read {what} {name}: it is a directory", where,
                             hint=hint or f"name a {what}, not the directory holding it")
        if not stat.S_ISREG(mode):
            raise InputError(f"cannot read {what} {name}: not a regular file", where,
                             hint=hint or f"name a {what} on disk")
        with open(name, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        raise InputError(f"cannot read {what} {name}: {error.strerror}", where,
                         hint=hint) from None
    except ValueError:  # the name holds a NUL character, which no file name can
        raise InputError(f"cannot read {what} {name!r}: a file name cannot contain a NUL "
                         "character", where, hint=hint) from None
    if len(data) > limit:
        raise InputError(f"{what} {name} is larger than the {limit} bytes accepted",
                         Location(name, 1), hint="is this the right file?", rule=oversize_rule)
    return data
