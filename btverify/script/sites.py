"""Where BT.CPP v4 scripts appear in a tree.

Scripts are the `code` port of Script and ScriptCondition, the `if` port of Precondition,
and every pre/post-condition attribute (`_skipIf`, `_post`, ...). v3 files have none.
"""

from __future__ import annotations

from typing import Iterator

from btverify.document import Node

SCRIPT_PORTS = {"Script": "code", "ScriptCondition": "code", "Precondition": "if"}
"""Builtin ID -> the port whose value is a script."""


def scripts_of(node: Node, node_id: str, version: int) -> Iterator[tuple[str, str]]:
    """(attribute, script text) for every script attribute of `node`."""
    if version != 4:
        return
    port_name = SCRIPT_PORTS.get(node_id)
    if port_name is not None:
        text = node.port(port_name)
        if text is not None:
            yield port_name, text
    yield from node.conditions
