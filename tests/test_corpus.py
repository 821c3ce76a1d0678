"""Every permissively licensed real-world tree in `tests/corpus/` loads, or is rejected with
a file:line message; expansion of what loads never fails with anything but an InputError.

The files keep their repositories' layout (`<owner>__<repo>@<ref>/<path>`), so their
`<include>`s resolve; `ATTRIBUTION.tsv` names repository, path, commit and licence of
each. The only rejections are BehaviorTree.CPP's own fixtures of invalid input, which
BehaviorTree.CPP rejects as well.
"""

import csv
from pathlib import Path

import pytest

from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load

CORPUS = Path(__file__).parent / "corpus"
ROWS = list(csv.DictReader((CORPUS / "ATTRIBUTION.tsv").open(encoding="utf-8"), delimiter="\t"))
LICENCES = ("MIT", "Apache-2.0", "BSD-3-Clause")

BTCPP = "BehaviorTree__BehaviorTree.CPP@"
REJECTED = {
    # tinyxml2 stops at `case_2="42 case_3="666"`: a name cannot start with a digit.
    BTCPP + "HEAD/tests/tests__gtest_switch.cpp__L17.xml": "xml-malformed",
    BTCPP + "3.8.8/tests/tests__gtest_switch.cpp__L11__at_3.8.8.xml": "xml-malformed",
    # A fuzzer seed, cut off in the middle of <BehaviorTree>.
    BTCPP + "HEAD/fuzzing/fuzzing__bt_fuzzer.cpp__L89.xml": "xml-malformed",
    # The regression test for a <SubTree> model without ID (BT.CPP throws).
    BTCPP + "HEAD/tests/tests__gtest_xml_null_subtree_id.cpp__L19.xml": "xml-structure",
}
EXPANSION_ERRORS = {"subtree-unknown", "subtree-port-missing", "xml-structure", "main-tree"}


def test_attribution_covers_every_file_with_a_permissive_licence():
    listed = {row["file"] for row in ROWS}
    present = {str(p.relative_to(CORPUS)) for p in CORPUS.rglob("*") if p.is_file()}
    assert present - {"ATTRIBUTION.tsv", "README.md"} == listed
    assert len(listed) >= 250
    for row in ROWS:
        assert row["licence"].startswith(LICENCES), row
        assert len(row["commit"]) == 40 and row["repo"].count("/") == 1


@pytest.mark.parametrize("name", [row["file"] for row in ROWS])
def test_loads_or_is_rejected_with_a_place(name):
    path = CORPUS / name
    try:
        document = load(path)
    except InputError as error:
        assert REJECTED.get(name) == error.rule, str(error)
        assert error.location.file == str(path) and error.location.line >= 1
        assert str(error).startswith(f"{path}:{error.location.line}:")
        return
    assert name not in REJECTED
    assert document.trees or document.models
    for note in document.notes:
        assert note.location.line >= 1 and note.message
    chosen = [document.main_tree] if document.main_tree else list(document.trees)
    for tree_id in chosen:
        try:
            tree = expand(document, tree_id)
        except InputError as error:
            assert error.rule in EXPANSION_ERRORS and error.location.line >= 1, str(error)
            continue
        assert [i.uid for i in tree.nodes] == list(range(1, len(tree.nodes) + 1))
        assert len({i.path for i in tree.nodes}) == len(tree.nodes) or _shared_paths(tree)


def _shared_paths(tree) -> bool:
    """BT.CPP paths are unique unless two siblings share a `name` (allowed, if unwise)."""
    return all(i.node.name is not None for i in tree.nodes
               if sum(j.path == i.path for j in tree.nodes) > 1)


def test_the_deepest_corpus_tree_loads_and_expands():
    name = ("verivital__behaverify@HEAD/REPRODUCIBILITY/2024_NFM/MoVe4BT_XML_Files/xml/"
            "MoVE4BT_bigger_fish_selector__1000.xml")
    tree = expand(load(CORPUS / name))
    depth, stack = 0, [(tree.root, 1)]
    while stack:
        instance, level = stack.pop()
        depth = max(depth, level)
        stack.extend((c, level + 1) for c in instance.children)
    assert len(tree.nodes) == 1253 and depth == 252
