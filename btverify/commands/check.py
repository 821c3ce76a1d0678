"""`btverify check TREE.xml [--spec FILE] [--property NAME]... [--engine auto|explicit|smt]
[--format text|json] [--output FILE] [--trace-dir DIR] [--certificate DIR] [--max-states N] [--timeout S]
[--main-tree ID]`: prove or refute the properties of a spec (`btverify.check.verify`).

Exit codes: 0 every property holds, 1 one is violated, 3 none violated but one is
undecided (a limit was reached), 2 bad input, 4 internal error. The checker is imported
when the command runs, so that building the command line stays cheap.
"""

from __future__ import annotations

import argparse
import sys

from btverify.engines import registry

HELP = "check the properties of a spec on a behaviour tree"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", metavar="TREE.xml", help="the tree to check")
    parser.add_argument("--spec", metavar="FILE",
                        help="the spec (default: [tool.btverify] in pyproject.toml, "
                             "else properties/<tree stem>.toml)")
    parser.add_argument("--property", action="append", dest="properties", default=[],
                        metavar="NAME", help="check only this property (repeatable)")
    parser.add_argument("--engine", choices=registry.names(), default=registry.DEFAULT,
                        help="; ".join(f"{e.name}: {e.summary}" for e in registry.ENGINES)
                        + f" (default: {registry.DEFAULT})")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="report format (default: text)")
    parser.add_argument("--output", metavar="FILE",
                        help="write the report here (only replacing a previous report)")
    parser.add_argument("--trace-dir", metavar="DIR",
                        help="write each counterexample as DIR/<property>.json")
    parser.add_argument("--certificate", metavar="DIR",
                        help="write a proof certificate (SMT-LIB 2) for each property "
                             "the smt engine proves, for btverify certify DIR")
    parser.add_argument("--max-states", type=_positive_int, metavar="N",
                        help="explore at most N states per property (then UNKNOWN)")
    parser.add_argument("--timeout", type=_positive_float, metavar="S",
                        help="spend at most S seconds per property (then UNKNOWN)")
    parser.add_argument("--main-tree", metavar="ID",
                        help="the BehaviorTree ID to check (default: the spec's "
                             "main_tree, else the file's main tree)")


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive integer")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("must be positive")
    return value


def run(args: argparse.Namespace) -> int:
    from btverify import report as reports
    from btverify.check import Options, verify

    options = Options(properties=tuple(args.properties), engine=args.engine,
                      max_states=args.max_states, timeout_s=args.timeout,
                      main_tree=args.main_tree, trace_dir=args.trace_dir,
                      certificate_dir=args.certificate)
    report = verify(args.tree, args.spec, options)
    content = reports.RENDERERS[args.format](report)
    if args.output:
        reports.write(content, args.output)
    else:
        sys.stdout.write(content)
    return report.exit_code
