"""Whether BehaviorTree.CPP can build a tree at all: the one place that decides it.

`creation_error(tree, env)` builds the tree on the reference executor as
`createTree(id, blackboard)` would, the root blackboard holding the spec's initial
entries (so that an entry created as `int` and used by a `std::string` port fails as it
does in BT.CPP), custom nodes built from their leaf models, or as havoc leaves when they
have none. It returns the `CreationError` the engine would throw, or None. The checks
of ports, entries and node constructors (`Timeout msec="-5"`, `LoopInt queue="1;;2"`,
`Repeat num_cycles=" 3"`, ...) are the executor's own (`btverify.executor.build` and
the nodes), so `check`, `lint` and `run` cannot disagree on them.

`refuse_uncreatable(tree, env)` is the same as an `InputError` at the XML location of the
node that fails: a tree the engine refuses to build has no behaviour to verify.
"""

from __future__ import annotations

from btverify.document import NodeKind
from btverify.errors import InputError
from btverify.executor import BUILTIN_NODES, Blackboard, CreationError, Executor
from btverify.instance import InstanceTree
from btverify.leafmodels import ScriptedOracle, initial_world, model_leaves
from btverify.spec.model import Environment


def creation_error(tree: InstanceTree, env: Environment | None = None) -> CreationError | None:
    """The error `createTree` throws for `tree` (None: it builds); without `env`, an
    empty root blackboard and havoc leaves for every custom node."""
    env = env if env is not None else _NO_SPEC
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    custom = sorted({inst.id for inst in tree.nodes
                     if inst.id not in BUILTIN_NODES and inst.kind is not NodeKind.SUBTREE})
    leaves = model_leaves(env, initial_world(env), ScriptedOracle([], {}), custom)
    try:
        Executor(tree, leaves, blackboard=board)
    except CreationError as error:
        return error
    return None


_NO_SPEC = Environment(path="", tree=None, main_tree=None, tick_period_ms=100,
                       blackboard={}, blackboard_domains={}, sensors={}, world={}, leaves={},
                       assumptions={}, properties={})


def refuse_uncreatable(tree: InstanceTree, env: Environment | None = None) -> None:
    error = creation_error(tree, env)
    if error is None:
        return
    where = f" (node {error.path})" if error.path else ""
    raise InputError(f"BehaviorTree.CPP cannot build this tree: {error.message}{where}",
                     error.location or tree.root.node.location,
                     hint="createTree() throws here, so nothing runs; fix the XML (or the "
                          "spec's initial blackboard) first")
