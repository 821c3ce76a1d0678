"""The node registry: every entry of every pack is complete, and the BT.CPP 4.8 pack is
the real engine's factory."""

import json
from pathlib import Path

import pytest

from btverify import nodes
from btverify.compiler.context import NodeCompiler
from btverify.document import NodeKind
from btverify.executor.node import TreeNode

ENGINE_DUMP = Path(__file__).parent / "data" / "lint" / "btcpp_4.8.2_builtins.json"
ENTRIES = [(name, node_id) for name in nodes.PACKS for node_id in nodes.pack(name)]


@pytest.mark.parametrize("pack_name,node_id", ENTRIES)
def test_every_entry_has_an_executor_class_a_compiler_and_ports(pack_name, node_id):
    node_type = nodes.pack(pack_name)[node_id]
    assert node_type.id == node_id and node_type.pack == pack_name
    assert isinstance(node_type.ports, tuple)
    assert len({p.name for p in node_type.ports}) == len(node_type.ports)
    for port in node_type.ports:
        assert port.direction in ("input", "output", "inout")
    assert node_type.source
    if node_type.unsupported:
        assert node_type.executor is None and node_type.compiler is None
        assert node_id.startswith("BlackboardCheck") and pack_name == "btcpp38"
        return
    assert issubclass(node_type.executor_class(), TreeNode)
    assert isinstance(node_type.node_compiler(100), NodeCompiler)


def test_btcpp48_pack_is_the_engine_factory():
    recorded = {n["id"]: n for n in json.loads(ENGINE_DUMP.read_text())["nodes"]}
    table = nodes.pack("btcpp48")
    assert set(table) == set(recorded)
    for node_id, entry in recorded.items():
        assert table[node_id].kind is NodeKind(entry["kind"])
        assert [p.name for p in table[node_id].ports] == [p["name"] for p in entry["ports"]]
        assert [p.default for p in table[node_id].ports] == \
            [p.get("default") for p in entry["ports"]]


def test_v3_only_ids_run_as_their_successor():
    star = nodes.resolve("SequenceStar", 3)
    assert star.compiler == nodes.builtin("SequenceWithMemory", 4).compiler
    assert star.executor == nodes.builtin("SequenceWithMemory", 4).executor
    legacy = nodes.resolve("RetryUntilSuccesful", 3)
    assert legacy.kind is NodeKind.DECORATOR and legacy.replaced_by == "RetryUntilSuccessful"
    assert nodes.resolve("RetryUntilSuccesful", 4) is None
    assert nodes.resolve("SequenceStar", 4) is None


def test_the_executor_builds_builtins_of_bt_cpp_4_8_whatever_the_format():
    assert nodes.engine_type("SequenceStar", 4) is None
    assert nodes.engine_type("Sequence", 3) is nodes.builtin("Sequence", 4)


def test_the_executor_runs_a_v3_only_id_of_a_v3_file_as_the_compiler_models_it():
    star = nodes.engine_type("SequenceStar", 3)
    assert star.executor == nodes.builtin("SequenceWithMemory", 4).executor
    assert star.compiler == nodes.resolve("SequenceStar", 3).compiler
    assert nodes.engine_type("RetryUntilSuccesful", 3).replaced_by == "RetryUntilSuccessful"
    assert nodes.engine_type("BlackboardCheckInt", 3).executor is None


def test_skipping_and_outcomes_come_with_the_entry():
    assert nodes.builtin("RunOnce", 4).skipping.always
    assert nodes.builtin("Precondition", 4).skipping.port == "else"
    assert nodes.builtin("KeepRunningUntilFailure", 4).skipping.absorbs
    inverter = nodes.builtin("Inverter", 4).outcomes
    assert inverter([frozenset({"SUCCESS", "RUNNING"})]) == {"FAILURE", "RUNNING"}
    assert nodes.builtin("Sequence", 4).advances == "SUCCESS"
    assert nodes.builtin("Fallback", 4).advances == "FAILURE"
