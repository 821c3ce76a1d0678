"""`python -m tests.campaign --minutes M`: the differential tests with random seeds until
the budget is spent.

Each round runs the differential test files under the `campaign` hypothesis profile with a
fresh seed (printed, so a round can be re-run with `--seed`). A failing round's output,
with its falsifying example, is kept under `--found` (default `tests/campaign/found/`);
the example goes into the test as an `@example` so that the suite replays it for ever.
Exit status 0 when every round passed, 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import time
from pathlib import Path

TESTS = Path(__file__).resolve().parent.parent
ROOT = TESTS.parent
DIFFERENTIAL_TESTS = (
    "test_differential_btcpp.py",
    "test_ts_vs_executor.py",
    "test_script_btcpp.py",
    "test_expand_differential.py",
    "test_properties_automaton.py",
    "test_ir_codegen.py",
)


def arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m tests.campaign", description=__doc__)
    parser.add_argument("--minutes", type=float, required=True, help="time budget")
    parser.add_argument("--seed", type=int, help="seed of the first round (default: random)")
    parser.add_argument("--tests", nargs="+", default=list(DIFFERENTIAL_TESTS),
                        help="test files under tests/ to run")
    parser.add_argument("--found", type=Path, default=TESTS / "campaign" / "found",
                        help="directory for the output of failing rounds")
    return parser.parse_args(argv)


def run_round(files: list[str], seed: int, seconds: float) -> subprocess.CompletedProcess:
    """One pass of `files` under the campaign profile with `seed`, killed after `seconds`."""
    env = dict(os.environ, BTVERIFY_HYPOTHESIS_PROFILE="campaign")
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
               f"--hypothesis-seed={seed}", *[str(TESTS / name) for name in files]]
    try:
        return subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True,
                              timeout=max(seconds, 1.0))
    except subprocess.TimeoutExpired as stopped:
        output = stopped.stdout.decode() if isinstance(stopped.stdout, bytes) else stopped.stdout
        return subprocess.CompletedProcess(command, None, output or "", "")


def main(argv: list[str] | None = None) -> int:
    options = arguments(argv)
    deadline = time.monotonic() + 60 * options.minutes
    seed = options.seed if options.seed is not None else random.SystemRandom().randrange(2**32)
    failed = rounds = 0
    while time.monotonic() < deadline:
        result = run_round(options.tests, seed, deadline - time.monotonic())
        if result.returncode is None:
            print(f"seed {seed}: budget spent during the round (not counted)")
            break
        rounds += 1
        summary = (result.stdout.strip().splitlines() or ["(no output)"])[-1]
        print(f"seed {seed}: {summary}", flush=True)
        if result.returncode != 0:
            failed += 1
            options.found.mkdir(parents=True, exist_ok=True)
            (options.found / f"seed-{seed}.log").write_text(result.stdout + result.stderr)
        seed = (seed + 1) % 2**32
    print(f"{rounds} rounds, {failed} failed" + (f"; output in {options.found}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
