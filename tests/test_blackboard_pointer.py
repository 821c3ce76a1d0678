"""How a port value names a blackboard entry: BT.CPP 4.8.2's `TreeNode::isBlackboardPointer`
/ `stripBlackboardPointer` / `getRemappedKey` (src/tree_node.cpp), and `createNodeFromXML`'s
own test (src/xml_parsing.cpp), read in one module, `btverify.pointer`."""

from __future__ import annotations

import pathlib
import re

import pytest

from btverify.pointer import is_pointer, pointer_key, remapped_key, skips_creation_check

PACKAGE = pathlib.Path(__file__).resolve().parent.parent / "btverify"


@pytest.mark.parametrize("text, key", [
    ("{a}", "a"),
    ("  {a}  ", "a"),          # spaces around the braces are stripped
    ("{ a }", " a "),          # spaces inside are part of the key
    ("{=}", "="),
    ("{@a}", "@a"),
    ("{{a}}", "{a}"),
    ("{}", None),              # fewer than three characters
    (" {} ", None),
    ("\t{a}", None),           # only ' ' is stripped
    ("{a", None),
    ("a}", None),
    ("a{b}", None),
    ("   ", None),
    ("", None),
])
def test_a_pointer_is_braces_around_at_least_one_character(text, key):
    assert pointer_key(text) == key
    assert is_pointer(text) is (key is not None)


def test_the_remapped_key_of_equals_is_the_port_itself():
    assert remapped_key("goal", "{=}") == "goal"
    assert remapped_key("goal", "=") == "goal"
    assert remapped_key("goal", "{target}") == "target"
    assert remapped_key("goal", "target") is None


def test_creation_takes_only_unspaced_braces_for_a_pointer():
    assert skips_creation_check("{a}")
    assert not skips_creation_check(" {a}")
    assert not skips_creation_check("{}")


def test_no_other_module_reads_braces_itself():
    pattern = re.compile(r"""startswith\("\{"\)|endswith\("\}"\)|\[0\] == "\{"|"\{" in \w""")
    readers = [str(path.relative_to(PACKAGE)) for path in PACKAGE.rglob("*.py")
               if path.name != "pointer.py" and pattern.search(path.read_text())]
    assert readers == []
