"""The Nav2 packs (placeholder while the pack is built)."""

from __future__ import annotations

from functools import cache
from types import MappingProxyType
from typing import Mapping

from btverify.nodes.types import NodeType


@cache
def pack(version: int) -> Mapping[str, NodeType]:
    return MappingProxyType({})
