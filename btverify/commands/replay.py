"""`btverify replay TRACE.json [--engine executor|btcpp] [--recorded]`: re-run a
counterexample on the reference executor and compare every tick with what the trace
records; with `--engine btcpp`, on BehaviorTree.CPP itself (`btverify.trace.btcpp`).

The trace's files (tree, includes, spec, imports) are found relative to the trace file;
when one differs from the copy the trace carries, the answer is "changed" (exit 1),
never "reproduced". `--recorded` replays the trace's own copies instead; files that are
gone are replaced by those copies too. Exit 0: reproduced; 1: not reproduced or changed.
"""

from __future__ import annotations

import argparse

HELP = "re-run a counterexample trace on the reference executor or BehaviorTree.CPP"
ENGINES = {"executor": "the reference executor", "btcpp": "BehaviorTree.CPP"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", metavar="TRACE.json", help="a trace written by check")
    parser.add_argument("--engine", choices=("executor", "btcpp"), default="executor",
                        help="replay on btverify's reference executor (default) or on "
                             "BehaviorTree.CPP 4.8.2 through behaviortreepy")
    parser.add_argument("--recorded", action="store_true",
                        help="replay the copies of the tree and spec the trace carries, "
                             "not the files on disk")


def run(args: argparse.Namespace) -> int:
    from btverify.trace.jsonio import read_trace
    from btverify.trace.replay import replay_files
    from btverify.trace.variables import variables_of

    trace = read_trace(args.trace, variables_of)
    outcome = replay_files(trace, recorded=args.recorded, engine=args.engine)
    if outcome.changed:
        print(f"CHANGED: {outcome.difference}; the trace says nothing about the files as "
              "they are now (check them again, or replay the trace's copies with "
              "--recorded)")
        return 1
    where = "the trace's recorded copies" if outcome.from_copies else "the files on disk"
    if outcome.reproduced:
        print(f"reproduced: {len(trace.steps)} ticks of {trace.property} replay exactly "
              f"on {ENGINES[args.engine]} ({where})")
        return 0
    print(f"NOT reproduced at tick {outcome.tick} on {ENGINES[args.engine]}: "
          f"{outcome.difference} ({where})")
    return 1
