"""Expansion reproduces BehaviorTree.CPP 4.8.2's instantiated tree, node for node.

`tests/data/expand/NAME.xml` are conformance cases; `NAME.nodes.json` is the `nodes`
array of the golden trace the real engine recorded for them (uid, full path, ID, kind,
tree, parent, children, XML ports). Custom leaves are registered as conditions or actions
by the recording scenario; without a model btverify reads them as ACTION (see
`btverify.expand`), so a custom node's kind is compared only when the file models it.
"""

import json
from pathlib import Path

import pytest

from btverify import catalogue
from btverify.document import NodeKind
from btverify.expand import expand
from btverify.loader import load

DATA = Path(__file__).parent / "data" / "expand"
CASES = sorted(p.name[: -len(".nodes.json")] for p in DATA.glob("*.nodes.json"))


def test_cases_are_present():
    assert len(CASES) >= 60


@pytest.mark.parametrize("case", CASES)
def test_instances_match_the_engine(case):
    golden = json.loads((DATA / f"{case}.nodes.json").read_text())
    document = load(DATA / f"{case}.xml")
    tree = expand(document, golden["main_tree"])
    assert len(tree.nodes) == len(golden["nodes"])
    for instance, expected in zip(tree.nodes, golden["nodes"]):
        assert tree.by_uid(expected["uid"]) is instance
        assert instance.path == expected["path"]
        assert instance.id == expected["id"]
        assert instance.name == expected["name"]
        assert instance.tree_id == expected["tree"]
        assert [c.uid for c in instance.children] == expected["children"]
        known = (instance.kind is NodeKind.SUBTREE
                 or catalogue.builtin(instance.id, document.format_version) is not None
                 or instance.id in document.models
                 or instance.node.kind is not None)
        if known:
            assert instance.kind.value == expected["kind"]
        else:
            assert instance.kind is NodeKind.ACTION
        if document.format_version == 4:
            assert engine_ports(instance, document.format_version) == expected.get("ports", {})


def engine_ports(instance, version):
    """The ports the engine reports: the XML's, without the SubTree switch `_autoremap`,
    plus the catalogue defaults of a builtin's ports the XML leaves out."""
    ports = {k: v for k, v in instance.node.ports if k != "_autoremap"}
    spec = catalogue.builtin(instance.id, version)
    if spec is not None and instance.kind is not NodeKind.SUBTREE:
        for port in spec.ports:
            if port.default is not None and port.direction != "output":
                ports.setdefault(port.name, port.default)
    return ports


@pytest.mark.parametrize("case", CASES)
def test_parent_links_and_scopes(case):
    golden = json.loads((DATA / f"{case}.nodes.json").read_text())
    tree = expand(load(DATA / f"{case}.xml"), golden["main_tree"])
    parent_of = {c.uid: i for i in tree.nodes for c in i.children}
    for instance, expected in zip(tree.nodes, golden["nodes"]):
        parent = parent_of.get(instance.uid)
        assert (parent.uid if parent else None) == expected["parent"]
        if parent is None:
            assert instance.scope == 0
        elif parent.kind is NodeKind.SUBTREE:
            assert instance.scope == parent.uid
            assert parent.remapping is not None
        else:
            assert instance.scope == parent.scope
