"""The cost of the built-in checks (`btverify.builtin_checks`) on `btverify check`.

    .venv/bin/python benchmarks/builtin_checks.py [--repeat R]

For each tree it runs `btverify.check.verify` with the built-in checks and without
them (`Options(builtin_checks=False)`), R times each after one warm-up run, and prints the best CPU time of
this process for both and their ratio (CPU time: the machine is shared, and contention
does not inflate it), with the verdicts of the built-in checks.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from btverify.check import Options, verify  # noqa: E402

CASES = (
    ("trees/idle.xml", "properties/idle.toml"),
    ("trees/look_for_user.xml", "properties/look_for_user.toml"),
    ("tests/data/check/patrol.xml", "tests/data/check/patrol.toml"),
)


def best_cpu(tree: str, spec: str, builtin: bool, repeat: int):
    times, report = [], None
    for _ in range(repeat):
        start = time.process_time()
        report = verify(str(ROOT / tree), str(ROOT / spec), Options(builtin_checks=builtin))
        times.append(time.process_time() - start)
    return min(times), report


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print("| tree | without (CPU s) | with (CPU s) | ratio | built-in verdicts |")
    print("|---|---|---|---|---|")
    for tree, spec in CASES:
        best_cpu(tree, spec, True, 1)  # warm-up: imports, caches
        without, _ = best_cpu(tree, spec, False, args.repeat)
        with_checks, report = best_cpu(tree, spec, True, args.repeat)
        verdicts = ", ".join(f"{r.name} {r.verdict.value}" for r in report.builtin)
        print(f"| {tree} | {without:.3f} | {with_checks:.3f} | "
              f"{with_checks / without:.2f} | {verdicts} |")


if __name__ == "__main__":
    main()
