"""BT.CPP's blackboard: entry typing, SubTree scopes, `@key`, local `unset`."""

from __future__ import annotations

import pytest

from btverify.executor import Blackboard, EngineError


def test_typed_entry_converts_numeric_strings_and_refuses_others():
    board = Blackboard()
    board.set("n", 1)
    board.set("n", "5")
    assert board.get_entry("n").value == 5
    with pytest.raises(EngineError, match=r"Can't convert string \[abc\] to integer"):
        board.set("n", "abc")
    with pytest.raises(EngineError, match=r"Previously declared type \[int\], current type \[double\]"):
        board.set("n", 2.5)


def test_string_entry_is_untyped_until_next_write():
    board = Blackboard()
    board.set("s", "text")
    board.set("s", 3)
    assert board.get_entry("s").declared == "int"
    with pytest.raises(EngineError):
        board.set("s", "again")


def test_every_write_bumps_the_sequence_id():
    board = Blackboard()
    board.set("k", 1)
    board.set("k", 1)
    assert board.get_entry("k").sequence_id == 2
    assert board.create_entry("fresh", "int").sequence_id == 0


def test_scopes_remap_autoremap_and_root_prefix():
    root = Blackboard()
    root.set("goal", "g")
    child = Blackboard(root, {"target": "goal"})
    assert child.get_entry("target") is root.get_entry("goal")
    assert child.get_entry("goal") is None
    child.set("@seen", 1)
    assert root.get_entry("seen").value == 1
    shared = Blackboard(root, autoremap=True)
    shared.set("new", 2)
    shared.set("_private", 3)
    assert root.get_entry("new").value == 2 and root.get_entry("_private") is None


def test_unset_removes_local_entries_only():
    root = Blackboard()
    root.set("k", 1)
    child = Blackboard(root, {"k": "k"})
    child.unset("k")
    assert root.get_entry("k") is not None
    root.unset("k")
    assert root.get_entry("k") is None
