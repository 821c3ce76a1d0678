"""`python -m tests.campaign --minutes M`: the soundness campaign, until the budget is spent.

1. The check-level differential test (`differential.check_case`) on random cases, seeds
   counting up from `--seed` (random by default), for `--check-share` of the budget. Each
   case is `trees.PROPERTIES` tree/property pairs; a case with a finding (or on which the
   harness itself fails) is written, with its findings,
   to `--found`/case-SEED.json. Copied into `tests/campaign/regressions/`, the suite
   replays it on every run (`tests/test_check_differential.py`).
2. Rounds of the other differential test files under the `campaign` hypothesis profile,
   each with a fresh seed (printed; `pytest --hypothesis-seed=S` with
   `BTVERIFY_HYPOTHESIS_PROFILE=campaign` re-runs one). A failing round's output, with
   its shrunk falsifying example, goes to `--found`/seed-SEED.log; the example goes into
   the test as an `@example`, so that the suite replays it for ever.
Exit status 0 when nothing failed, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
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
    "test_engine_layered_image.py",
    "test_ir_regional.py",
    "test_engine_safety_together.py",
    "test_ir_relevance.py",
)


def arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m tests.campaign", description=__doc__)
    parser.add_argument("--minutes", type=float, required=True, help="time budget")
    parser.add_argument("--seed", type=int, help="seed of the first round (default: random)")
    parser.add_argument("--tests", nargs="*", default=list(DIFFERENTIAL_TESTS),
                        help="test files under tests/ to run")
    parser.add_argument("--found", type=Path, default=TESTS / "campaign" / "found",
                        help="directory for the output of failing rounds")
    parser.add_argument("--check-share", type=float, default=0.6,
                        help="part of the budget for the check-level differential test")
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


def check_campaign(first_seed: int, seconds: float, found: Path) -> int:
    """Random check-level cases for `seconds`; returns the number of failing cases."""
    sys.path.insert(0, str(TESTS))
    from campaign.differential import Outcome, check_case
    from campaign.trees import case_to_json, random_case

    deadline = time.monotonic() + seconds
    counts: dict[str, int] = {}
    cases = failed = refused = timed_out = engine_runs = 0
    seed = first_seed
    with tempfile.TemporaryDirectory() as workdir:
        while time.monotonic() < deadline:
            case = random_case(seed, havoc_controls=True)
            try:
                outcome = check_case(case, workdir)
            except Exception as error:  # the harness's own failure: kept like a finding
                outcome = Outcome(seed, findings=[f"harness error: {error!r}"])
            cases += 1
            engine_runs += outcome.engine_runs
            refused += outcome.refused is not None
            timed_out += outcome.timed_out
            for verdict in outcome.verdicts.values():
                counts[verdict] = counts.get(verdict, 0) + 1
            if outcome.findings:
                failed += 1
                found.mkdir(parents=True, exist_ok=True)
                (found / f"case-{seed}.json").write_text(json.dumps(
                    dict(case_to_json(case), findings=outcome.findings), indent=1))
                print(f"case {seed}: {len(outcome.findings)} finding(s): "
                      f"{outcome.findings[0][:300]}", flush=True)
            if cases % 100 == 0:
                print(f"{cases} cases, {sum(counts.values())} pairs so far", flush=True)
            seed = (seed + 1) % 2**32
    pairs = sum(counts.values())
    print(f"check-level differential: seeds {first_seed}..{seed - 1}: {cases} cases, "
          f"{pairs} tree/property pairs judged ({', '.join(f'{v} {k}' for k, v in sorted(counts.items()))}), "
          f"{refused} cases refused by btverify, {timed_out} cases timed out (all UNKNOWN), {engine_runs} runs replayed on BT.CPP, "
          f"{failed} cases with findings", flush=True)
    return failed


def main(argv: list[str] | None = None) -> int:
    options = arguments(argv)
    budget = 60 * options.minutes
    started = time.monotonic()
    seed = options.seed if options.seed is not None else random.SystemRandom().randrange(2**32)
    failed = 0
    if options.check_share > 0:
        failed = check_campaign(seed, budget * options.check_share, options.found)
    deadline = started + budget
    rounds = 0
    while time.monotonic() < deadline and options.tests:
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
    print(f"{rounds} hypothesis rounds; {failed} failures"
          + (f"; output in {options.found}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
