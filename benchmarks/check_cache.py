"""Checking every tree of the repository in one command: serial, parallel, and the
second run served from the content-keyed cache (`btverify.batch`).

    .venv/bin/python benchmarks/check_cache.py [FOLDER]   # default: trees/

Each run is a fresh `python -m btverify check FOLDER --format json` process (start-up
included, as in CI). Prints the wall time of each run, its ratio to the serial cold run
(the baseline), how many trees each run took from the cache, and the start-up time of
the interpreter importing the checker (the floor of any run)."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def timed(argv: list[str]) -> tuple[float, dict]:
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "btverify", "check", *argv,
                           "--format", "json"], cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - started
    if done.returncode not in (0, 1, 3):
        raise SystemExit(f"check failed ({done.returncode}): {done.stderr}")
    return elapsed, json.loads(done.stdout)


def main() -> None:
    folder = sys.argv[1] if len(sys.argv) > 1 else "trees"
    with tempfile.TemporaryDirectory() as cache:
        runs = [("cold, serial (--jobs 1, no cache)", [folder, "--jobs", "1", "--no-cache"]),
                ("cold, parallel (cache filled)", [folder, "--cache-dir", cache]),
                ("warm: nothing changed (cache)", [folder, "--cache-dir", cache])]
        results = [(label, *timed(argv)) for label, argv in runs]
    started = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import btverify.check"], cwd=ROOT, check=True)
    start_up = time.perf_counter() - started
    baseline = results[0][1]
    trees = len(results[0][2]["trees"])
    properties = sum(len(t["properties"]) for t in results[0][2]["trees"])
    print(f"{folder}: {trees} trees, {properties} properties")
    print("| run | wall time | ratio to serial cold | trees from cache |")
    print("|---|---|---|---|")
    for label, seconds, data in results:
        cached = sum(t["cached"] for t in data["trees"])
        print(f"| {label} | {seconds:.2f} s | {seconds / baseline:.2f} | {cached} of {trees} |")
    print(f"| start-up alone (python -c 'import btverify.check') | {start_up:.2f} s | "
          f"{start_up / baseline:.2f} | |")


if __name__ == "__main__":
    main()
