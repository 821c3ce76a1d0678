"""`btverify show TRACE.json`: a counterexample written by `check --trace-dir`, as a
timeline (the same table `check` prints)."""

from __future__ import annotations

import argparse

HELP = "print a counterexample trace as a timeline"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", metavar="TRACE.json", help="a trace written by check")


def run(args: argparse.Namespace) -> int:
    from btverify.trace.jsonio import read_trace
    from btverify.trace.timeline import describe

    trace = read_trace(args.trace)
    print(f"tree {trace.tree} (main tree {trace.main_tree}), spec {trace.spec}")
    print(f"property {trace.property}: {trace.formula}")
    print(describe(trace))
    return 0
