"""The `btverify` command line: a dispatcher over `btverify.commands.*`.

Each subcommand module exposes `HELP` (one line), `add_arguments(parser)` and
`run(args) -> int`. This module owns only what is common to all of them: argument
parsing (the run-wide limits `--timeout` and `--max-memory` included), turning an
`InputError` into `file:line:col: error: ...` with exit code 2, a limit reached into
`UNKNOWN` with exit code 3, Ctrl-C into one line and exit code 130, and an
`InternalError` (or any exception that escapes, which is a bug of ours) into exit code
4, with the traceback only when `BTVERIFY_DEBUG` is set. Exit codes (DESIGN.md): 0 all
hold / clean, 1 a violation / error findings, 2 bad input or usage, 3 inconclusive, 4
internal error.

The command runs in a worker thread (with a stack deep enough for the deepest tree
accepted); the main thread watches the clock and the memory. A stage that does not look
at its `Budget` in time gets `LimitReached` raised in it (`PyThreadState_SetAsyncExc`),
as Ctrl-C gets `KeyboardInterrupt`, so its `finally` blocks remove what it was writing.
A stage inside a long C call holds the interpreter lock, so no thread of its process
can stop it: the `btverify` program therefore runs the command in a forked child, and
the parent, which only waits, ends a child that is still running `STOP_GRACE_S` after a
limit was passed (or after Ctrl-C), with the same message and exit code. Everything
printed goes through `errors.printable`.
"""

from __future__ import annotations

import argparse
import importlib
import io
import os
import signal
import sys
import threading
import time
import traceback
from typing import Iterable

from btverify import __version__
from btverify.errors import InputError, InternalError, printable
from btverify.limits import (Budget, LimitReached, UsageError, die_with_parent, parse_memory,
                             parse_timeout, raise_in, resident_bytes)

SUBCOMMANDS = ("check", "lint", "tree", "run", "replay", "show", "mutate", "monitor",
               "certify")

EXIT_INCONCLUSIVE = 3
EXIT_INPUT_ERROR = 2
EXIT_INTERNAL_ERROR = 4
EXIT_INTERRUPTED = 130

RECURSION_LIMIT = 50_000
STACK_BYTES = 512 * 1024 * 1024
"""The loader accepts trees nested up to `xmlsafe.MAX_DEPTH` (1000) levels; ticking one
(executor) and compiling one (symbolic tick) recurse along the tree, a few frames per
level, like BehaviorTree.CPP itself. A command therefore runs in a thread with a stack
large enough for that depth, rather than each stage carrying its own explicit stack."""

WATCH_EVERY_S = 0.05
"""How often the main thread looks at the clock and the memory of the run."""

LATE_S = 0.5
"""How long past its deadline a stage may run before `LimitReached` is raised in it."""

STOP_GRACE_S = 3.0
"""How long a stage interrupted that way may take to unwind before the process ends."""

PASS_ON_S = 0.5
"""How long the `btverify` process waits for its command's process to end on the
Ctrl-C a terminal sends them both before passing one on to it."""


class _Parser(argparse.ArgumentParser):
    """argparse exits with 2 on a usage error, which is our 'bad input' code."""


def _argument_type(parse, what: str):
    def convert(text: str):
        try:
            return parse(text)
        except UsageError as error:
            raise argparse.ArgumentTypeError(str(error)) from None
    convert.__name__ = what
    return convert


def _limit_arguments() -> argparse.ArgumentParser:
    limits = argparse.ArgumentParser(add_help=False)
    group = limits.add_argument_group("limits of the whole run")
    group.add_argument("--timeout", type=_argument_type(parse_timeout, "seconds"),
                       metavar="S", help="stop after S seconds in all (then UNKNOWN, exit 3)")
    group.add_argument("--max-memory", type=_argument_type(parse_memory, "memory size"),
                       metavar="SIZE", help="use at most SIZE of memory, e.g. 2G (default: "
                       "half the machine's memory; then UNKNOWN, exit 3)")
    return limits


def build_parser(commands: Iterable[str] = SUBCOMMANDS) -> argparse.ArgumentParser:
    """The whole command line. Every subcommand is listed; only those in `commands` get
    their own arguments, since building them may import what the command needs (its
    choices), which only that command should pay for."""
    parser = _Parser(prog="btverify",
                     description="Prove properties of BehaviorTree.CPP behaviour trees.")
    parser.add_argument("--version", action="version", version=f"btverify {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    limits = _limit_arguments()
    for name in SUBCOMMANDS:
        module = importlib.import_module(f"btverify.commands.{name}")
        command = sub.add_parser(name, help=module.HELP, description=module.HELP,
                                 parents=[limits])
        if name in commands:
            module.add_arguments(command)
        command.set_defaults(handler=module.run)
    return parser


def _command_named(argv: list[str]) -> tuple[str, ...]:
    """The subcommand `argv` runs (its first word that is not an option: the program's
    own options take no value), or none."""
    word = next((a for a in argv if not a.startswith("-")), None)
    return (word,) if word in SUBCOMMANDS else ()


def main(argv: list[str] | None = None) -> int:
    """Run one command. Called without `argv` (the `btverify` program), the process is
    the command's own: its address space is capped to the memory budget, and a run that
    cannot be stopped otherwise ends the process."""
    standalone = argv is None
    stdout, stderr = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = _EscapingStream(stdout), _EscapingStream(stderr)
    try:
        words = sys.argv[1:] if argv is None else argv
        args = build_parser(_command_named(words)).parse_args(argv)
        budget = Budget(args.timeout, args.max_memory)
        budget.current = f"running btverify {args.command}"
        args.budget = budget
        if standalone and hasattr(os, "fork"):
            return _in_child(args, budget)
        return _supervise(args, budget, standalone)
    except KeyboardInterrupt:  # while the command line is being read
        print("btverify: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout, sys.stderr = stdout, stderr


def _in_child(args: argparse.Namespace, budget: Budget) -> int:
    """Run the command in a forked child; wait for it, and end it if it overruns."""
    budget.share()
    sys.stdout.flush()
    sys.stderr.flush()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:
        code = EXIT_INTERNAL_ERROR
        try:
            die_with_parent(parent)
            code = _supervise(args, budget, standalone=True)
        except KeyboardInterrupt:  # before the command's thread started, or a second one
            print("btverify: interrupted", file=sys.stderr)
            code = EXIT_INTERRUPTED
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    return _guard(pid, budget)


def _guard(pid: int, budget: Budget) -> int:
    """The child's exit code; or, once it overruns a limit or an interruption by
    `STOP_GRACE_S`, kill it and say why. `SIGTERM` (a CI runner stopping the job) is
    passed on as Ctrl-C at once, so that the child removes what it was writing; Ctrl-C
    at a terminal reaches the child itself, so a `SIGINT` is passed on only when the
    child still runs `PASS_ON_S` later (it was sent to this process alone): a second
    one at once would interrupt the child's own unwinding."""
    interrupted: list[float] = []
    passed_on: list[int] = []

    def pass_on() -> None:
        if not passed_on:
            passed_on.append(signal.SIGINT)
            _signal(pid, signal.SIGINT)

    def interrupt(signum, frame) -> None:
        interrupted.append(time.monotonic())
        if signum != signal.SIGINT:
            pass_on()

    previous = signal.signal(signal.SIGINT, interrupt)
    terminate = signal.signal(signal.SIGTERM, interrupt)
    over_memory_since = None
    try:
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return _child_code(status)
            now = time.monotonic()
            if budget.deadline is not None and now > budget.deadline + LATE_S + STOP_GRACE_S:
                return _kill(pid, f"btverify: UNKNOWN: {budget.time_limit()} reached while "
                             f"{budget.shared_stage()}", EXIT_INCONCLUSIVE)
            if resident_bytes(pid) > budget.max_memory:
                over_memory_since = over_memory_since or now
                if now > over_memory_since + STOP_GRACE_S:
                    return _kill(pid, f"btverify: UNKNOWN: {budget.memory_limit()} reached "
                                 f"while {budget.shared_stage()}", EXIT_INCONCLUSIVE)
            if interrupted and now > interrupted[0] + PASS_ON_S:
                pass_on()
            if interrupted and now > interrupted[0] + STOP_GRACE_S:
                return _kill(pid, "btverify: interrupted", EXIT_INTERRUPTED)
            time.sleep(WATCH_EVERY_S)
    finally:
        signal.signal(signal.SIGINT, previous)
        signal.signal(signal.SIGTERM, terminate)


def _signal(pid: int, signum: int) -> None:
    try:
        os.kill(pid, signum)
    except ProcessLookupError:
        pass


def _kill(pid: int, message: str, code: int) -> int:
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass
    print(message, file=sys.stderr)
    return code


def _child_code(status: int) -> int:
    code = os.waitstatus_to_exitcode(status)
    if code >= 0:
        return code
    if -code == signal.SIGINT:
        return EXIT_INTERRUPTED
    print(f"btverify: internal error: the run ended by signal {-code}", file=sys.stderr)
    return EXIT_INTERNAL_ERROR


class _Command:
    """The command, run in the worker thread, and the exit code it answers. A limit or
    an interrupt is raised in the worker (`interrupt`) only while the command has not
    answered, so that none arrives after it, outside every handler (a traceback)."""

    def __init__(self, args: argparse.Namespace):
        self.args = args
        self.code: int | None = None
        self._lock = threading.Lock()
        self._answered = False

    def __call__(self) -> None:
        code = None
        try:
            code = _run(self.args)
            with self._lock:
                self._answered = True
        except LimitReached as reached:  # it arrived between `_run`'s handlers and here
            if code is None:
                print(f"btverify: UNKNOWN: {reached}", file=sys.stderr)
                code = EXIT_INCONCLUSIVE
        except KeyboardInterrupt:
            code = EXIT_INTERRUPTED if code is None else code
        self.code = code

    def interrupt(self, worker: threading.Thread, exception: type[BaseException],
                  arguments: tuple) -> None:
        with self._lock:
            if not self._answered:
                _raise_in(worker, exception, arguments)


def _supervise(args: argparse.Namespace, budget: Budget, standalone: bool) -> int:
    command = _Command(args)
    previous_limit = sys.getrecursionlimit()
    previous_stack = threading.stack_size(STACK_BYTES)
    if standalone:
        budget.cap_address_space(reserved=STACK_BYTES)
    try:
        sys.setrecursionlimit(max(previous_limit, RECURSION_LIMIT))
        worker = threading.Thread(target=command, name="btverify", daemon=True)
        worker.start()
        try:
            _watch(command, worker, budget, standalone)
        except KeyboardInterrupt:
            _stop(command, worker, KeyboardInterrupt, standalone, "btverify: interrupted",
                  EXIT_INTERRUPTED)
            print("btverify: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
    finally:
        threading.stack_size(previous_stack)
        sys.setrecursionlimit(previous_limit)
    return command.code if command.code is not None else EXIT_INTERNAL_ERROR


def _watch(command: _Command, worker: threading.Thread, budget: Budget,
           standalone: bool) -> None:
    """Wait for the worker; raise `LimitReached` in it once a limit is passed."""
    while worker.is_alive():
        worker.join(WATCH_EVERY_S)
        limit = _passed(budget) if worker.is_alive() else None
        if limit is not None:
            _stop(command, worker, LimitReached, standalone,
                  f"btverify: UNKNOWN: {limit} reached while {budget.current}",
                  EXIT_INCONCLUSIVE, (limit, budget.current))
            return


def _passed(budget: Budget) -> str | None:
    """The limit the run is past: its memory budget, or its deadline by `LATE_S`."""
    deadline = budget.deadline
    if deadline is not None and time.monotonic() > deadline + LATE_S:
        return budget.time_limit()
    limit = budget.exceeded()
    return limit if limit == budget.memory_limit() else None


def _stop(command: _Command, worker: threading.Thread, exception: type[BaseException],
          standalone: bool, message: str, code: int, arguments: tuple = ()) -> None:
    """Raise `exception` in the worker and wait for it to unwind; a worker that does not
    (it is inside a long C call) ends the process when it is the command's own."""
    command.interrupt(worker, exception, arguments)
    worker.join(STOP_GRACE_S)
    if worker.is_alive() and standalone:
        print(printable(message), file=sys.__stderr__, flush=True)
        os._exit(code)


def _raise_in(worker: threading.Thread, exception: type[BaseException],
              arguments: tuple) -> None:
    """Raise `exception(*arguments)` in `worker` at its next bytecode."""
    base = exception
    if arguments:
        exception = type(base.__name__, (base,),
                         {"__init__": lambda self: base.__init__(self, *arguments)})
    raise_in(worker.ident, exception)


def _run(args: argparse.Namespace) -> int:
    """Run the chosen subcommand, mapping failures to exit codes."""
    try:
        return args.handler(args)
    except InputError as error:
        print(str(error), file=sys.stderr)
        return EXIT_INPUT_ERROR
    except LimitReached as reached:
        print(f"btverify: UNKNOWN: {reached}", file=sys.stderr)
        return EXIT_INCONCLUSIVE
    except MemoryError:
        print(f"btverify: UNKNOWN: {args.budget.memory_limit()} reached while "
              f"{args.budget.current}", file=sys.stderr)
        return EXIT_INCONCLUSIVE
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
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


class _EscapingStream(io.TextIOBase):
    """A text stream that prints through `errors.printable`, and writes characters its
    encoding cannot hold as backslash escapes rather than failing."""

    def __init__(self, stream):
        self.stream = stream

    @property
    def encoding(self) -> str:
        return getattr(self.stream, "encoding", None) or "utf-8"

    def write(self, text: str) -> int:
        safe = printable(text)
        try:
            self.stream.write(safe)
        except UnicodeEncodeError:
            self.stream.write(safe.encode(self.encoding, "backslashreplace")
                              .decode(self.encoding))
        return len(text)

    def flush(self) -> None:
        self.stream.flush()

    def isatty(self) -> bool:
        return self.stream.isatty()


if __name__ == "__main__":
    sys.exit(main())
