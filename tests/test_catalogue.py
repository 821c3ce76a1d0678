"""The builtin catalogue against the real engine's recorded manifests, and its invariants."""

import json
from pathlib import Path

import pytest

from btverify import catalogue
from btverify.document import NodeKind

ENGINE_DUMP = Path(__file__).parent / "data" / "lint" / "btcpp_4.8.2_builtins.json"


def engine_nodes():
    return {n["id"]: n for n in json.loads(ENGINE_DUMP.read_text())["nodes"]}


def test_v4_table_has_exactly_the_engine_builtins():
    assert set(catalogue.builtins(4)) == set(engine_nodes())


@pytest.mark.parametrize("node_id", sorted(engine_nodes()))
def test_v4_entry_matches_engine(node_id):
    recorded = engine_nodes()[node_id]
    spec = catalogue.builtin(node_id, 4)
    assert spec.kind is NodeKind(recorded["kind"])
    assert [p.name for p in spec.ports] == [p["name"] for p in recorded["ports"]]
    for ours, theirs in zip(spec.ports, recorded["ports"]):
        assert ours.direction == theirs["direction"]
        assert ours.type == theirs.get("type")
        assert ours.default == theirs.get("default")
        assert ours.description == theirs.get("description", "")


@pytest.mark.parametrize("version", catalogue.FORMAT_VERSIONS)
def test_children_counts_follow_the_kind(version):
    for spec in catalogue.builtins(version).values():
        if spec.kind in (NodeKind.ACTION, NodeKind.CONDITION):
            assert (spec.min_children, spec.max_children) == (0, 0), spec.id
        elif spec.kind in (NodeKind.DECORATOR, NodeKind.SUBTREE):
            assert (spec.min_children, spec.max_children) == (1, 1), spec.id
        elif spec.id.startswith("Switch"):
            cases = int(spec.id.removeprefix("Switch"))
            assert (spec.min_children, spec.max_children) == (cases + 1, cases + 1)
            assert catalogue.port(spec, f"case_{cases}") is not None
        elif spec.id in ("IfThenElse", "WhileDoElse"):
            assert (spec.min_children, spec.max_children) == (2, 3)
        else:
            assert spec.kind is NodeKind.CONTROL
            assert (spec.min_children, spec.max_children) == (1, None), spec.id


def test_versions_record_where_an_id_is_builtin():
    assert catalogue.builtin("Sequence", 3).versions == frozenset({3, 4})
    assert catalogue.builtin("ScriptCondition", 4).versions == frozenset({4})
    assert catalogue.builtin("SequenceStar", 3).versions == frozenset({3})
    assert catalogue.builtin("SequenceStar", 4) is None
    assert catalogue.builtin("ScriptCondition", 3) is None


def test_every_v3_only_id_names_a_v4_builtin():
    v3_only = [s for s in catalogue.builtins(3).values() if 4 not in s.versions]
    assert {s.id for s in v3_only} >= {"SequenceStar", "SubTreePlus", "BlackboardCheckInt"}
    for spec in v3_only:
        assert catalogue.builtin(spec.replaced_by, 4) is not None, spec.id
    for spec in catalogue.builtins(4).values():
        assert spec.replaced_by is None


def test_replacements_and_port_renames():
    assert catalogue.replacement("SequenceStar") == "SequenceWithMemory"
    assert catalogue.replacement("SubTreePlus") == "SubTree"
    assert catalogue.replacement("RetryUntilSuccesful") == "RetryUntilSuccessful"
    assert catalogue.replacement("Sequence") is None
    assert catalogue.renamed_port("Parallel", "success_threshold") == "success_count"
    assert catalogue.renamed_port("Parallel", "failure_threshold") == "failure_count"
    assert catalogue.renamed_port("Parallel", "success_count") is None


def test_v3_parallel_thresholds():
    spec = catalogue.builtin("Parallel", 3)
    assert catalogue.port(spec, "success_threshold").required
    assert catalogue.port(spec, "failure_threshold").default == "1"
    assert catalogue.port(spec, "success_count") is None


def test_required_ports():
    repeat = catalogue.builtin("Repeat", 4)
    assert catalogue.port(repeat, "num_cycles").required
    parallel = catalogue.builtin("Parallel", 4)
    assert not any(p.required for p in parallel.ports)
    switch = catalogue.builtin("Switch3", 4)  # a missing case never matches; no error
    assert not any(p.required for p in switch.ports)
    set_blackboard = catalogue.builtin("SetBlackboard", 4)
    assert catalogue.port(set_blackboard, "output_key").required  # an inout port


@pytest.mark.parametrize("version", catalogue.FORMAT_VERSIONS)
def test_every_entry_cites_a_btcpp_source_file(version):
    for spec in catalogue.builtins(version).values():
        assert spec.source.startswith(("src/", "include/")), spec.id
        assert spec.source.endswith((".h", ".hpp", ".cpp")), spec.id


def test_unknown_version_is_rejected():
    with pytest.raises(ValueError):
        catalogue.builtins(5)
