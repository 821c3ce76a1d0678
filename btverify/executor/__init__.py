"""The reference executor: BehaviorTree.CPP 4.8.2's tick semantics, in Python.

Public API (everything else in this package is internal):

* `Executor(tree, leaves=None, clock=None, blackboard=None)`: build and run an
  `InstanceTree`; `.tick(mode="exactly_once"|"once") -> TickRecord`, `.halt()`,
  `.advance(ms)`, `.status(uid)`, `.blackboard(scope=0)`. Building raises
  `CreationError`; a failing step returns a record whose `error` is a `TickError`.
* `TickRecord`: root status, `events` (`StatusChange`, `Callback`) in order,
  `callbacks`, `events_before` (timers between steps), statuses by uid, root blackboard.
* `Clock`: virtual milliseconds; Delay, Timeout and Sleep use its timers.
* `Blackboard`: BT.CPP's typed blackboard with SubTree scopes.
* Custom leaves: subclass `ConditionNode`, `SyncActionNode`, `SimpleActionNode` or
  `StatefulActionNode` and register the class in a `LeafFactory` under the node ID;
  `scripted_leaves(scenario_leaves)` builds the leaves a scenario describes.
* `Status`: IDLE, RUNNING, SUCCESS, FAILURE, SKIPPED.

One node kind per module: `controls/`, `decorators/`, `actions/`; each module's
docstring states the semantics of its node and cites the BT.CPP source it follows.
"""

from btverify.executor.blackboard import Blackboard
from btverify.executor.clock import Clock
from btverify.executor.errors import CreationError, EngineError, TickError
from btverify.executor.events import Callback, StatusChange, TickRecord
from btverify.executor.executor import Executor
from btverify.executor.leaves import (
    ConditionNode, LeafFactory, SimpleActionNode, StatefulActionNode, SyncActionNode,
)
from btverify.executor.scripted import scripted_leaves
from btverify.executor.status import Status

__all__ = [
    "Blackboard", "Callback", "Clock", "ConditionNode", "CreationError", "EngineError",
    "Executor", "LeafFactory", "SimpleActionNode", "StatefulActionNode", "Status",
    "StatusChange", "SyncActionNode", "TickError", "TickRecord", "scripted_leaves",
]
