"""One time limit and one memory budget for a whole run.

A `Budget` is made once per command (the CLI builds it from `--timeout` and
`--max-memory`) and handed to every stage: loading, expansion, compilation, automaton
construction, search and trace rebuilding. Stages say what they are doing with
`budget.stage(...)` and call `budget.check()` in their long loops; a limit reached raises
`LimitReached`, which the caller turns into an UNKNOWN verdict (exit 3) that says which
limit was reached and during which stage.

`LimitReached` derives from `BaseException`, like `KeyboardInterrupt`, so that no
`except Exception` inside a stage can swallow it; the CLI also raises it asynchronously
in the worker thread when a stage does not look at the clock (see `btverify.cli`).

The memory budget counts the resident memory of the process (`/proc/self/statm`), and an
address-space limit (`RLIMIT_AS`) a little above it turns a sudden allocation past the
budget into a `MemoryError`, which is reported the same way. The default budget is half
the machine's physical memory, and never more than an address-space limit already in
force leaves free.
"""

from __future__ import annotations

import ctypes
import math
import mmap
import os
import re
import resource
import signal
import time
from contextlib import contextmanager
from typing import Iterator

DEFAULT_MEMORY_FRACTION = 0.5
"""The default memory budget, as a fraction of the machine's physical memory."""

MIN_MEMORY_BYTES = 64 * 1024 * 1024
"""The smallest `--max-memory` accepted: below it Python itself cannot start a run."""

ADDRESS_SPACE_SLACK = 256 * 1024 * 1024
"""Address space granted beyond the budget (allocator arenas, shared libraries)."""

_UNITS = {"": 1, "k": 1024, "m": 1024 ** 2, "g": 1024 ** 3, "t": 1024 ** 4}
_SIZE = re.compile(r"\s*([0-9]+(?:\.[0-9]+)?)\s*([kmgt]?)(?:i?b)?\s*", re.IGNORECASE)
_SHARED_BYTES = 512
_PAGE = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096


class LimitReached(BaseException):
    """A run-wide limit was reached: `limit` says which ("time limit of 5 s"), `stage`
    what the run was doing."""

    def __init__(self, limit: str, stage: str):
        super().__init__(f"{limit} reached while {stage}")
        self.limit = limit
        self.stage = stage


class UsageError(ValueError):
    """A limit given on the command line that is not a limit (nan, negative, inf)."""


def parse_timeout(text: str) -> float:
    """Seconds: a positive, finite number."""
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(value) or value <= 0:
        raise UsageError("must be a positive, finite number of seconds")
    return value


def parse_memory(text: str) -> int:
    """Bytes, from `2G`, `512M`, `1.5GiB`, `800000000` (units are powers of 1024)."""
    match = _SIZE.fullmatch(text)
    if not match:
        raise UsageError(f"{text!r} is not a memory size (examples: 512M, 2G)")
    value = float(match.group(1)) * _UNITS[match.group(2).lower()]
    if not math.isfinite(value) or value < MIN_MEMORY_BYTES:
        raise UsageError(f"must be at least {MIN_MEMORY_BYTES // 1024 ** 2}M")
    return int(value)


def resident_bytes(pid: int | None = None) -> int:
    """The resident memory of this process (or of `pid`) now (0 where /proc is not
    available)."""
    try:
        with open(f"/proc/{pid or 'self'}/statm", "rb") as handle:
            return int(handle.read().split()[1]) * _PAGE
    except (OSError, IndexError, ValueError):
        return 0


def _address_space() -> int:
    try:
        with open("/proc/self/statm", "rb") as handle:
            return int(handle.read().split()[0]) * _PAGE
    except (OSError, IndexError, ValueError):
        return 0


_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int) -> None:
    """Have this (forked) process killed when `parent`, the process that forked it, ends
    in any way, a `SIGKILL` included; end it now if `parent` has already gone. Linux
    only (elsewhere a no-op): a supervisor stopped by the CI runner, or a command
    stopped at its limit, leaves no worker behind."""
    try:
        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:
        os._exit(128 + signal.SIGKILL)


def raise_in(thread: int, exception: type[BaseException] | None) -> None:
    """Raise `exception` in the thread of ident `thread` at its next bytecode (None:
    withdraw one raised so and not yet delivered). A thread inside a long C call gets it
    only when the call returns."""
    ctypes.pythonapi.PyThreadState_SetAsyncExc(
        ctypes.c_ulong(thread), None if exception is None else ctypes.py_object(exception))


def default_memory() -> int:
    """Half the physical memory, within what an address-space limit in force leaves."""
    try:
        physical = os.sysconf("SC_PHYS_PAGES") * _PAGE
    except (ValueError, OSError, AttributeError):
        physical = 8 * 1024 ** 3
    budget = int(physical * DEFAULT_MEMORY_FRACTION)
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft != resource.RLIM_INFINITY:
        budget = min(budget, max(soft - _address_space() - ADDRESS_SPACE_SLACK,
                                 MIN_MEMORY_BYTES))
    return budget


def describe_bytes(count: int) -> str:
    for unit, size in (("G", 1024 ** 3), ("M", 1024 ** 2), ("K", 1024)):
        if count >= size:
            return f"{count / size:.4g}{unit}"
    return f"{count} bytes"


class Budget:
    """The limits of one run. `timeout_s` None: no time limit; `max_memory` bytes."""

    def __init__(self, timeout_s: float | None = None, max_memory: int | None = None):
        self.timeout_s = timeout_s
        self.max_memory = max_memory if max_memory is not None else default_memory()
        self.started = time.monotonic()
        self.peak = 0
        self._shared: mmap.mmap | None = None
        self._current = "starting"

    @property
    def current(self) -> str:
        """What the run is doing ("compiling the tree"), for messages."""
        return self._current

    @current.setter
    def current(self, doing: str) -> None:
        self._current = doing
        if self._shared is not None:
            data = doing.encode("utf-8", "replace")[:_SHARED_BYTES - 2]
            self._shared[:2 + len(data)] = len(data).to_bytes(2, "little") + data

    def share(self) -> None:
        """Keep `current` in memory shared with processes forked from now on, so that a
        supervising parent can name the stage of a child it has to stop."""
        self._shared = mmap.mmap(-1, _SHARED_BYTES)
        self.current = self._current

    def shared_stage(self) -> str:
        """`current` as the last process that set it left it."""
        if self._shared is None:
            return self._current
        size = int.from_bytes(self._shared[:2], "little")
        return self._shared[2:2 + size].decode("utf-8", "replace")

    @property
    def deadline(self) -> float | None:
        return None if self.timeout_s is None else self.started + self.timeout_s

    def remaining(self) -> float | None:
        """Seconds left (never negative), None without a time limit."""
        if self.deadline is None:
            return None
        return max(self.deadline - time.monotonic(), 0.0)

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    def time_limit(self) -> str:
        return f"time limit of {self.timeout_s:g} s"

    def memory_limit(self) -> str:
        return f"memory limit of {describe_bytes(self.max_memory)}"

    def exceeded(self) -> str | None:
        """Which limit is reached now, if one is."""
        if self.deadline is not None and time.monotonic() >= self.deadline:
            return self.time_limit()
        used = resident_bytes()
        self.peak = max(self.peak, used)
        if used > self.max_memory:
            return self.memory_limit()
        return None

    def check(self) -> None:
        """Raise `LimitReached` when a limit is reached."""
        limit = self.exceeded()
        if limit is not None:
            raise LimitReached(limit, self.current)

    @contextmanager
    def stage(self, doing: str) -> Iterator[None]:
        """Run a stage ("compiling the tree"): checked on entry, named in messages."""
        outer, self.current = self.current, doing
        self.check()
        try:
            yield
        finally:
            self.current = outer

    def cap_address_space(self, reserved: int = 0) -> None:
        """Make an allocation far past the budget a `MemoryError` rather than the end of
        the machine: limit the address space to what is mapped now, plus `reserved`
        (address space about to be mapped, such as a thread's stack), plus the budget.
        Only for a process that runs one command: the limit stays for its lifetime."""
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        wanted = _address_space() + reserved + self.max_memory + ADDRESS_SPACE_SLACK
        if soft != resource.RLIM_INFINITY:
            wanted = min(wanted, soft)
        if hard != resource.RLIM_INFINITY:
            wanted = min(wanted, hard)
        try:
            resource.setrlimit(resource.RLIMIT_AS, (wanted, hard))
        except (ValueError, OSError):
            pass
