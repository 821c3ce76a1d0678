"""Runtime verification (`btverify monitor`, `btverify.monitor`): a run recorded from
the real BehaviorTree.CPP engine (behaviortreepy's FileLogger2) of a mutant fails at
the tick where the model checker's counterexample ends; a correct run passes; the same
run as Nav2's behavior_tree_log in a rosbag2 (MCAP and SQLite) gives the same answer."""

from __future__ import annotations

import json
import time

import behaviortreepy as bt
import pytest

from btcpp_oracle import _Recorder
from btverify.check import Options, verify
from btverify.cli import main
from btverify.expand import expand
from btverify.loader import load
from btverify.monitor import monitor
from btverify.monitor.btlog import read_btlog
from btverify.errors import InputError
from btverify.monitor.recording import Change, Recording, ticks
from btverify.monitor.rosbag import MSGTYPE, TOPIC, typestore

PERIOD_MS = 200
"""The tick period of the recorded runs: long enough that a loaded machine's late
tick stays within half a period."""

SPEC = f"""tick_period_ms = {PERIOD_MS}

[world.docked]
type = "bool"
initial = true

[leaves.Undock]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]
on_success = "world.docked = false"

[leaves.GoTo]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]

[leaves.Say]
kind = "sync_action"
outcomes = ["SUCCESS", "FAILURE"]

[leaves.Dock]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]
on_success = "world.docked = true"

[property.goodbye_before_docking]
formula = "G (started(dock) -> returned(say_goodbye) == SUCCESS)"

[property.never_halts_goto]
formula = "G !halted(goto)"

[property.undocked_to_navigate]
formula = "G (started(goto) -> !world.docked)"

[property.docks_again]
formula = "G (started(undock) -> F started(dock))"
"""


def tree_xml(order: list[int]) -> str:
    leaves = [('Undock', 'undock'), ('GoTo', 'goto'), ('Say', 'say_goodbye'), ('Dock', 'dock')]
    body = "".join(f'<{leaves[k][0]} name="{leaves[k][1]}"/>' for k in order)
    return (f'<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence name="mission">{body}'
            '</Sequence></BehaviorTree><TreeNodesModel><Action ID="Undock"/><Action ID="GoTo"/>'
            '<Action ID="Say"/><Action ID="Dock"/></TreeNodesModel></root>')


CORRECT = tree_xml([0, 1, 2, 3])
MUTANT = tree_xml([0, 1, 3, 2])  # docks before saying goodbye


def leaf_scripts(tree, outcomes_per_tick: list[dict]) -> dict:
    """Scenario leaves that return, in each tick, the outcome chosen for that tick."""
    kinds = {"Undock": "stateful_action", "GoTo": "stateful_action", "Dock": "stateful_action",
             "Say": "sync_action"}
    leaves = {kind_id: {"kind": kind, "instances": {}} for kind_id, kind in kinds.items()}
    for inst in tree.nodes:
        if inst.id in kinds:
            per_tick = [tick.get(str(inst.uid), ["SUCCESS"])[0] for tick in outcomes_per_tick]
            leaves[inst.id]["instances"][inst.name] = {"per_tick": per_tick}
    return leaves


def record(xml: str, leaves: dict, count: int, path) -> None:
    """Run the real engine `count` ticks, one every PERIOD_MS, logging to `path`."""
    recorder = _Recorder(leaves)
    tree = recorder.factory().create_tree_from_text(xml)
    logger = bt.FileLogger(tree, str(path))
    start = time.perf_counter()
    for step in range(1, count + 1):
        time.sleep(max(0.0, start + (step - 1) * PERIOD_MS / 1000 - time.perf_counter()))
        recorder.step = step
        tree.tick_exactly_once()
    logger.flush()
    del logger


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The model checker's counterexample on the mutant, replayed on the real engine
    and recorded; and a correct run of the corrected tree, recorded."""
    directory = tmp_path_factory.mktemp("monitor")
    spec = directory / "mission.toml"
    spec.write_text(SPEC)
    files = {}
    for name, xml in (("mutant", MUTANT), ("correct", CORRECT)):
        files[name] = directory / f"{name}.xml"
        files[name].write_text(xml)
    report = verify(str(files["mutant"]), str(spec),
                    Options(properties=("goodbye_before_docking",)))
    (violation,) = report.results
    choices = violation.trace.replay["choices"]
    mutant_tree = expand(load(str(files["mutant"])))
    record(MUTANT, leaf_scripts(mutant_tree, [c["outcomes"] for c in choices]), len(choices),
           directory / "mutant.btlog")
    correct_tree = expand(load(str(files["correct"])))
    outcomes = [{str(i.uid): ["RUNNING" if t % 2 == 0 else "SUCCESS"]
                 for i in correct_tree.nodes} for t in range(8)]
    record(CORRECT, leaf_scripts(correct_tree, outcomes), len(outcomes),
           directory / "correct.btlog")
    return dict(directory=directory, spec=str(spec), files=files,
                counterexample_ticks=len(violation.trace.steps))


def results(report) -> dict:
    return {r.name: r for r in report.results}


def test_the_violation_is_found_at_the_counterexample_tick(runs):
    report = monitor(str(runs["directory"] / "mutant.btlog"), runs["spec"],
                     str(runs["files"]["mutant"]))
    found = results(report)
    assert found["goodbye_before_docking"].violated_at == runs["counterexample_ticks"]
    assert "status of mission/dock" in found["goodbye_before_docking"].timeline \
        or "dock started" in found["goodbye_before_docking"].timeline
    assert found["never_halts_goto"].violated_at is None
    assert report.exit_code == 1


def test_a_correct_run_passes(runs):
    report = monitor(str(runs["directory"] / "correct.btlog"), runs["spec"],
                     str(runs["files"]["correct"]))
    found = results(report)
    assert report.ticks >= 6
    dock = next(i.uid for i in expand(load(str(runs["files"]["correct"]))).nodes
                if i.name == "dock")
    changes = [c for burst in read_btlog(str(runs["directory"] / "correct.btlog")).bursts
               for c in burst]
    assert any(c.uid == dock and c.status == "SUCCESS" for c in changes)
    assert found["goodbye_before_docking"].violated_at is None
    assert not found["goodbye_before_docking"].reason
    assert report.exit_code == 0


def test_properties_a_log_cannot_show_are_reported_with_the_reason(runs):
    found = results(monitor(str(runs["directory"] / "correct.btlog"), runs["spec"]))
    assert "world.docked" in found["undocked_to_navigate"].reason
    assert "liveness" in found["docks_again"].reason


def recording_at(*times_ms: int) -> Recording:
    """One status change of node 1 at each of `times_ms`."""
    return Recording("run.btlog", "btlog", (tuple(
        Change(t * 1000, 1, "RUNNING" if k % 2 else "SUCCESS") for k, t in enumerate(times_ms)),))


def test_a_late_tick_keeps_its_number():
    numbered = ticks(recording_at(0, 100, 255, 310, 400), 100)
    assert [[c.time_us // 1000 for c in tick] for tick in numbered] == \
        [[0], [100], [255], [310], [400]]


def test_a_late_first_tick_does_not_merge_the_next_two():
    numbered = ticks(recording_at(0, 140, 240, 540), 100)
    assert [[c.time_us // 1000 for c in tick] for tick in numbered] == \
        [[0], [140], [240], [], [], [540]]


def test_more_groups_than_ticks_are_refused():
    with pytest.raises(InputError, match="do not fit ticks of 100 ms"):
        ticks(recording_at(0, 100, 155, 210, 265), 100)


HUMBLE = ("builtin_interfaces/Time timestamp\nnav2_msgs/BehaviorTreeStatusChange[] event_log\n"
          "================================================================================\n"
          "MSG: nav2_msgs/BehaviorTreeStatusChange\nbuiltin_interfaces/Time timestamp\n"
          "string node_name\nstring previous_status\nstring current_status\n")
"""Nav2 Humble's BehaviorTreeLog, whose changes carry node names only (no uid)."""


def write_rosbag(btlog, tree_file, bag, storage, definition=None) -> None:
    """The recorded run as Nav2 publishes it: one BehaviorTreeLog per tick."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    store = typestore(definition)
    Time = store.types["builtin_interfaces/msg/Time"]
    Change = store.types["nav2_msgs/msg/BehaviorTreeStatusChange"]
    Log = store.types[MSGTYPE]
    names = {i.uid: i.name for i in expand(load(str(tree_file))).nodes}
    status = {}
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(bag, version=9, storage_plugin=plugin) as writer:
        connection = writer.add_connection(TOPIC, MSGTYPE, typestore=store)
        for changes in ticks(read_btlog(str(btlog)), PERIOD_MS):
            events = []
            for c in changes:
                stamp = Time(sec=c.time_us // 1_000_000, nanosec=c.time_us % 1_000_000 * 1000)
                ids = {} if definition else {"uid": c.uid}
                events.append(Change(timestamp=stamp, node_name=names[c.uid], **ids,
                                     previous_status=status.get(c.uid, "IDLE"),
                                     current_status=c.status))
                status[c.uid] = c.status
            if events:
                message = Log(timestamp=events[-1].timestamp, event_log=events)
                writer.write(connection, changes[-1].time_us * 1000,
                             store.serialize_cdr(message, MSGTYPE))


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_the_same_run_in_a_rosbag2(runs, storage, tmp_path):
    for name, expected in (("mutant", runs["counterexample_ticks"]), ("correct", None)):
        bag = tmp_path / f"{name}_{storage}"
        write_rosbag(runs["directory"] / f"{name}.btlog", runs["files"][name], bag, storage)
        found = results(monitor(str(bag), runs["spec"], str(runs["files"][name])))
        assert found["goodbye_before_docking"].violated_at == expected


def test_a_log_of_nav2_before_jazzy_is_matched_by_node_names(runs, tmp_path):
    bag = tmp_path / "humble"
    write_rosbag(runs["directory"] / "mutant.btlog", runs["files"]["mutant"], bag, "mcap",
                 HUMBLE)
    found = results(monitor(str(bag), runs["spec"], str(runs["files"]["mutant"])))
    assert found["goodbye_before_docking"].violated_at == runs["counterexample_ticks"]


def test_the_command_line_and_its_json(runs, capsys):
    log = str(runs["directory"] / "mutant.btlog")
    assert main(["monitor", log, "--spec", runs["spec"]]) == 1
    text = capsys.readouterr().out
    assert f"VIOLATED    goodbye_before_docking  at tick {runs['counterexample_ticks']}" in text
    assert "UNMONITORED undocked_to_navigate" in text
    assert main(["monitor", log, "--spec", runs["spec"], "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert {p["name"]: p["violated_at"] for p in data["properties"]}[
        "goodbye_before_docking"] == runs["counterexample_ticks"]


def test_a_file_that_is_not_a_log_is_refused(tmp_path, runs, capsys):
    fake = tmp_path / "fake.btlog"
    fake.write_bytes(b"not a log")
    assert main(["monitor", str(fake), "--spec", runs["spec"]]) == 2
    assert "FileLogger2" in capsys.readouterr().err


@pytest.mark.parametrize("period", ["0", "-100", "ten"])
def test_a_tick_period_that_is_not_a_positive_number_is_refused(runs, capsys, period):
    log = str(runs["directory"] / "mutant.btlog")
    with pytest.raises(SystemExit) as stopped:
        main(["monitor", log, "--spec", runs["spec"], "--tick-ms", period])
    assert stopped.value.code == 2
    assert "--tick-ms" in capsys.readouterr().err
