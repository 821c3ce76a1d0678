"""Replay compares everything a trace records, finds its files from any folder, and
tells a changed tree from a reproduced counterexample; traces and reports are written
atomically and never through a symbolic link."""

from __future__ import annotations

import json
import os
import shutil
import threading
from pathlib import Path

import pytest

from btverify.check import Options, verify
from btverify.cli import main
from btverify.errors import InputError
from btverify.trace.files import write_trace
from btverify.trace.jsonio import read_trace
from btverify.trace.replay import replay_files
from btverify.compiler.variables import (
    Entry, EntryPresence, NodeEvent, NodeReturned, NodeStatus, World,
)
from btverify.trace.variables import variables_of

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data" / "robustness"
MUTANTS = {"look_no_name_check": ("look_for_user", "right_user"),
           "idle_identify_sequence": ("idle", "one_page_per_face"),
           "look_search_failure_count_2": ("look_for_user", "returns_to_dock")}


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    """A copy of three mutant trees and their specs, each counterexample written to
    traces/ of the copy."""
    root = tmp_path_factory.mktemp("project")
    shutil.copytree(ROOT / "trees" / "mutants", root / "trees")
    shutil.copytree(ROOT / "trees" / "subtrees", root / "subtrees")
    shutil.copytree(ROOT / "properties", root / "properties")
    for name, (spec, prop) in MUTANTS.items():
        report = verify(str(root / "trees" / f"{name}.xml"),
                        str(root / "properties" / f"{spec}.toml"),
                        Options(properties=(prop,), trace_dir=str(root / "traces" / name)))
        assert report.exit_code == 1
    return root


def trace_files(project: Path) -> list[Path]:
    return sorted((project / "traces").glob("*/*.json"))


def altered(value):
    """A value of the same kind that differs from `value`."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, (int, float)):
        return value + 1
    statuses = ["IDLE", "RUNNING", "SUCCESS", "FAILURE"]
    if value in statuses:
        return statuses[(statuses.index(value) + 1) % 4]
    for values in (["NONE", "RUNNING", "SUCCESS", "FAILURE"], ["absent", "empty", "set"]):
        if value in values:
            return values[(values.index(value) + 1) % len(values)]
    return f"{value}_changed"


def tampered_copies(path: Path):
    """(kind, copy) for one variable of each comparable kind the trace records: the
    copy changes its value at the last tick."""
    data = json.loads(path.read_text(encoding="utf-8"))
    meanings = read_trace(str(path), variables_of).meanings
    last = data["steps"][-1]["state"]
    seen = set()
    for name, value in last.items():
        meaning = meanings[name]
        kind = kind_of(meaning)
        if kind in seen or not isinstance(meaning, COMPARED) or value == "<other>":
            continue
        if isinstance(meaning, Entry) and last.get(
                EntryPresence(meaning.scope, meaning.key).name, "set") != "set":
            continue
        seen.add(kind)
        copy = json.loads(json.dumps(data))
        copy["steps"][-1]["state"][name] = altered(value)
        yield kind, name, copy


COMPARED = (NodeStatus, NodeEvent, NodeReturned, World, Entry, EntryPresence)
"""What the executor has a counterpart of (sensor samples are the trace's own choices)."""


def kind_of(meaning) -> str:
    return meaning.kind if isinstance(meaning, NodeEvent) else type(meaning).__name__


def test_each_recorded_kind_of_state_is_compared(project, tmp_path):
    kinds = set()
    for path in trace_files(project):
        assert replay_files(read_trace(str(path))).reproduced
        for kind, name, copy in tampered_copies(path):
            target = path.with_name("tampered.json")
            target.write_text(json.dumps(copy), encoding="utf-8")
            outcome = replay_files(read_trace(str(target)))
            target.unlink()
            assert not outcome.reproduced, f"{path.name}: {name} changed, still reproduced"
            assert name in outcome.difference
            kinds.add(kind)
    assert {"NodeStatus", "started", "World", "Entry", "EntryPresence"} <= kinds, kinds


def test_replay_from_another_folder_reads_the_files_next_to_the_trace(project, tmp_path,
                                                                      monkeypatch, capsys):
    moved = tmp_path / "moved"
    shutil.copytree(project, moved)
    monkeypatch.chdir(tmp_path)
    for path in trace_files(moved):
        assert main(["replay", os.path.relpath(path)]) == 0
        assert "(the files on disk)" in capsys.readouterr().out


def test_a_changed_tree_is_reported_as_changed_never_reproduced(project, tmp_path, capsys):
    moved = tmp_path / "moved"
    shutil.copytree(project, moved)
    [path] = (moved / "traces" / "look_no_name_check").glob("*.json")
    tree = moved / "trees" / "look_no_name_check.xml"
    tree.write_text(tree.read_text(encoding="utf-8") + "\n", encoding="utf-8")
    assert main(["replay", str(path)]) == 1
    out = capsys.readouterr().out
    assert out.startswith("CHANGED") and str(tree) in out and "reproduced:" not in out
    assert main(["replay", "--recorded", str(path)]) == 0
    assert "recorded copies" in capsys.readouterr().out


@pytest.mark.parametrize("engine", ["executor", "btcpp"])
def test_a_tree_fixed_since_the_trace_is_changed_on_either_engine(project, tmp_path,
                                                                   capsys, engine):
    """The mutant replaced by the corrected tree, on which the property holds (the
    recorded states are unreachable there): replay says CHANGED, on either engine."""
    moved = tmp_path / "moved"
    shutil.copytree(project, moved)
    [path] = (moved / "traces" / "look_no_name_check").glob("*.json")
    tree = moved / "trees" / "look_no_name_check.xml"
    tree.write_text((ROOT / "trees" / "look_for_user.xml").read_text(encoding="utf-8")
                    .replace('path="subtrees/', 'path="../subtrees/'), encoding="utf-8")
    assert verify(str(tree), str(moved / "properties" / "look_for_user.toml"),
                  Options(properties=("right_user",))).exit_code == 0
    capsys.readouterr()
    assert main(["replay", "--engine", engine, str(path)]) == 1
    out = capsys.readouterr().out
    assert out.startswith("CHANGED") and "reproduced:" not in out


def test_a_trace_without_its_files_replays_its_copies(project, tmp_path, capsys):
    [path] = (project / "traces" / "idle_identify_sequence").glob("*.json")
    alone = tmp_path / "alone.json"
    shutil.copy(path, alone)
    assert main(["replay", str(alone)]) == 0
    assert "recorded copies" in capsys.readouterr().out


def test_a_trace_file_that_is_a_link_is_not_written_through(project, tmp_path):
    [path] = (project / "traces" / "look_no_name_check").glob("*.json")
    outside = tmp_path / "outside.json"
    shutil.copy(path, outside)
    before = outside.read_bytes()
    link = tmp_path / "traces" / path.name
    link.parent.mkdir()
    link.symlink_to(outside)
    with pytest.raises(InputError, match="symbolic link"):
        write_trace(read_trace(str(path)), str(link))
    assert outside.read_bytes() == before and link.is_symlink()


def test_a_report_output_that_is_a_link_is_refused(tmp_path, capsys):
    outside = tmp_path / "previous.txt"
    outside.write_text("btverify check report: old\n", encoding="utf-8")
    link = tmp_path / "report.txt"
    link.symlink_to(outside)
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--property", "keeps_moving", "--output", str(link)])
    assert code == 2 and "symbolic link" in capsys.readouterr().err
    assert outside.read_text(encoding="utf-8") == "btverify check report: old\n"


def test_concurrent_writers_never_expose_a_half_written_trace(project, tmp_path):
    [path] = (project / "traces" / "look_search_failure_count_2").glob("*.json")
    trace = read_trace(str(path))
    target = tmp_path / "shared.json"
    write_trace(trace, str(target))
    errors: list[str] = []
    done = threading.Event()

    def writer():
        for _ in range(20):
            write_trace(trace, str(target))

    def reader():
        while not done.is_set():
            try:
                json.loads(target.read_text(encoding="utf-8"))
            except ValueError as error:
                errors.append(str(error))

    writers = [threading.Thread(target=writer) for _ in range(8)]
    watcher = threading.Thread(target=reader)
    watcher.start()
    for thread in writers:
        thread.start()
    for thread in writers:
        thread.join()
    done.set()
    watcher.join()
    assert errors == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.json"]
