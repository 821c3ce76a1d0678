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
* `EventObserver(executor)`: which nodes the last tick ticked, started and halted, and
  what each returned (trace replay and the differential tests compare these).

For the layers that add leaves of their own (`btverify.leafmodels`: spec leaf models;
`btverify.scenario`: the conformance scenario format):

* `NodeContext` (what the builder gives a node), `BlackboardEnvironment` (what a script
  sees of a node's blackboard), `runtime_error(message)` (the `TickError` of a
  `BT::RuntimeError` thrown in a tick), `havoc_node(instance, context, oracle)` (the node
  standing for an undeclared control or decorator);
* `BUILTIN_NODES` (the builtin node IDs), `is_condition(node)`,
  `check_portless_leaf(instance)` (the creation error of a port on a leaf registered
  without ports), `check_scripted_leaves(leaves)` and `SCRIPTED_CHOICES` (the scenario's
  leaf descriptions);
* `manifest_of(document, instance)`: the ports (with their C++ types) the builder
  registers a node with, read by the compiler so that both type a port alike.

One node kind per module: `controls/`, `decorators/`, `actions/`; each module's
docstring states the semantics of its node and cites the BT.CPP source it follows.
"""

from btverify.executor.blackboard import Blackboard
from btverify.executor.build import check_portless_leaf, manifest_of
from btverify.executor.builtin_leaf import is_condition
from btverify.executor.clock import Clock
from btverify.executor.controls.havoc import havoc_node
from btverify.executor.errors import CreationError, EngineError, TickError, runtime_error
from btverify.executor.events import Callback, StatusChange, TickRecord
from btverify.executor.executor import Executor
from btverify.executor.leaves import (
    ConditionNode, LeafFactory, SimpleActionNode, StatefulActionNode, SyncActionNode,
)
from btverify.executor.node import NodeContext
from btverify.executor.observer import EventObserver
from btverify.executor.registry import BUILTIN_NODES
from btverify.executor.scripted import SCRIPTED_CHOICES, check_scripted_leaves, scripted_leaves
from btverify.executor.scripting import BlackboardEnvironment
from btverify.executor.status import Status

__all__ = [
    "BUILTIN_NODES", "Blackboard", "BlackboardEnvironment", "Callback", "Clock",
    "ConditionNode", "CreationError", "EngineError", "EventObserver", "Executor",
    "LeafFactory", "NodeContext", "SCRIPTED_CHOICES", "SimpleActionNode", "StatefulActionNode", "Status",
    "StatusChange", "SyncActionNode", "TickError", "TickRecord", "check_portless_leaf",
    "check_scripted_leaves", "havoc_node", "is_condition", "manifest_of", "runtime_error",
    "scripted_leaves",
]
