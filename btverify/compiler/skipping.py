"""Which instances can return SKIPPED: a static over-approximation.

Nodes track "all children skipped" only when some child may skip, which keeps that
memory out of the state of most trees. A node may skip when it has a `_skipIf` or
`_while` attribute, when its kind returns SKIPPED by itself (RunOnce, SkipUnlessUpdated,
a Loop or Precondition configured to), or when it passes on a child's SKIPPED.
"""

from __future__ import annotations

from functools import lru_cache

from btverify.instance import Instance

_SKIPPING_KINDS = {"RunOnce", "SkipUnlessUpdated"}
_CONFIGURABLE = {"Precondition": "else", "LoopInt": "if_empty", "LoopBool": "if_empty",
                 "LoopDouble": "if_empty", "LoopString": "if_empty"}
_ABSORBING = {"KeepRunningUntilFailure", "WaitValueUpdate"}


@lru_cache(maxsize=None)
def may_skip(inst: Instance) -> bool:
    node = inst.node
    if node.condition("_skipIf") is not None or node.condition("_while") is not None:
        return True
    if inst.id in _SKIPPING_KINDS:
        return True
    port = _CONFIGURABLE.get(inst.id)
    if port is not None and (node.port(port) or "").strip() == "SKIPPED":
        return True
    if inst.id in _ABSORBING or not inst.children:
        return False
    return any(may_skip(child) for child in inst.children)
