"""The builtin node classes of BT.CPP 4.8.2, by registration ID (src/bt_factory.cpp).

v3-only IDs (SequenceStar, SubTreePlus, BlackboardCheckInt, ...) are absent, as they
are from the 4.8 factory: a tree that uses them fails to build, as it does in BT.CPP.
"""

from __future__ import annotations

from types import MappingProxyType

from btverify.executor.actions.always import AlwaysFailure, AlwaysSuccess
from btverify.executor.actions.script import Script
from btverify.executor.actions.script_condition import ScriptCondition
from btverify.executor.actions.set_blackboard import SetBlackboard
from btverify.executor.actions.sleep import Sleep
from btverify.executor.actions.unset_blackboard import UnsetBlackboard
from btverify.executor.actions.was_entry_updated import WasEntryUpdated
from btverify.executor.controls.fallback import AsyncFallback, Fallback
from btverify.executor.controls.if_then_else import IfThenElse
from btverify.executor.controls.parallel import Parallel
from btverify.executor.controls.parallel_all import ParallelAll
from btverify.executor.controls.reactive_fallback import ReactiveFallback
from btverify.executor.controls.reactive_sequence import ReactiveSequence
from btverify.executor.controls.sequence import AsyncSequence, Sequence
from btverify.executor.controls.sequence_with_memory import SequenceWithMemory
from btverify.executor.controls.switch import Switch2, Switch3, Switch4, Switch5, Switch6
from btverify.executor.controls.while_do_else import WhileDoElse
from btverify.executor.decorators.delay import Delay
from btverify.executor.decorators.entry_updated import SkipUnlessUpdated, WaitValueUpdate
from btverify.executor.decorators.force_result import ForceFailure, ForceSuccess
from btverify.executor.decorators.inverter import Inverter
from btverify.executor.decorators.keep_running_until_failure import KeepRunningUntilFailure
from btverify.executor.decorators.loop import LoopBool, LoopDouble, LoopInt, LoopString
from btverify.executor.decorators.precondition import Precondition
from btverify.executor.decorators.repeat import Repeat
from btverify.executor.decorators.retry import RetryUntilSuccessful
from btverify.executor.decorators.run_once import RunOnce
from btverify.executor.decorators.subtree import SubTree
from btverify.executor.decorators.timeout import Timeout

BUILTIN_NODES = MappingProxyType({
    "AlwaysFailure": AlwaysFailure, "AlwaysSuccess": AlwaysSuccess,
    "AsyncFallback": AsyncFallback, "AsyncSequence": AsyncSequence,
    "Delay": Delay, "Fallback": Fallback, "ForceFailure": ForceFailure,
    "ForceSuccess": ForceSuccess, "IfThenElse": IfThenElse, "Inverter": Inverter,
    "KeepRunningUntilFailure": KeepRunningUntilFailure,
    "LoopBool": LoopBool, "LoopDouble": LoopDouble, "LoopInt": LoopInt,
    "LoopString": LoopString, "Parallel": Parallel, "ParallelAll": ParallelAll,
    "Precondition": Precondition, "ReactiveFallback": ReactiveFallback,
    "ReactiveSequence": ReactiveSequence, "Repeat": Repeat,
    "RetryUntilSuccessful": RetryUntilSuccessful, "RunOnce": RunOnce, "Script": Script,
    "ScriptCondition": ScriptCondition, "Sequence": Sequence,
    "SequenceWithMemory": SequenceWithMemory, "SetBlackboard": SetBlackboard,
    "SkipUnlessUpdated": SkipUnlessUpdated, "Sleep": Sleep, "SubTree": SubTree,
    "Switch2": Switch2, "Switch3": Switch3, "Switch4": Switch4, "Switch5": Switch5,
    "Switch6": Switch6, "Timeout": Timeout, "UnsetBlackboard": UnsetBlackboard,
    "WaitValueUpdate": WaitValueUpdate, "WasEntryUpdated": WasEntryUpdated,
    "WhileDoElse": WhileDoElse,
})
