"""Building an `Executor` from XML text, for the executor's unit tests."""

from __future__ import annotations

from btverify.executor import Blackboard, Clock, Executor, LeafFactory, scripted_leaves
from btverify.expand import expand
from btverify.loader import load


def executor_for(tmp_path, xml: str, leaves: LeafFactory | dict | None = None,
                 blackboard: dict | None = None, clock: Clock | None = None) -> Executor:
    path = tmp_path / "tree.xml"
    path.write_text(xml)
    board = Blackboard()
    for key, value in (blackboard or {}).items():
        board.set(key, value)
    factory = scripted_leaves(leaves) if isinstance(leaves, dict) else leaves
    return Executor(expand(load(str(path), force_version=4)), factory, clock, board)


def tree(body: str, *subtrees: str) -> str:
    """A v4 document whose main tree is `body` (one element per line is up to you)."""
    extra = "".join(subtrees)
    return (f'<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'<BehaviorTree ID="Main">\n{body}\n</BehaviorTree>\n{extra}</root>\n')
