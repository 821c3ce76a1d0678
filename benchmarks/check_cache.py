"""Checking every tree of the repository in one command: serial, parallel, and the
second run served from the content-keyed cache (`btverify.batch`).

    .venv/bin/python benchmarks/check_cache.py [FOLDER]
    # default: the trees of [tool.btverify] in pyproject.toml (`btverify check`)

Each run is a fresh `python -m btverify check [FOLDER] --format json` process (start-up
included, as in CI). Prints the CPU time of each run (user + system, the process and
its worker processes: the machine is shared, so wall time says more about the others'
load), its wall time, the CPU ratio to the serial cold run (the baseline), how many
trees each run took from the cache, and the start-up of the interpreter importing the
checker (the floor of any run)."""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(argv: list[str]) -> tuple[float, float, dict]:
    """(CPU seconds, wall seconds, the JSON report) of one `btverify check` process."""
    cpu, started = _children_cpu(), time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "btverify", "check", *argv,
                           "--format", "json"], cwd=ROOT, capture_output=True, text=True)
    elapsed, cpu = time.perf_counter() - started, _children_cpu() - cpu
    if done.returncode not in (0, 1, 3):
        raise SystemExit(f"check failed ({done.returncode}): {done.stderr}")
    return cpu, elapsed, json.loads(done.stdout)


def main() -> None:
    folder = sys.argv[1:2]
    with tempfile.TemporaryDirectory() as cache:
        runs = [("cold, serial (--jobs 1, no cache)", [*folder, "--jobs", "1", "--no-cache"]),
                ("cold, parallel (cache filled)", [*folder, "--cache-dir", cache]),
                ("warm: nothing changed (cache)", [*folder, "--cache-dir", cache])]
        results = [(label, *timed(argv)) for label, argv in runs]
    cpu = _children_cpu()
    subprocess.run([sys.executable, "-c", "import btverify.check"], cwd=ROOT, check=True)
    start_up = _children_cpu() - cpu
    baseline = results[0][1]
    trees = len(results[0][3]["trees"])
    properties = sum(len(t["properties"]) for t in results[0][3]["trees"])
    print(f"{folder[0] if folder else '[tool.btverify] trees'}: {trees} trees, "
          f"{properties} properties")
    print("| run | CPU time | wall time | CPU ratio to serial cold | trees from cache |")
    print("|---|---|---|---|---|")
    for label, seconds, wall, data in results:
        cached = sum(t["cached"] for t in data["trees"])
        print(f"| {label} | {seconds:.2f} s | {wall:.2f} s | {seconds / baseline:.3f} | "
              f"{cached} of {trees} |")
    print(f"| start-up alone (python -c 'import btverify.check') | {start_up:.2f} s | | "
          f"{start_up / baseline:.3f} | |")


if __name__ == "__main__":
    main()
