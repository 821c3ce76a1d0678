"""Exports of a counterexample: the Groot2 log (.btlog, BehaviorTree.CPP's FileLogger2
format) read back and compared with the trace and with the log BehaviorTree.CPP itself
writes for the same run; and the replay on BehaviorTree.CPP (`replay --engine btcpp`)."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import behaviortreepy as bt
import pytest
from lxml import etree

from btverify.cli import main
from btverify.errors import InputError
from btverify.trace import btcpp
from btverify.trace.btcpp import portless_copies
from btverify.trace.btlog import decode, write_btlog
from btverify.trace.jsonio import read_trace
from btverify.trace.replay import loaded_from_copies
from btverify.compiler.variables import NodeStatus
from btverify.trace.variables import variables_of

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "trees" / "paper" / "look_for_user.xml"
DATA = Path(__file__).resolve().parent / "data" / "robustness"


@pytest.fixture(scope="module")
def traces(tmp_path_factory) -> Path:
    """Counterexamples with their .btlog: one through a SubTree (look_for_user), a
    finite one and a lasso (patrol)."""
    folder = tmp_path_factory.mktemp("traces")
    assert main(["check", str(PAPER), "--property", "stops_for_face",
                 "--trace-dir", str(folder / "paper")]) == 1
    assert main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--property", "keeps_moving", "--property", "stops_eventually_unfair",
                 "--trace-dir", str(folder / "patrol")]) == 1
    return folder


def trace_paths(folder: Path) -> list[Path]:
    return sorted(folder.glob("*/*.json"))


def statuses_after_each_tick(log, ticks: int, period_us: int) -> list[dict[int, str]]:
    """Replaying the log's transitions: every node's status at the end of each tick."""
    current: dict[int, str] = {}
    result = []
    changes = list(log.transitions)
    for tick in range(ticks):
        while changes and changes[0].usec <= tick * period_us:
            change = changes.pop(0)
            current[change.uid] = change.status
        result.append(dict(current))
    return result


def test_check_writes_a_btlog_that_reads_back_as_the_trace(traces):
    for path in trace_paths(traces):
        trace = read_trace(str(path), variables_of)
        log = decode(path.with_suffix(".btlog").read_bytes())
        assert log.first_usec == 0
        uids = {int(e.get("_uid")) for e in etree.fromstring(log.xml).iter() if e.get("_uid")}
        assert uids == {i.uid for i in trace.instances}
        times = sorted({c.usec for c in log.transitions})
        step_us = times[1] - times[0] if len(times) > 1 else 1
        after = statuses_after_each_tick(log, len(trace.steps), step_us)
        for step, shown in zip(trace.steps, after):
            for name, status in step.state.items():
                meaning = trace.meanings[name]
                if isinstance(meaning, NodeStatus):
                    assert shown.get(meaning.uid, "IDLE") == status, (path.name, step.tick, name)


def btcpp_log(trace, ticks: int):
    """The FileLogger2 log BehaviorTree.CPP writes for the same run (leaves answering
    from the executor's recorded calls, as `replay --engine btcpp` does)."""
    with tempfile.TemporaryDirectory() as directory:
        tree, env = loaded_from_copies(trace, directory)
        calls, _, roots, kinds = btcpp._executor_run(trace, tree, env)
        leaves = btcpp._Leaves(bt, calls)
        by_id = {i.id: kinds[i.uid] for i in trace.instances if i.uid in kinds}
        copy = portless_copies(trace, os.path.join(directory, "files"),
                               btcpp._custom_ids(env, trace))
        engine_tree = btcpp._build(bt, leaves, by_id, copy, trace.main_tree,
                                   bt.Blackboard.create())
        log_path = os.path.join(directory, "run.btlog")
        logger = bt.FileLogger(engine_tree, log_path)
        btcpp._tick_all(bt, engine_tree, ticks, env.tick_period_ms, False)
        time.sleep(0.05)
        logger.flush()
        del logger
        data = Path(log_path).read_bytes()
        del engine_tree
    return decode(data)


def tree_shape(xml: str) -> list[tuple]:
    """(tag, name, _uid, ID, _fullpath) of every node element, in document order."""
    document = etree.fromstring(xml)
    return [(e.tag, e.get("name"), e.get("_uid"), e.get("ID"), e.get("_fullpath"))
            for tree in document.iter("BehaviorTree") for e in tree.iter()]


def test_our_btlog_matches_the_one_behaviortree_cpp_writes(traces):
    for path in trace_paths(traces):
        trace = read_trace(str(path))
        ours = decode(path.with_suffix(".btlog").read_bytes())
        theirs = btcpp_log(trace, len(trace.steps))
        assert tree_shape(ours.xml) == tree_shape(theirs.xml), path.name
        assert [(c.uid, c.status) for c in ours.transitions] == \
            [(c.uid, c.status) for c in theirs.transitions], path.name


def test_show_writes_a_btlog_and_never_over_a_users_file(traces, tmp_path, capsys):
    [path] = (traces / "paper").glob("*.json")
    target = tmp_path / "out.btlog"
    assert main(["show", str(path), "--btlog", str(target)]) == 0
    assert decode(target.read_bytes()).transitions
    mine = tmp_path / "mine.btlog"
    mine.write_text("notes")
    with pytest.raises(InputError, match="not overwriting"):
        write_btlog(read_trace(str(path)), str(mine))
    assert mine.read_text() == "notes"


def test_replay_on_behaviortree_cpp_reproduces(traces, capsys):
    for path in trace_paths(traces):
        assert main(["replay", "--engine", "btcpp", str(path)]) == 0, \
            capsys.readouterr().out
        assert "on BehaviorTree.CPP" in capsys.readouterr().out


def test_replay_on_behaviortree_cpp_notices_a_tampered_outcome(traces, tmp_path, capsys):
    [path] = (traces / "patrol").glob("keeps_moving.json")
    data = json.loads(path.read_text())
    data["replay"]["choices"][0]["outcomes"] = {"3": ["SUCCESS"]}
    copy = tmp_path / "t.json"
    copy.write_text(json.dumps(data))
    assert main(["replay", "--engine", "btcpp", str(copy)]) == 1
    assert "NOT reproduced" in capsys.readouterr().out


MUTANTS_DIR = ROOT / "trees" / "mutants"


def mutants() -> list[tuple[str, dict]]:
    import tomllib
    listed = tomllib.loads((MUTANTS_DIR / "MUTANTS.toml").read_text(encoding="utf-8"))
    return sorted(listed.items())


def controls_btcpp_lacks(tree: Path) -> set[str]:
    """The IDs of the tree's nodes with children that are no BT.CPP 4.8.2 builtin (Nav2
    control nodes and decorators, a misspelled ID), read from the XML itself."""
    from btverify import catalogue
    root = etree.parse(str(tree)).getroot()
    return {element.tag for tree_element in root.iter("BehaviorTree")
            for element in tree_element.iter("*")
            if isinstance(element.tag, str) and len(element)
            and element.tag not in ("BehaviorTree", "SubTree")
            and catalogue.builtin(element.tag, 4) is None}


@pytest.mark.parametrize("name,entry", mutants(), ids=[name for name, _ in mutants()])
def test_every_mutant_counterexample_replays_on_behaviortree_cpp_from_another_folder(
        name, entry, tmp_path, monkeypatch, capsys):
    traces = tmp_path / "traces"
    assert main(["check", str(MUTANTS_DIR / f"{name}.xml"), "--spec", str(ROOT / entry["spec"]),
                 "--property", entry["property"], "--trace-dir", str(traces)]) == 1
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    trace = os.path.relpath(traces / f"{entry['property']}.json")
    capsys.readouterr()
    assert main(["replay", trace]) == 0, capsys.readouterr().out
    capsys.readouterr()
    lacking = controls_btcpp_lacks(MUTANTS_DIR / f"{name}.xml")
    if lacking:
        assert main(["replay", "--engine", "btcpp", trace]) == 2
        said = capsys.readouterr().err
        assert "cannot replay on BehaviorTree.CPP" in said, said
        assert all(node_id in said for node_id in lacking), (lacking, said)
        assert f"{MUTANTS_DIR.name}/{name}.xml:" in said, said
        return
    assert main(["replay", "--engine", "btcpp", trace]) == 0, capsys.readouterr().out
    assert "replay exactly on BehaviorTree.CPP" in capsys.readouterr().out


def test_which_mutants_behaviortree_cpp_cannot_build_is_what_docs_say():
    """docs/traces.md counts the mutants whose counterexample BT.CPP replays and those
    refused for a control or decorator BT.CPP does not have."""
    refused = [name for name, _ in mutants()
               if controls_btcpp_lacks(MUTANTS_DIR / f"{name}.xml")]
    docs = (ROOT / "docs" / "traces.md").read_text(encoding="utf-8")
    assert (f"{len(mutants()) - len(refused)} of the {len(mutants())} mutants replay on "
            f"BehaviorTree.CPP; {len(refused)} are refused") in docs


def test_behaviortreepy_registers_no_control_node_and_its_decorators_tick_the_child_first():
    """Why a Nav2 control or decorator cannot be stood in for from Python: the factory
    has no registration for control nodes, and a simple decorator's callback runs after
    its child's tick (so RateController, which decides whether to tick, cannot be one)."""
    factory = bt.BehaviorTreeFactory()
    assert not [n for n in dir(factory) if "control" in n.lower()]
    ticks = []
    factory.register_simple_action("Leaf", lambda node: ticks.append("child")
                                   or bt.NodeStatus.SUCCESS)
    factory.register_simple_decorator("Gate", lambda status, node: ticks.append("gate")
                                      or bt.NodeStatus.FAILURE)
    factory.register_behavior_tree_from_text(
        '<root BTCPP_format="4"><BehaviorTree ID="M"><Gate><Leaf/></Gate></BehaviorTree>'
        '</root>')
    tree = factory.create_tree("M", bt.Blackboard.create())
    assert tree.tick_exactly_once() == bt.NodeStatus.FAILURE
    assert ticks == ["child", "gate"]


@pytest.mark.parametrize("timed,attempts", [(True, 3), (False, 1)])
def test_a_timed_replay_on_behaviortree_cpp_is_tried_again_before_it_is_called_different(
        monkeypatch, timed, attempts):
    """BT.CPP's timers run on wall-clock time: a run whose tree has timers is tried up to
    `TIMED_ATTEMPTS` times (a disagreement shows in every run); an untimed run once."""
    from btverify.trace import btcpp
    from btverify.trace.replay import ReplayOutcome

    tried = []
    monkeypatch.setattr(btcpp, "_refuse_unbuildable", lambda trace: None)
    monkeypatch.setattr(btcpp, "_engine", lambda: None)
    monkeypatch.setattr(btcpp, "_executor_run", lambda trace, tree, env: ({}, [], [], {}))
    monkeypatch.setattr(btcpp, "_timed", lambda trace, run: timed)
    monkeypatch.setattr(btcpp, "_attempt", lambda *a: tried.append(a) or
                        ReplayOutcome(False, 5, "late timer"))
    outcome = btcpp.replay_on_btcpp(None, None, None)
    assert not outcome.reproduced and len(tried) == attempts == (
        btcpp.TIMED_ATTEMPTS if timed else 1)
