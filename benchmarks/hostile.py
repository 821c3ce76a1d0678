"""Grow each hostile input family until btverify stops answering within its limits.

    .venv/bin/python benchmarks/hostile.py [--family NAME]... [--readme]

For each family of `tests/hostile_cases.py` (`FAMILIES`) it writes the input at growing
sizes and runs `btverify check` on it as a program (its own process, `--timeout 10`,
under a 3 GiB address-space cap and a 60 s wall-clock limit), recording the exit code,
the CPU time (user + system, of the process and the workers it waited for: the machine
is shared, so wall time measures the neighbours too), the wall time and the peak
resident memory (`ru_maxrss`). It prints one row per family: the largest size tried
and what btverify answered there (a size bound refusing it is an answer: exit 2 at
file:line:col; so is UNKNOWN at a limit, exit 3), the largest size btverify decided
(exit 0 or 1), with CPU time and peak memory, and the CPU time of the largest over the
smallest size of the same run (the baseline). `--readme` writes the table into the
"Hostile inputs" section of benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import ast
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests import hostile_cases  # noqa: E402

SIZES = {
    "instances (SubTree doubling levels)": (4, 8, 12, 16, 20, 30),
    "depth (SubTrees of 990 Inverters)": (1, 2, 3, 10, 60),
    "siblings": (10, 100, 1_000, 10_000, 100_000, 1_000_000),
    "attributes": (10, 100, 1_000, 10_000, 100_000, 1_000_000),
    "repair notes (bare &)": (100, 10_000, 1_000_000, 15_000_000),
    "script statements": (10, 100, 1_000, 4_000, 10_000, 100_000),
    "enum values": (10, 1_000, 100_000, 300_000),
    "properties": (10, 100, 1_000, 10_000),
    "import chain": (4, 16, 64, 256),
    "sensors read in one tick (check --engine explicit --timeout 5)": (4, 8, 12, 16, 20, 22, 24),
}
WALL_S = 60
ADDRESS_SPACE = 3 * 1024 ** 3
DECIDED = (0, 1)


@dataclass(frozen=True)
class Measure:
    size: int
    code: int | None
    seconds: float
    cpu_s: float
    peak_mib: float
    said: str


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))


def measure(family: str, size: int, scratch: Path) -> Measure:
    case = hostile_cases.FAMILIES[family](size)
    directory = scratch / f"{len(list(scratch.iterdir()))}"
    directory.mkdir()
    hostile_cases.write(case, directory)
    command = next(c for c in case.commands if c[0] == "check")
    if "--timeout" not in command:
        command = command + ("--timeout", "10")
    started = time.monotonic()
    process = subprocess.Popen([sys.executable, "-m", "btverify", *command], cwd=directory,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               preexec_fn=_limits, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        _, err = process.communicate(timeout=WALL_S)
        code = process.returncode
    except subprocess.TimeoutExpired:
        process.kill()
        _, err = process.communicate()
        code = None
    seconds = time.monotonic() - started
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    said = err.decode("utf-8", "replace").strip().splitlines()
    return Measure(size, code, seconds, usage.ru_utime + usage.ru_stime,
                   usage.ru_maxrss / 1024, said[0][:90] if said else "")


def family_row(family: str, scratch: Path) -> tuple[str, list[Measure]]:
    measures = []
    for size in SIZES[family]:
        measures.append(_isolated(family, size, scratch))
        if measures[-1].code is None:
            break
    return family, measures


def _isolated(family: str, size: int, scratch: Path) -> Measure:
    """`measure` in a child process of its own, so that `ru_maxrss` is this run's."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        result = measure(family, size, scratch)
        os.write(write, repr(result.__dict__).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        data = pipe.read()
    os.waitpid(pid, 0)
    return Measure(**ast.literal_eval(data))


def _outcome(m: Measure) -> str:
    if m.code is None:
        return f"no answer in {WALL_S} s"
    if m.code == 2:
        bound = re.search(r"error: (.*?)( \[|$)", m.said)
        return f"refused (exit 2): {bound.group(1) if bound else m.said}"
    if m.code == 3:
        limit = re.search(r"UNKNOWN: (.*?) reached", m.said)
        return f"UNKNOWN (exit 3){': ' + limit.group(1) if limit else ''}"
    return {0: "holds (exit 0)", 1: "violated (exit 1)"}.get(m.code, f"exit {m.code}")


def table(rows: list[tuple[str, list[Measure]]]) -> str:
    lines = ["| family | largest size tried | answer there | CPU | wall | peak RSS | "
             "largest size decided | its CPU | its peak RSS | CPU ratio largest/smallest |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for family, measures in rows:
        last = measures[-1]
        decided = [m for m in measures if m.code in DECIDED]
        best = decided[-1] if decided else None
        ratio = last.cpu_s / measures[0].cpu_s if measures[0].cpu_s else float("nan")
        lines.append(
            f"| {family} | {last.size:,} | {_outcome(last)} | {last.cpu_s:.1f} s | "
            f"{last.seconds:.1f} s | {last.peak_mib:.0f} MiB | "
            + (f"{best.size:,} | {best.cpu_s:.1f} s | {best.peak_mib:.0f} MiB"
               if best else "- | - | -")
            + f" | {ratio:.1f} |")
    return "\n".join(lines) + "\n"


def write_readme(text: str, command: str) -> None:
    readme = ROOT / "benchmarks" / "README.md"
    content = readme.read_text(encoding="utf-8")
    section = ("## Hostile inputs\n\n"
               "`benchmarks/hostile.py` grows each family of `tests/hostile_cases.py` "
               "and runs `btverify check` on it (its own process, `--timeout 10`, 3 GiB "
               "address space, 60 s wall clock). A size bound's refusal (exit 2 at "
               "file:line:col) and UNKNOWN at a limit (exit 3) are answers; 'decided' "
               "means exit 0 or 1. CPU is user + system time of btverify and its "
               "workers.\n\n"
               f"    {command}\n\n"
               "Measured on the shared 2-core machine, Python "
               f"{platform.python_version()}, {time.strftime('%Y-%m-%d')}:\n\n" + text)
    pattern = re.compile(r"## Hostile inputs\n.*?(?=\n## |\Z)", re.DOTALL)
    content = pattern.sub(section.rstrip() + "\n", content) if pattern.search(content) \
        else content.rstrip() + "\n\n" + section
    readme.write_text(content, encoding="utf-8")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--family", action="append", choices=list(SIZES))
    parser.add_argument("--readme", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        rows = [family_row(family, Path(scratch)) for family in args.family or SIZES]
    text = table(rows)
    sys.stdout.write(text)
    if args.readme:
        write_readme(text, "benchmarks/hostile.py --readme")


if __name__ == "__main__":
    main()
