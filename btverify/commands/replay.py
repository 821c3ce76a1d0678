"""`btverify replay TRACE.json`: re-run a counterexample on the reference executor and
say whether it reproduces (exit 0) or not (exit 1)."""

from __future__ import annotations

import argparse

HELP = "re-run a counterexample trace on the reference executor"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", metavar="TRACE.json", help="a trace written by check")


def run(args: argparse.Namespace) -> int:
    from btverify.counterexample import read_trace, replay

    trace = read_trace(args.trace)
    outcome = replay(trace)
    if outcome.reproduced:
        print(f"reproduced: {len(trace.steps)} ticks of {trace.property} replay exactly "
              "on the reference executor")
        return 0
    print(f"NOT reproduced at tick {outcome.tick}: {outcome.difference}")
    return 1
