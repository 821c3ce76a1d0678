"""`btverify check` over several trees: folders, the [tool.btverify] trees list with
the properties that gate each tree, one combined report with the worst exit code,
parallel workers, and the content-keyed result cache."""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import pytest

from btverify.cli import main

DATA = Path(__file__).resolve().parent / "data" / "robustness"


@pytest.fixture
def project(tmp_path, monkeypatch) -> Path:
    """Two copies of the patrol tree with their specs, and an included-only file."""
    for stem in ("alpha", "beta"):
        (tmp_path / "trees").mkdir(exist_ok=True)
        (tmp_path / "properties").mkdir(exist_ok=True)
        shutil.copy(DATA / "patrol.xml", tmp_path / "trees" / f"{stem}.xml")
        shutil.copy(DATA / "patrol.toml", tmp_path / "properties" / f"{stem}.toml")
    (tmp_path / "trees" / "parts.xml").write_text('<root BTCPP_format="4"/>\n')
    (tmp_path / "pyproject.toml").write_text(
        '[tool.btverify]\ntrees = ["trees"]\n'
        '[tool.btverify.properties]\n"trees/alpha.xml" = ["stops_when_blocked"]\n'
        '"trees/beta.xml" = ["stops_when_blocked", "keeps_moving"]\n')
    monkeypatch.chdir(tmp_path)
    return tmp_path


def check_json(capsys, *argv: str) -> tuple[int, dict]:
    code = main(["check", *argv, "--format", "json"])
    return code, json.loads(capsys.readouterr().out)


def verdicts(data: dict) -> dict[str, dict[str, str]]:
    return {Path(t["tree"]).stem: {p["name"]: p["verdict"] for p in t["properties"]}
            for t in data["trees"]}


def test_the_project_trees_are_checked_together_with_their_gating_properties(project,
                                                                            capsys):
    code, data = check_json(capsys)
    assert code == 1 == data["exit_code"]
    assert verdicts(data) == {"alpha": {"stops_when_blocked": "HOLDS"},
                              "beta": {"stops_when_blocked": "HOLDS",
                                       "keeps_moving": "VIOLATED"}}
    assert [t["exit_code"] for t in data["trees"]] == [0, 1]


def test_the_second_run_is_served_from_the_cache_until_a_file_changes(project, capsys):
    _, first = check_json(capsys)
    _, second = check_json(capsys)
    assert [t["cached"] for t in first["trees"]] == [False, False]
    assert [t["cached"] for t in second["trees"]] == [True, True]
    assert verdicts(second) == verdicts(first)
    spec = project / "properties" / "alpha.toml"
    spec.write_text(spec.read_text() + "\n# changed\n")
    _, third = check_json(capsys)
    assert [t["cached"] for t in third["trees"]] == [False, True]
    assert (project / ".btverify-cache" / ".gitignore").read_text() == "*\n"


def test_a_folder_skips_xml_files_without_a_spec_but_a_named_one_is_an_error(project,
                                                                             capsys):
    code, data = check_json(capsys, "trees", "--property", "stops_when_blocked")
    assert code == 0 and sorted(verdicts(data)) == ["alpha", "beta"]
    assert main(["check", "trees/parts.xml"]) == 2
    assert "no spec found" in capsys.readouterr().err


def test_a_bad_tree_among_good_ones_is_reported_and_the_worst_code_wins(project, capsys):
    (project / "trees" / "alpha.xml").write_text("<root BTCPP_format='4'><BehaviorTree")
    code, data = check_json(capsys, "--no-cache")
    assert code == 2 == data["exit_code"]
    [failure] = data["failures"]
    assert failure["tree"].endswith("alpha.xml") and failure["line"] == 1
    assert verdicts(data) == {"beta": {"stops_when_blocked": "HOLDS",
                                       "keeps_moving": "VIOLATED"}}


def test_parallel_and_serial_runs_agree(project, capsys):
    _, serial = check_json(capsys, "--no-cache", "--jobs", "1")
    _, parallel = check_json(capsys, "--no-cache", "--jobs", "2")
    assert verdicts(serial) == verdicts(parallel)


def test_each_tree_writes_its_traces_in_its_own_folder(project, capsys):
    code, _ = check_json(capsys, "--trace-dir", "traces", "--no-cache")
    assert code == 1
    assert sorted(p.relative_to(project / "traces").as_posix()
                  for p in (project / "traces").rglob("*.json")) == \
        ["trees__beta/keeps_moving.json"]
    assert main(["replay", "traces/trees__beta/keeps_moving.json"]) == 0


def test_a_trees_list_that_is_not_a_list_is_an_input_error(project, capsys):
    (project / "pyproject.toml").write_text("[tool.btverify]\ntrees = 5\n")
    assert main(["check"]) == 2
    err = capsys.readouterr().err
    assert "pyproject.toml:1:1: error:" in err and "`trees` list" in err


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_progress_line_is_drawn_on_a_terminal_only(project, capsys):
    from btverify.batch import check_all, targets
    from btverify.check import Options
    from btverify.progress import Progress

    plan = targets([], None, ())
    terminal = Terminal()
    check_all(plan, Options(builtin_checks=False), workers=1,
              progress=Progress.for_stream(terminal))
    drawn = terminal.getvalue()
    assert "\r" in drawn and "tree 2 of 2" in drawn and "property 2 of 2" in drawn
    assert "states, depth" in drawn and "states/s" in drawn
    assert drawn.endswith("\r") and drawn.rstrip("\r").split("\r")[-1].strip() == ""
    pipe = io.StringIO()
    check_all(plan, Options(), workers=1, progress=Progress.for_stream(pipe))
    assert pipe.getvalue() == ""
    assert main(["check", "--format", "json", "--no-cache"]) == 1
    captured = capsys.readouterr()
    assert captured.err == "" and json.loads(captured.out)["exit_code"] == 1


def test_the_cache_misses_when_an_include_an_import_or_btverify_changes(project, capsys,
                                                                        monkeypatch):
    """A cache entry is keyed by the btverify version and holds only while the tree's
    includes and the spec's imports keep their content."""
    (project / "trees" / "body").mkdir()
    (project / "trees" / "body" / "patrol_body.xml").write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="Body"><ReactiveSequence name="Guarded">'
        '<IsPathClear name="PathClear"/><MoveTo name="Move"/></ReactiveSequence>'
        '</BehaviorTree></root>\n')
    (project / "trees" / "alpha.xml").write_text(
        '<root BTCPP_format="4" main_tree_to_execute="Patrol">'
        '<include path="body/patrol_body.xml"/><BehaviorTree ID="Patrol">'
        '<SubTree ID="Body" _autoremap="true"/></BehaviorTree></root>\n')
    spec = project / "properties" / "alpha.toml"
    models, properties = spec.read_text().split("[assume.move_ends]")
    (project / "properties" / "patrol_models.toml").write_text(models)
    spec.write_text('import = ["patrol_models.toml"]\n[assume.move_ends]' + properties)

    def cached() -> bool:
        _, data = check_json(capsys, "trees/alpha.xml", "trees/beta.xml",
                             "--property", "stops_when_blocked")
        [alpha] = [t for t in data["trees"] if t["tree"].endswith("alpha.xml")]
        assert verdicts(data)["alpha"] == {"stops_when_blocked": "HOLDS"}
        return alpha["cached"]

    assert [cached(), cached()] == [False, True]
    include = project / "trees" / "body" / "patrol_body.xml"
    include.write_text(include.read_text() + "<!-- changed -->\n")
    assert [cached(), cached()] == [False, True]
    imported = project / "properties" / "patrol_models.toml"
    imported.write_text(imported.read_text() + "\n# changed\n")
    assert [cached(), cached()] == [False, True]
    monkeypatch.setattr("btverify.batch.__version__", "0.0.0-other")
    assert [cached(), cached()] == [False, True]


def test_the_progress_line_numbers_the_property_it_names():
    """Before and after a property, the line shows that property's own number."""
    from types import SimpleNamespace

    from btverify.engines import Verdict
    from btverify.progress import Progress
    terminal = Terminal()
    progress = Progress.for_stream(terminal)
    progress.property(0, 2, "first", None)
    assert terminal.getvalue().split("\r")[-1].strip() == "property 1 of 2: first"
    done = SimpleNamespace(verdict=Verdict.HOLDS, states=40, depth=3, seconds=2.0)
    progress.property(1, 2, "first", done)
    assert terminal.getvalue().split("\r")[-1].strip() == \
        "property 1 of 2: first  (last: HOLDS 40 states, depth 3, 20 states/s)"
    progress.property(1, 2, "second", None)
    assert terminal.getvalue().split("\r")[-1].strip().startswith("property 2 of 2: second")


def test_the_repository_lists_every_tree_it_has_a_spec_for():
    """`btverify check` at this repository's root: its [tool.btverify] names every tree
    a spec of properties/ is written for (a spec's `tree`, or the tree of the same stem),
    except the two Nav2 trees docs/nav2.md reports undecided in 120 s."""
    import tomllib

    from btverify.batch import targets
    from btverify.spec.discover import find_spec
    root = Path(__file__).resolve().parent.parent
    plan = targets([], None, (), start=str(root))
    listed = {Path(job.tree).resolve() for job in plan.jobs}
    for job in plan.jobs:
        assert Path(find_spec(job.tree)).is_file()
    written_for = set()
    for spec in (root / "properties").rglob("*.toml"):
        tree = tomllib.loads(spec.read_text(encoding="utf-8")).get("tree")
        if tree is not None:
            written_for.add((spec.parent / tree).resolve())
        for same_stem in (root / "trees").glob(f"**/{spec.stem}.xml"):
            if "mutants" not in same_stem.parts:
                written_for.add(same_stem.resolve())
    assert listed == written_for
    assert len(listed) == 17


def test_a_serial_run_on_a_terminal_draws_progress_and_still_caches(project, tmp_path):
    """What the terminal shows is no part of a cache key: a serial run on a terminal
    (where the progress callbacks are set) stores and then reuses its reports."""
    from btverify.batch import check_all, targets
    from btverify.check import Options
    from btverify.progress import Progress

    plan = targets([], None, ())
    cache = str(tmp_path / "cache")
    runs = []
    for _ in range(2):
        terminal = Terminal()
        runs.append(check_all(plan, Options(builtin_checks=False), workers=1,
                              cache_dir=cache, progress=Progress.for_stream(terminal)))
        assert "tree 2 of 2" in terminal.getvalue()
    assert runs[0].cached == () and len(runs[1].cached) == 2
    assert runs[1].exit_code == runs[0].exit_code == 1


def test_the_search_under_way_is_shown_on_the_progress_line(project, monkeypatch):
    from btverify.batch import check_all, targets
    from btverify.check import Options
    from btverify.progress import Progress

    monkeypatch.setattr("btverify.engines.explicit._PROGRESS_EVERY_S", 0.0)
    terminal = Terminal()
    check_all(targets([], None, ()), Options(builtin_checks=False, engine="explicit"),
              workers=1, progress=Progress.for_stream(terminal))
    frames = terminal.getvalue().split("\r")
    searching = [f for f in frames if "(searching:" in f]
    assert searching, frames
    assert all(f.startswith("tree ") and " states, depth " in f and "states/s)" in f
               for f in searching), searching
