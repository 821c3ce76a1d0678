"""`btverify show TRACE.json [--btlog FILE.btlog] [--html FILE.html]`: a counterexample
written by `check --trace-dir`, as a timeline (the same table `check` prints); `--btlog`
also writes it as a Groot2 log (BehaviorTree.CPP's FileLogger2 format,
`btverify.trace.btlog`), `--html` as a self-contained HTML timeline
(`btverify.trace.html`)."""

from __future__ import annotations

import argparse

HELP = "print a counterexample trace as a timeline"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", metavar="TRACE.json", help="a trace written by check")
    parser.add_argument("--btlog", metavar="FILE.btlog",
                        help="also write the counterexample as a Groot2 log")
    parser.add_argument("--html", metavar="FILE.html",
                        help="also write the counterexample as an HTML timeline")


def run(args: argparse.Namespace) -> int:
    from btverify.trace.jsonio import read_trace
    from btverify.trace.timeline import describe
    from btverify.trace.variables import variables_of

    trace = read_trace(args.trace, variables_of)
    print(f"tree {trace.tree} (main tree {trace.main_tree}), spec {trace.spec}")
    print(f"property {trace.property}: {trace.formula}")
    print(describe(trace))
    if args.btlog:
        from btverify.trace.btlog import write_btlog
        write_btlog(trace, args.btlog)
        print(f"Groot2 log written to {args.btlog}")
    if args.html:
        from btverify.trace.html import write_html
        write_html(trace, args.html)
        print(f"HTML timeline written to {args.html}")
    return 0
