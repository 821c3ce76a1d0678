"""The `btverify` command line: a dispatcher over `btverify.commands.*`.

Each subcommand module exposes `HELP` (one line), `add_arguments(parser)` and
`run(args) -> int`. This module owns only what is common to all of them: argument
parsing, turning an `InputError` into `file:line:col: error: ...` with exit code 2,
and an `InternalError` (or any exception that escapes, which is a bug of ours) into
exit code 4, with the traceback only when `BTVERIFY_DEBUG` is set. Exit codes (DESIGN.md): 0 all hold / clean,
1 a violation / error findings, 2 bad input or usage, 3 inconclusive, 4 internal error.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import threading
import traceback

from btverify import __version__
from btverify.errors import InputError, InternalError

SUBCOMMANDS = ("check", "lint", "tree", "run", "replay", "show", "certify")

EXIT_INPUT_ERROR = 2
EXIT_INTERNAL_ERROR = 4

RECURSION_LIMIT = 50_000
STACK_BYTES = 512 * 1024 * 1024
"""The loader accepts trees nested up to `xmlsafe.MAX_DEPTH` (1000) levels; ticking one
(executor) and compiling one (symbolic tick) recurse along the tree, a few frames per
level, like BehaviorTree.CPP itself. A command therefore runs in a thread with a stack
large enough for that depth, rather than each stage carrying its own explicit stack."""


class _Parser(argparse.ArgumentParser):
    """argparse exits with 2 on a usage error, which is our 'bad input' code."""


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="btverify",
                     description="Prove properties of BehaviorTree.CPP behaviour trees.")
    parser.add_argument("--version", action="version", version=f"btverify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMANDS:
        module = importlib.import_module(f"btverify.commands.{name}")
        command = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(command)
        command.set_defaults(handler=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    outcome: list[int] = []
    previous_limit = sys.getrecursionlimit()
    previous_stack = threading.stack_size(STACK_BYTES)
    try:
        sys.setrecursionlimit(max(previous_limit, RECURSION_LIMIT))
        worker = threading.Thread(target=lambda: outcome.append(_run(args)),
                                  name="btverify", daemon=True)
        worker.start()
        worker.join()
    except KeyboardInterrupt:  # delivered to the main thread; the daemon worker dies with us
        print("btverify: interrupted", file=sys.stderr)
        return 130
    finally:
        threading.stack_size(previous_stack)
        sys.setrecursionlimit(previous_limit)
    return outcome[0] if outcome else EXIT_INTERNAL_ERROR


def _run(args: argparse.Namespace) -> int:
    """Run the chosen subcommand, mapping failures to exit codes."""
    try:
        return args.handler(args)
    except InputError as error:
        print(str(error), file=sys.stderr)
        return EXIT_INPUT_ERROR
    except InternalError as error:
        print(f"btverify: internal error: {error}", file=sys.stderr)
        print("  this is a btverify bug; please report it with the files involved",
              file=sys.stderr)
        return EXIT_INTERNAL_ERROR
    except Exception as error:  # a bug of ours: say so, briefly, unless asked for detail
        print(f"btverify: internal error: {type(error).__name__}: {error}", file=sys.stderr)
        if os.environ.get("BTVERIFY_DEBUG"):
            traceback.print_exc()
        else:
            print("  this is a btverify bug; set BTVERIFY_DEBUG=1 for the traceback and "
                  "please report it with the files involved", file=sys.stderr)
        return EXIT_INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
