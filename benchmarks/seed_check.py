"""CPU time of `check` on the seed trees (trees/idle.xml, trees/look_for_user.xml with
their specs in properties/), or on the deepest real trees of the corpus (`--trees deep`:
BehaVerify's MoVe4BT `bigger_fish_selector` at 50, 200 and 1000, up to 252 nested
Fallbacks, with an empty spec: the built-in checks only), here and, optionally, on a
baseline commit in the same run.

    .venv/bin/python benchmarks/seed_check.py [--trees seeds|deep] [--baseline COMMIT]
        [--repeat N] [--rounds R]

Each code base runs in its own process (`PYTHONPATH` pointing at its checkout; the
baseline is a temporary `git worktree` of COMMIT): one warm-up `verify` per tree, then
`--repeat` timed `verify` calls per tree, in-process (with the command line's recursion
limit and thread stack), keeping the least CPU time (`time.process_time`: the machine
is shared, wall time measures the neighbours). The processes of the two code bases
alternate for `--rounds` rounds and the best of all rounds is reported, with the ratio
of this checkout to the baseline.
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
_DEEP = "tests/corpus/verivital__behaverify@HEAD/REPRODUCIBILITY/2024_NFM/MoVe4BT_XML_Files/xml"
TREES = {
    "seeds": {f"{stem}.xml": (f"trees/{stem}.xml", f"properties/{stem}.toml")
              for stem in ("idle", "look_for_user")},
    "deep": {f"bigger_fish_selector__{n}": (f"{_DEEP}/MoVE4BT_bigger_fish_selector__{n}.xml",
                                            None) for n in (50, 200, 1000)},
}
"""Per set: name -> (tree, spec or None for an empty one), relative to this checkout."""

_CHILD = """
import json, sys, tempfile, threading, time
from btverify.check import verify
from btverify.cli import RECURSION_LIMIT, STACK_BYTES
root, repeat, trees = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
empty = tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False).name
best = {}
def run():
    for name, (tree, spec) in trees.items():
        tree, spec = f"{root}/{tree}", f"{root}/{spec}" if spec else empty
        verify(tree, spec)
        times = []
        for _ in range(repeat):
            started = time.process_time()
            verify(tree, spec)
            times.append(time.process_time() - started)
        best[name] = min(times)
sys.setrecursionlimit(RECURSION_LIMIT)
threading.stack_size(STACK_BYTES)
worker = threading.Thread(target=run)
worker.start()
worker.join()
print(json.dumps(best))
"""


def best_times(checkout: Path, trees: dict, repeat: int) -> dict[str, float]:
    """Least CPU seconds of one `verify` per tree, run by the code of `checkout` on the
    trees and specs of this checkout (so both code bases check the same input)."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    done = subprocess.run([sys.executable, "-c", _CHILD, str(ROOT), str(repeat),
                           json.dumps(trees)],
                          cwd=checkout, env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def measure(checkouts: dict[str, Path], trees: dict, repeat: int,
            rounds: int) -> dict[str, dict]:
    best: dict[str, dict[str, float]] = {name: {} for name in checkouts}
    for _ in range(rounds):
        for name, checkout in checkouts.items():
            for tree, seconds in best_times(checkout, trees, repeat).items():
                best[name][tree] = min(seconds, best[name].get(tree, seconds))
    return best


def report(best: dict[str, dict[str, float]], trees: dict) -> None:
    names = list(best)
    print("| tree | " + " | ".join(f"{n} (CPU s)" for n in names)
          + (" | ratio |" if len(names) == 2 else " |"))
    print("|---" * (len(names) + 1 + (len(names) == 2)) + "|")
    for tree in trees:
        row = [f"{best[n][tree]:.3f}" for n in names]
        if len(names) == 2:
            row.append(f"{best[names[0]][tree] / best[names[1]][tree]:.2f}")
        print(f"| {tree} | " + " | ".join(row) + " |")


def main() -> None:
    arguments = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    arguments.add_argument("--trees", choices=sorted(TREES), default="seeds")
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
            trees = TREES[options.trees]
            report(measure(checkouts, trees, options.repeat, options.rounds), trees)
        finally:
            if options.baseline:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                                str(base)], check=True)


if __name__ == "__main__":
    main()
