"""Variables are typed: what a variable stands for is its descriptor, never its name.

Names (`status.3`, `bb.2.goal`, `obs.ticked.5`, `choice.4#2`) are made from descriptors
(`btverify.compiler.variables`) for display and trace files; a consumer asks the
compilation's `VariableTable`. The first test reads the package's source for code that
takes a variable name apart; the others pin down the descriptors and the table.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from btverify.compiler import compile_tree
from btverify.compiler.variables import (
    Choice, Entry, EntryPresence, ErrorFlag, Internal, NodeEvent, NodeMemory, NodeReturned,
    NodeStatus, PortWrite, SensorObserved, SensorSample, VariableTable, World,
)
from btverify.expand import expand
from btverify.loader import load
from btverify.spec.load import load as load_spec

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "btverify"
HEADS = "bb|status|obs|world|sensor|presence|choice|write|prev|error|held|declared"
VARIABLE_ONLY_HEADS = "bb|status|obs|presence|choice|write|prev|error|held|declared"
NAME_PARSING = [
    re.compile(r"parse_state_name|StateName"),
    re.compile(r"\b(name|var|variable|\w+_name|\w+\.name)\.(r?partition|r?split|count|find|"
               rf"index)\(\"[.#]\"\)"),
    re.compile(r"\b(name|var|variable|\w+_name|\w+\.name)\.(startswith|removeprefix)\("
               rf"\"({HEADS})[.#]\"\)"),
    re.compile(rf"\[len\(\"({VARIABLE_ONLY_HEADS})\.\"\):\]"),
    re.compile(rf"\.(startswith|removeprefix|partition)\(\"({VARIABLE_ONLY_HEADS})[.#]\"\)"),
]
"""Taking a variable name apart: splitting something named as a name at its dots or
`#`, testing it for a head, cutting or testing for a head only variable names have
(`sensor.` and `world.` also begin names of the script language, which the script
compiler reads from its own keys)."""


def name_parsing(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines()
            if any(pattern.search(line) for pattern in NAME_PARSING)]


def test_the_search_finds_the_ways_names_were_parsed():
    assert name_parsing('head, _, rest = name.partition(".")')
    assert name_parsing('if var.name.startswith("bb.") and var.name.count(".") == 1:')
    assert name_parsing('suffix = variable_name(entry)[len("bb."):]')
    assert name_parsing('site = name[len("write."):].split("#")[0]')
    assert name_parsing('kind = parse_state_name(name).kind')
    assert name_parsing('if name.startswith("world."):')
    assert not name_parsing('if key.startswith("sensor."):')
    assert not name_parsing('return self.world(key[len("world."):], where)')
    assert not name_parsing('if p.name.endswith(".toml")')
    assert not name_parsing('whole, _, fraction = digits.partition(".")')


def test_no_variable_name_is_parsed_in_the_package():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        found += [f"{path.relative_to(ROOT)}: {line}"
                  for line in name_parsing(path.read_text(encoding="utf-8"))]
    assert not found, "variable names taken apart:\n" + "\n".join(found)


def test_names_are_rendered_from_descriptors():
    assert NodeStatus(3).name == "status.3"
    assert NodeMemory(3, "index").name == "index.3"
    assert NodeEvent(5, "halted").name == "obs.halted.5"
    assert NodeReturned(5).name == "obs.returned.5"
    assert Entry(0, "goal").name == "bb.goal" and Entry(7, "goal").name == "bb.7.goal"
    assert EntryPresence(7, "goal").name == "presence.7.goal"
    assert World("mode").name == "world.mode"
    assert SensorSample("face").name == "sensor.face"
    assert SensorObserved("face").name == "obs.sensor.face"
    assert ErrorFlag().name == "error" and ErrorFlag("range").name == "error.range"
    assert Choice(4).name == "choice.4" and Choice(4, index=2).name == "choice.4#2"
    assert PortWrite(4, "out", index=3).name == "write.4.out#3"
    assert Internal("unknown", index=2).name == "unknown#2"


def test_an_unknown_event_is_refused():
    with pytest.raises(ValueError):
        NodeEvent(1, "finished")


def test_the_executor_observes_every_event_kind_the_compiler_declares(tmp_path):
    from btverify.compiler.variables import EVENT_KINDS
    from btverify.executor import EventObserver, Executor

    path = tmp_path / "tree.xml"
    path.write_text('<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M">'
                    '<AlwaysSuccess/></BehaviorTree></root>')
    observer = EventObserver(Executor(expand(load(str(path)))))
    assert all(isinstance(getattr(observer, kind), set) for kind in EVENT_KINDS)


def test_descriptors_are_frozen_and_compare_by_meaning():
    assert NodeStatus(3) == NodeStatus(3) and NodeStatus(3) != NodeReturned(3)
    assert Entry(0, "a") != EntryPresence(0, "a")
    with pytest.raises(dataclasses.FrozenInstanceError):
        NodeStatus(3).uid = 4


def test_a_table_keeps_declared_and_possible_variables_apart():
    table = VariableTable.of([NodeStatus(1), Entry(0, "a")],
                             [NodeEvent(1, "ticked"), NodeStatus(1)])
    assert table["status.1"] == NodeStatus(1) and "bb.a" in table and len(table) == 2
    assert "obs.ticked.1" not in table
    assert table.meaning("obs.ticked.1") == NodeEvent(1, "ticked")
    assert table.meaning("status.1²") is None
    assert list(table) == [NodeStatus(1), Entry(0, "a")]


@pytest.fixture(scope="module")
def compiled():
    env = load_spec(ROOT / "properties" / "look_for_user.toml")
    return compile_tree(expand(load(str(ROOT / "trees" / "look_for_user.xml")), env.main_tree),
                        env)


def test_every_variable_of_a_compilation_has_its_descriptor(compiled):
    system, table = compiled.system, compiled.variables
    names = [v.name for v in system.state_vars] + [i.name for i in system.inputs]
    assert sorted(names) == sorted(v.name for v in table)
    for inst in compiled.tree.nodes:
        assert table[NodeStatus(inst.uid).name] == NodeStatus(inst.uid)
    assert any(isinstance(v, Entry) for v in table)
    assert any(isinstance(v, Choice) for v in table)
    assert not any(isinstance(v, (NodeEvent, NodeReturned, SensorObserved)) for v in table)


def test_observing_returns_another_compilation_and_leaves_this_one_alone(compiled):
    root = compiled.tree.root
    observed = compiled.observing([NodeEvent(root.uid, "ticked"), NodeReturned(root.uid)])
    assert observed is not compiled and observed.manager is compiled.manager
    assert "obs.ticked.1" in {v.name for v in observed.system.state_vars}
    assert "obs.ticked.1" not in {v.name for v in compiled.system.state_vars}
    assert observed.variables["obs.returned.1"] == NodeReturned(root.uid)
    assert compiled.needed_by([compiled.event("ticked", root)]) == (NodeEvent(root.uid, "ticked"),)
    assert observed.needed_by([observed.event("ticked", root)]) == ()
    with pytest.raises(dataclasses.FrozenInstanceError):
        compiled.system = observed.system


def test_a_sensor_a_property_observes_is_an_unguarded_input(compiled):
    name = next(iter(compiled.env.sensors))
    observed = compiled.observing([SensorObserved(name)])
    sample = next(i for i in observed.system.inputs if i.name == SensorSample(name).name)
    assert sample.guard.is_true
    assert observed.variables[sample.name] == SensorSample(name)
