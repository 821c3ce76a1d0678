"""The `auto` engine: the explicit and the SMT engine on one query, side by side.

The explicit engine first runs alone for `HEAD_START_S` seconds: most queries over a
well-sliced tree are decided within it, and forking a solver for them would only slow
them down. Then, with two cores or more, the SMT engine runs in a forked child process
while the explicit engine goes on in this one (so the `Session`'s explored states stay
here for the next query, and the states explored in the head start are not explored
again); with one core, or in a daemonic process (a worker of a process pool or of a Dask
cluster, which may not fork), the explicit engine runs first within `_SOLO_STATES` states (or
half the time limit) and the SMT engine then gets what is left. The first conclusive
answer (HOLDS or VIOLATED) wins and the result names the engine that gave it: the other
is stopped. A thread of this process receives the SMT engine's answer; a conclusive one
stops the explicit engine at once, wherever it is (inside the listing of one state's
millions of successors too): the thread raises `_Decided` in the thread running the
race (`PyThreadState_SetAsyncExc`, as the command line raises its limits), only while
the race is armed, and a pending one is withdrawn when it is disarmed. When both have
answered conclusively they must agree: a disagreement is an `InternalError` naming both
answers. Neither conclusive: UNKNOWN, with both reasons.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time

from btverify.engines import EngineResult, Limits, Progress, Query, Session, Verdict
from btverify.engines.registry import engine_named
from btverify.errors import InternalError
from btverify.limits import die_with_parent, raise_in

_SOLO_STATES = 200_000
HEAD_START_S = 2.0
"""Seconds the explicit engine runs alone before the SMT engine joins it."""


class _Decided(BaseException):
    """Raised in the explicit engine by the thread that received the SMT engine's
    answer. A `BaseException`, so that no handler of the engine's own takes it for one
    of its errors."""


def check(query: Query, limits: Limits = Limits(), progress: Progress | None = None,
          session: Session | None = None) -> EngineResult:
    session = session or Session()
    started = time.perf_counter()
    head = Limits(limits.max_states, HEAD_START_S if limits.timeout_s is None
                  else min(HEAD_START_S, limits.timeout_s))
    first = engine_named("explicit").run(query, head, progress, session)
    if first.verdict is not Verdict.UNKNOWN or _exhausted(limits, started):
        return first
    rest = _remaining(limits, started)
    if _cores() < 2 or multiprocessing.current_process().daemon:
        return _one_after_the_other(query, rest, progress, session)
    return _side_by_side(query, rest, progress, session)


def certificate_for(query: Query, decided: EngineResult, limits: Limits) -> str:
    """For a HOLDS the explicit engine decided (it writes no certificate), run the SMT
    engine's proof within `limits` (`check --certificate`: half the time left, at most `check.CERTIFICATE_S`) and attach its certificate to `decided`; the two
    must agree (`InternalError` otherwise). Returns "" when a certificate is attached,
    else why not."""
    proof = engine_named("smt").run(query, limits)
    _agree(decided, proof)
    if proof.certificate is None:
        return (f"no certificate: the smt engine did not prove it within "
                f"{limits.timeout_s or 0:.0f} s ({proof.reason or 'no proof'})")
    decided.certificate = proof.certificate
    return ""


def _remaining(limits: Limits, started: float) -> Limits:
    if limits.timeout_s is None:
        return limits
    return Limits(limits.max_states,
                  max(limits.timeout_s - (time.perf_counter() - started), 0.001))


def _exhausted(limits: Limits, started: float) -> bool:
    """Whether the head start already used the caller's whole time limit."""
    return limits.timeout_s is not None and time.perf_counter() - started >= limits.timeout_s


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _one_after_the_other(query, limits: Limits, progress, session) -> EngineResult:
    started = time.perf_counter()
    solo = Limits(min(limits.max_states or _SOLO_STATES, _SOLO_STATES),
                  None if limits.timeout_s is None else limits.timeout_s / 2)
    first = engine_named("explicit").run(query, solo, progress, session)
    if first.verdict is not Verdict.UNKNOWN:
        return first
    left = None if limits.timeout_s is None else \
        max(limits.timeout_s - (time.perf_counter() - started), 0.001)
    second = engine_named("smt").run(query, Limits(limits.max_states, left), None, session)
    return _combined(first, second)


def _smt_child(connection, parent: int, query, limits: Limits) -> None:
    die_with_parent(parent)
    try:
        connection.send(("result", engine_named("smt").run(query, limits)))
    except BaseException as error:  # reported to the parent, which raises it
        connection.send(("error", error))
    finally:
        connection.close()


def _side_by_side(query, limits: Limits, progress, session) -> EngineResult:
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_smt_child, args=(sender, os.getpid(), query, limits),
                            daemon=True)
    child.start()
    sender.close()
    watch = _Watch(receiver, threading.get_ident())
    try:
        watch.start()
        return _race(query, limits, progress, session, watch)
    finally:
        watch.disarm()
        if child.is_alive():
            child.kill()
        child.join()
        watch.join()
        receiver.close()


class _Watch(threading.Thread):
    """Receives the SMT engine's one message, ("result", EngineResult) or ("error",
    exception). While armed, a conclusive result or an error raises `_Decided` in the
    racing thread (`racer`, a thread ident)."""

    def __init__(self, receiver, racer: int):
        super().__init__(daemon=True)
        self.receiver = receiver
        self.racer = racer
        self.message: tuple[str, object] | None = None
        self.failure = ""
        self.armed = False
        self.raised = False
        self.lock = threading.Lock()

    def run(self) -> None:
        try:
            message = self.receiver.recv()
        except EOFError:
            return
        except Exception as error:  # a message cut off by the child's end
            self.failure = f"{type(error).__name__}: {error}"
            return
        with self.lock:
            self.message = message
            if self.armed and self.decided():
                self.raised = True
                raise_in(self.racer, _Decided)

    def arm(self) -> None:
        """From now on the answer stops the explicit engine (at once if it is here)."""
        with self.lock:
            if self.decided():
                raise _Decided()
            self.armed = True

    def decided(self) -> bool:
        """Whether the message stops the explicit engine."""
        message = self.message
        return message is not None and (message[0] == "error"
                                        or message[1].verdict is not Verdict.UNKNOWN)

    def disarm(self) -> None:
        """From now on nothing is raised; a `_Decided` raised but not yet delivered is
        withdrawn (one delivered meanwhile is the racer's to catch)."""
        with self.lock:
            self.armed = False
            if self.raised:
                self.raised = False
                raise_in(self.racer, None)

    def answer(self, wait: bool) -> EngineResult | None:
        """The SMT engine's result (its error raised), waiting for it when `wait`;
        None when there is none (yet)."""
        if wait:
            self.join()
        if self.message is None:
            if wait:
                raise InternalError("the smt engine stopped without an answer"
                                    + (f" ({self.failure})" if self.failure else ""))
            return None
        kind, payload = self.message
        if kind == "error":
            raise payload
        return payload


def _race(query, limits: Limits, progress, session, watch: _Watch) -> EngineResult:
    try:
        try:
            watch.arm()
            explicit = engine_named("explicit").run(query, limits, progress, session)
        finally:
            watch.disarm()
    except _Decided:
        return watch.answer(wait=False)
    smt = watch.answer(wait=explicit.verdict is Verdict.UNKNOWN)
    if smt is None:
        return explicit
    if explicit.verdict is Verdict.UNKNOWN:
        return smt if smt.verdict is not Verdict.UNKNOWN else _combined(explicit, smt)
    _agree(explicit, smt)
    return explicit


def _agree(a: EngineResult, b: EngineResult) -> None:
    if Verdict.UNKNOWN in (a.verdict, b.verdict) or a.verdict is b.verdict:
        return
    raise InternalError(f"the engines disagree: {a.engine} says {a.verdict.value} "
                        f"({a.describe_method()}), {b.engine} says {b.verdict.value} "
                        f"({b.describe_method()})")


def _combined(first: EngineResult, second: EngineResult) -> EngineResult:
    """The conclusive one of two results, or UNKNOWN with both reasons."""
    _agree(first, second)
    for result in (first, second):
        if result.verdict is not Verdict.UNKNOWN:
            return result
    first.reason = f"explicit: {first.reason}; smt: {second.reason}"
    first.engine, first.method = "auto", ""
    first.seconds += second.seconds
    return first
