"""`btverify mutate TREE.xml... [--spec FILE] [--operator NAME]... [--limit N]
[--workers N | --scheduler tcp://HOST:PORT] [--format text|json|sarif] [--output FILE]
[--max-states N] [--timeout S] [--no-equivalence]`: how much of a plausible mistake
the spec's properties catch (`btverify.mutate`).

Exit codes: 0 every scored mutant is killed, 1 one survives, 3 none survives but a
limit left one undecided, 2 bad input, 4 internal error.
"""

from __future__ import annotations

import argparse
import sys

from btverify.commands import sources

HELP = "mutation testing: which mistakes in the tree would the spec's properties catch"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from btverify.mutate.names import OPERATORS

    parser.add_argument("trees", nargs="+", metavar="TREE.xml", help="the trees to mutate")
    parser.add_argument("--spec", metavar="FILE",
                        help="the spec for every tree (default: each tree's own, found as "
                             "btverify check finds it)")
    parser.add_argument("--operator", action="append", dest="operators", default=[],
                        choices=OPERATORS, metavar="NAME",
                        help="use only this operator (repeatable; default: all of "
                             + ", ".join(OPERATORS) + ")")
    parser.add_argument("--limit", type=_positive_int, metavar="N",
                        help="at most N mutants per tree, evenly spread")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_positive_int, metavar="N",
                       help="local worker processes (default: the machine's cores)")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="run the mutants on this Dask cluster (extra btverify[dask])")
    parser.add_argument("--format", choices=("text", "json", "sarif"), default="text")
    parser.add_argument("--output", metavar="FILE",
                        help="write the report here (only replacing a previous report)")
    parser.add_argument("--max-states", type=_positive_int, metavar="N",
                        help="per property and mutant (then UNKNOWN)")
    parser.add_argument("--mutant-timeout", type=_positive_float, metavar="S",
                        help="seconds per property and mutant (then UNKNOWN); --timeout "
                             "bounds the whole command")
    sources.add_arguments(parser)
    parser.add_argument("--no-equivalence", action="store_true",
                        help="do not look for equivalent mutants among the survivors")


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive integer")
    return value


def _positive_float(text: str) -> float:
    from btverify.limits import UsageError, parse_timeout
    try:
        return parse_timeout(text)
    except UsageError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def run(args: argparse.Namespace) -> int:
    from btverify.mutate import OPERATORS, campaign
    from btverify.mutate.report import RENDERERS, exit_code
    from btverify.outputfile import check_replaceable, write_output

    if args.output:
        check_replaceable(args.output, _is_report, "mutate report", OUTPUT_HINT)
    campaigns = campaign(list(args.trees), args.spec,
                         operators=tuple(args.operators) or OPERATORS, limit=args.limit,
                         workers=args.workers, scheduler=args.scheduler,
                         max_states=args.max_states, timeout_s=args.mutant_timeout,
                         equivalence=not args.no_equivalence,
                         sources=sources.flags(args))
    content = RENDERERS[args.format](campaigns)
    if args.output:
        write_output(args.output, content, _is_report, "mutate report", OUTPUT_HINT)
    else:
        sys.stdout.write(content)
    return exit_code(campaigns)


OUTPUT_HINT = "choose another --output file"


def _is_report(path: str) -> bool:
    """A previous `btverify mutate` report (text, JSON or SARIF)."""
    from btverify.mutate.report import FORMAT, MARKER

    try:
        with open(path, encoding="utf-8") as handle:
            head = handle.read(1 << 20)
    except (OSError, UnicodeDecodeError):
        return False
    return head.startswith(MARKER) or f'"{FORMAT}"' in head or '"name": "btverify"' in head
