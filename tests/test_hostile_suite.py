"""Every command on every hostile input (`tests/hostile_cases.py`), as a CI gate runs it.

Each command runs in its own process, as the `btverify` program, under a fixed address
space and CPU cap and a wall-clock limit, with an audit hook that logs every file the
process opens. For each run the suite asserts what issue 14 asks of a CI gate:

* no traceback and no internal error (exit 4), no death by a signal, and the exit
  code the case expects where it says (2 for a bad limit, 3 for a limit reached);
* every exit 2 names a `file:line:col` (or, for a bad option or argument, it);
* the run ends within its limit (its `--timeout` plus start-up, else `WALL_S`);
* nothing is read outside the case's directory and btverify's own installation, and
  nothing is written but what the command names; the directory is unchanged otherwise.

The runs are made by a module fixture, two at a time (the machine's cores), and each case
is then a test of its own.
"""

from __future__ import annotations

import builtins
import json
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests import hostile_cases
from tests.hostile_cases import Case

ROOT = Path(__file__).resolve().parent.parent
ADDRESS_SPACE = 3 * 1024 ** 3
CPU_S = 120
WALL_S = 60
STARTUP_S = 20
"""Allowance over a run's own `--timeout` for starting Python on a loaded machine."""

EXIT_INTERNAL = 4
LOCATION = re.compile(r":\d+:\d+: (error|warning)")
USAGE = re.compile(r"usage: btverify")
PROC = re.compile(r"/proc/(self|\d+)/statm")
"""The memory of the run (the program watches its own, and its child's)."""

BOOT = r"""
import os, sys
log = open(os.environ["BTVERIFY_AUDIT_LOG"], "w", buffering=1)
WRITE = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND
CHANGES = {"os.rename": ((0, 2), (1, 3)), "os.remove": ((0, 1),), "os.rmdir": ((0, 1),),
           "os.mkdir": ((0, 2),), "os.symlink": ((1, 2),), "os.link": ((1, 3),),
           "os.truncate": ((0, None),), "os.chmod": ((0, 2),), "os.mkfifo": ((0, 2),)}
# event -> for each path it changes: (its argument, the argument of its folder's fd)
def name(path, folder=None):
    if isinstance(path, int):
        return None
    base = os.readlink(f"/proc/self/fd/{folder}") if isinstance(folder, int) and \
        folder >= 0 else os.getcwd()
    return os.path.normpath(os.path.join(base, os.fsdecode(path)))
def hook(event, args):
    if event == "open":
        path, mode, flags = (tuple(args) + (None, None))[:3]
        written = (isinstance(mode, str) and any(c in mode for c in "wax+")) or \
            (isinstance(flags, int) and flags & WRITE)
        if name(path):
            log.write(("W " if written else "R ") + name(path) + "\n")
    elif event in CHANGES:
        for at, folder in CHANGES[event]:
            path = args[at] if at < len(args) else None
            fd = args[folder] if folder is not None and folder < len(args) else None
            if isinstance(path, (str, bytes, os.PathLike)):
                log.write("W " + name(path, fd) + "\n")
sys.addaudithook(hook)
from btverify.cli import main
sys.argv[0] = "btverify"
sys.exit(main())
"""


@dataclass(frozen=True)
class Run:
    command: tuple[str, ...]
    code: int | None
    out: str
    err: str
    seconds: float
    opened: tuple[tuple[str, str], ...]
    directory: str
    before: frozenset[str]
    after: frozenset[str]
    scratch: str
    left_in_scratch: frozenset[str]


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))
    resource.setrlimit(resource.RLIMIT_CPU, (CPU_S, CPU_S))


def _listing(directory: Path) -> frozenset[str]:
    found = set()
    for base, dirs, files in os.walk(directory):
        for entry in dirs + files:
            found.add(os.path.relpath(os.path.join(base, entry), directory))
    return frozenset(found)


def _execute(case: Case, directory: Path, command: tuple[str, ...]) -> Run:
    handle, named = tempfile.mkstemp(prefix=f"{directory.name}.", suffix=".log", dir=directory.parent)
    os.close(handle)
    log = Path(named)
    scratch = Path(tempfile.mkdtemp(prefix=f"{directory.name}.", suffix=".tmp",
                                    dir=directory.parent))
    env = {"PATH": os.environ.get("PATH", ""), "HOME": str(directory),
           "BTVERIFY_AUDIT_LOG": str(log), "PYTHONPATH": str(ROOT), "LANG": "C.UTF-8",
           "PYTHONDONTWRITEBYTECODE": "1", "TMPDIR": str(scratch)}
    before = _listing(directory)
    started = time.monotonic()
    try:
        done = subprocess.run([sys.executable, "-c", BOOT, *command], cwd=directory, env=env,
                              capture_output=True, timeout=WALL_S, preexec_fn=_limits)
        code, out, err = done.returncode, done.stdout, done.stderr
    except subprocess.TimeoutExpired as expired:
        code, out, err = None, expired.stdout or b"", expired.stderr or b""
    seconds = time.monotonic() - started
    opened = tuple(tuple(line.split(" ", 1)) for line in
                   log.read_text(encoding="utf-8", errors="replace").splitlines()
                   if " " in line) if log.exists() else ()
    return Run(command, code, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"),
               seconds, opened, str(directory), before, _listing(directory), str(scratch),
               _listing(scratch))


def _prepare(case: Case, directory: Path) -> None:
    directory.mkdir(parents=True)
    hostile_cases.write(case, directory)
    if case.trace is not None:
        _trace(case, directory)


def _trace(case: Case, directory: Path) -> None:
    """`TRACE_AT`: the counterexample to never_moves written by check, through the
    case's edit; then the case's `after` files."""
    from btverify.cli import main

    traces = directory / "sub"
    main(["check", str(directory / "t.xml"), "--spec", str(directory / "t.toml"),
          "--property", "never_moves", "--trace-dir", str(traces)])
    written = traces / "never_moves.json"
    edited = case.trace(json.loads(written.read_text(encoding="utf-8")))
    for leftover in traces.iterdir():
        leftover.unlink()
    text = edited if isinstance(edited, str) else json.dumps(edited)
    (directory / hostile_cases.TRACE_AT).write_text(text, encoding="utf-8")
    for name, content in case.after.items():
        (directory / name).write_text(content, encoding="utf-8")


CASES = hostile_cases.cases()


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, list[Run]]:
    root = tmp_path_factory.mktemp("hostile")
    jobs = []
    for index, case in enumerate(CASES):
        directory = root / f"case{index}"
        _prepare(case, directory)
        jobs += [(case, directory, command) for command in case.commands]
    with ThreadPoolExecutor(max_workers=2) as pool:
        done = list(pool.map(lambda job: (job[0].ident, _execute(*job)), jobs))
    results: dict[str, list[Run]] = {}
    for ident, run in done:
        results.setdefault(ident, []).append(run)
    return results


@pytest.mark.parametrize("case", CASES, ids=[case.ident for case in CASES])
def test_every_command_answers_within_its_limits(case: Case, runs, tmp_path_factory):
    for run in runs[case.ident]:
        what = f"btverify {' '.join(run.command)}: exit {run.code}\n{run.err[-2000:]}"
        assert run.code is not None, f"{what}: no answer within {WALL_S} s"
        assert run.code >= 0, f"{what}: killed by signal {-run.code}"
        assert run.code != EXIT_INTERNAL, what
        assert case.exits is None or run.code in case.exits, f"{what}: not {case.exits}"
        assert "Traceback" not in run.err + run.out, what
        assert "\x1b" not in run.err + run.out, f"{what}: a raw ESC was printed"
        limit = (case.timeout_s or 0) + STARTUP_S if case.timeout_s else WALL_S
        assert run.seconds <= limit, f"{what}: took {run.seconds:.1f} s"
        if run.code == 2:
            shown = run.err + run.out
            if case.located:
                assert LOCATION.search(shown) or USAGE.search(shown), f"{what}: no place"
            else:
                assert any(arg in shown for arg in run.command[1:]), \
                    f"{what}: the argument at fault is not named"
        _assert_confined(case, run)


def _assert_confined(case: Case, run: Run) -> None:
    """Reads only in the case's directory and btverify's installation; writes only to
    the outputs the command names (and to a temporary file beside one, renamed into
    place) and to the temporary directory (`TMPDIR`), which is left empty; the case's
    directory otherwise as it was."""
    command = "btverify " + " ".join(run.command)
    inside = (run.directory + os.sep, os.path.realpath(run.directory) + os.sep)
    scratch = run.scratch + os.sep
    outputs = {os.path.join(run.directory, name) for name in case.outputs}
    for mode, path in run.opened:
        if mode == "W":
            assert path in outputs or _beside_an_output(path, outputs) or \
                path.startswith(scratch), f"{command} wrote {path}"
        else:
            assert path.startswith(inside + READ_PREFIXES + (scratch,)) or \
                PROC.fullmatch(path), f"{command} read {path}"
    assert run.after - run.before <= set(case.outputs), \
        f"{command} left {sorted(run.after - run.before)}"
    assert not run.before - run.after, f"{command} removed {sorted(run.before - run.after)}"
    assert not run.left_in_scratch, f"{command} left {sorted(run.left_in_scratch)} in TMPDIR"


def _beside_an_output(path: str, outputs: set[str]) -> bool:
    """Whether `path` is the temporary file an output is written to before it is
    renamed into place (`.NAME.*.tmp` in the output's directory)."""
    folder, name = os.path.split(path)
    return any(os.path.dirname(output) == folder and name.startswith(
        "." + os.path.basename(output) + ".") and name.endswith(".tmp") for output in outputs)


READ_PREFIXES = (sys.prefix + os.sep, sys.base_prefix + os.sep, str(ROOT / "btverify") + os.sep,
                 str(ROOT / "btverify.egg-info") + os.sep, "/dev/urandom", "/dev/null")
"""Where btverify's own code lives (the interpreter, its packages, btverify itself)."""


def test_ctrl_c_while_btverify_is_being_imported_is_one_line_and_130(monkeypatch, capsys):
    from btverify import program

    real = builtins.__import__

    def interrupted(name, *args, **kwargs):
        if name == "btverify.cli":
            raise KeyboardInterrupt
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted)
    assert program.main() == 130
    assert capsys.readouterr().err == "btverify: interrupted\n"


SEARCHING_S = 6
"""When an explicit-engine run of `latched_sensors(22)` without limits is surely past
start-up (`auto` decides it in about 3 s, by the SMT engine)."""


def _stopped_program(directory: Path, signum: int, group: bool) -> tuple[int, str]:
    """Start `btverify check --engine explicit` (its report and traces to files) on a
    search that takes far longer than `SEARCHING_S`, send it `signum` then (to its
    process group when `group`, as a terminal's Ctrl-C does; else to the program only,
    as a CI runner may); its exit code and what it printed. Fails if a process of the
    run (its command's process) outlives it."""
    hostile_cases.write(Case("x", "y", hostile_cases.latched_sensors(22), ()), directory)
    err = directory / "err.txt"
    with open(err, "wb") as stderr:
        process = subprocess.Popen(
            [sys.executable, "-m", "btverify", "check", "t.xml", "--spec", "t.toml",
             "--engine", "explicit", "--output", "report.txt", "--trace-dir", "traces"],
            cwd=directory,
            stdout=subprocess.DEVNULL, stderr=stderr, start_new_session=True,
            env={**os.environ, "PYTHONPATH": str(ROOT)}, preexec_fn=_limits)
    try:
        time.sleep(SEARCHING_S)
        (os.killpg if group else os.kill)(process.pid, signum)
        code = process.wait(timeout=WALL_S)
        assert _group_ends(process.pid), "a process of the run outlived it"
    finally:
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return code, err.read_text(encoding="utf-8")


def _group_ends(group: int, within_s: float = 10) -> bool:
    """Whether process group `group` is empty within `within_s` (an orphan that has
    exited stays in it until init reaps it)."""
    ends = time.monotonic() + within_s
    while time.monotonic() < ends:
        try:
            os.killpg(group, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def _nothing_written(directory: Path) -> bool:
    traces = directory / "traces"
    return not (directory / "report.txt").exists() and \
        (not traces.exists() or not any(traces.iterdir()))


def test_ctrl_c_during_the_search_is_one_line_130_and_nothing_left(tmp_path):
    code, err = _stopped_program(tmp_path, signal.SIGINT, group=True)
    assert (code, err) == (130, "btverify: interrupted\n")
    assert _nothing_written(tmp_path)


def test_sigterm_to_the_program_stops_it_and_all_its_workers(tmp_path):
    code, err = _stopped_program(tmp_path, signal.SIGTERM, group=False)
    assert (code, err) == (130, "btverify: interrupted\n")
    assert _nothing_written(tmp_path)


def test_eight_check_runs_on_one_trace_dir_leave_whole_traces(tmp_path):
    """Each run writes its traces to a temporary file renamed into place: whichever
    run wins, the folder holds whole traces and nothing else, and the trace replays."""
    hostile_cases.write(Case("x", "y", {"t.xml": hostile_cases.TREE,
                                        "t.toml": hostile_cases.SPEC}, ()), tmp_path)
    program = [sys.executable, "-m", "btverify"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    runs = [subprocess.Popen(program + ["check", "t.xml", "--spec", "t.toml", "--trace-dir",
                                        "traces"], cwd=tmp_path, env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            for _ in range(8)]
    answers = [(run.wait(timeout=WALL_S * 2), run.stderr.read()) for run in runs]
    assert answers == [(1, b"")] * 8
    traces = tmp_path / "traces"
    assert sorted(p.name for p in traces.iterdir()) == [
        "never_moves.btlog", "never_moves.html", "never_moves.json"]
    json.loads((traces / "never_moves.json").read_text(encoding="utf-8"))
    replayed = subprocess.run(program + ["replay", "traces/never_moves.json"], cwd=tmp_path,
                              env=env, capture_output=True, timeout=WALL_S)
    assert replayed.returncode == 0, replayed.stdout + replayed.stderr
