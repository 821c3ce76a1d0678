"""CPU time of `check` on the seed trees (trees/idle.xml, trees/look_for_user.xml with
their specs in properties/), here and, optionally, on a baseline commit in the same run.

    .venv/bin/python benchmarks/seed_check.py [--baseline COMMIT] [--repeat N] [--rounds R]

Each code base runs in its own process (`PYTHONPATH` pointing at its checkout; the
baseline is a temporary `git worktree` of COMMIT): one warm-up `verify` per tree, then
`--repeat` timed `verify` calls per tree, in-process, keeping the least CPU time
(`time.process_time`: the machine is shared, wall time measures the neighbours). The
processes of the two code bases alternate for `--rounds` rounds and the best of all
rounds is reported, with the ratio of this checkout to the baseline.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SEEDS = ("idle", "look_for_user")

_CHILD = """
import json, sys, time
from btverify.check import verify
root, repeat, seeds = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
best = {}
for stem in seeds:
    tree, spec = f"{root}/trees/{stem}.xml", f"{root}/properties/{stem}.toml"
    verify(tree, spec)
    times = []
    for _ in range(repeat):
        started = time.process_time()
        verify(tree, spec)
        times.append(time.process_time() - started)
    best[stem] = min(times)
print(json.dumps(best))
"""


def best_times(checkout: Path, repeat: int) -> dict[str, float]:
    """Least CPU seconds of one `verify` per seed tree, run by the code of `checkout`
    on the trees and specs of this checkout (so both code bases check the same input)."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    done = subprocess.run([sys.executable, "-c", _CHILD, str(ROOT), str(repeat), *SEEDS],
                          cwd=checkout, env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def measure(checkouts: dict[str, Path], repeat: int, rounds: int) -> dict[str, dict]:
    best: dict[str, dict[str, float]] = {name: {} for name in checkouts}
    for _ in range(rounds):
        for name, checkout in checkouts.items():
            for stem, seconds in best_times(checkout, repeat).items():
                best[name][stem] = min(seconds, best[name].get(stem, seconds))
    return best


def report(best: dict[str, dict[str, float]]) -> None:
    names = list(best)
    print("| tree | " + " | ".join(f"{n} (CPU s)" for n in names)
          + (" | ratio |" if len(names) == 2 else " |"))
    print("|---" * (len(names) + 1 + (len(names) == 2)) + "|")
    for stem in SEEDS:
        row = [f"{best[n][stem]:.3f}" for n in names]
        if len(names) == 2:
            row.append(f"{best[names[0]][stem] / best[names[1]][stem]:.2f}")
        print(f"| {stem}.xml | " + " | ".join(row) + " |")


def main() -> None:
    arguments = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    arguments.add_argument("--baseline", help="a commit to compare with (e.g. f21f77c)")
    arguments.add_argument("--repeat", type=int, default=5)
    arguments.add_argument("--rounds", type=int, default=2)
    options = arguments.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        checkouts = {"this checkout": ROOT}
        if options.baseline:
            base = Path(scratch) / "baseline"
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q",
                            str(base), options.baseline], check=True)
            checkouts[f"baseline {options.baseline}"] = base
        try:
            report(measure(checkouts, options.repeat, options.rounds))
        finally:
            if options.baseline:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                                str(base)], check=True)


if __name__ == "__main__":
    main()
