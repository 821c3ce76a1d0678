"""What `btverify check` found: one `PropertyResult` per property, in a `Report` per
tree, the reports of one run in a `RunReport`.

These objects are what every output format renders (`btverify.report.formats`) and what
the Python API (`btverify.check.verify`) returns. Notes keep their place
(`ReportNote`), so that each format can point at it.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.trace.model import NodeRef, Trace
from btverify.document import Location
from btverify.engines import Verdict

EXIT_HOLDS = 0
EXIT_VIOLATED = 1
EXIT_INPUT_ERROR = 2
EXIT_INCONCLUSIVE = 3
EXIT_INTERNAL = 4

_SEVERITY = (EXIT_HOLDS, EXIT_INCONCLUSIVE, EXIT_VIOLATED, EXIT_INPUT_ERROR, EXIT_INTERNAL)
"""Exit codes from best to worst: the code of a run is the worst of its trees."""


def worst(codes) -> int:
    return max(codes, key=_SEVERITY.index, default=EXIT_HOLDS)


@dataclass(frozen=True)
class ReportNote:
    """Something the loader or the checker assumed or could not do: what, and where
    (None when it is about no place of a file)."""

    message: str
    location: Location | None = None

    def __str__(self) -> str:
        return f"{self.location}: {self.message}" if self.location else self.message


@dataclass(frozen=True)
class PropertyResult:
    """The verdict on one property and how it was reached.

    `kind` is "safety" (a reachability check, shortest counterexample) or "liveness"
    (an accepting-cycle search under `assumptions`). `states`/`transitions` count what the
    engine explored; `sliced` says what the cone of influence removed; `reason` why a
    verdict is UNKNOWN. `trace` is the replayed counterexample of a violation, and
    `trace_file` where it was written, if anywhere. `vacuous` gives the reasons a
    property that HOLDS holds for no reason (`btverify.vacuity`), empty if none.
    """

    name: str
    sentence: str
    formula: str
    location: Location
    kind: str
    verdict: Verdict
    engine: str
    states: int = 0
    transitions: int = 0
    depth: int = 0
    seconds: float = 0.0
    reason: str = ""
    sliced: str = ""
    assumptions: tuple[str, ...] = ()
    nodes: tuple[NodeRef, ...] = ()
    trace: Trace | None = None
    trace_file: str | None = None
    vacuous: tuple[str, ...] = ()


@dataclass(frozen=True)
class Report:
    """Every property checked on one tree. `builtin` holds the verdicts of the built-in
    checks (`btverify.builtin_checks`), reported like properties. `havoc` lists the nodes
    without a model (over-approximated: any outcome), `notes` what the loader and compiler
    assumed, `tick_mode` the tree's tick loop that was verified, `run_model` the spec's
    run model ("forever": the root restarts when it completes; "once": the run ends).
    `fail_on` ("vacuous") lists what else makes the exit code 1."""

    tree: str
    spec: str
    main_tree: str
    results: tuple[PropertyResult, ...]
    havoc: tuple[NodeRef, ...] = ()
    notes: tuple[ReportNote, ...] = ()
    state_variables: int = 0
    inputs: int = 0
    seconds: float = 0.0
    builtin: tuple[PropertyResult, ...] = ()
    tick_mode: str = "tickExactlyOnce"
    run_model: str = "forever"
    fail_on: tuple[str, ...] = ()
    coverage: object = None
    """`btverify.coverage.Coverage` when asked for (`--coverage`), else None."""

    @property
    def verdicts(self) -> tuple[PropertyResult, ...]:
        """The spec's properties, then the built-in checks."""
        return self.results + self.builtin

    @property
    def exit_code(self) -> int:
        """1 if a property is violated (or vacuous, with `fail_on` "vacuous"), else 3
        if one is undecided, else 0."""
        verdicts = {r.verdict for r in self.verdicts}
        if Verdict.VIOLATED in verdicts:
            return EXIT_VIOLATED
        if "vacuous" in self.fail_on and any(r.vacuous for r in self.results):
            return EXIT_VIOLATED
        if Verdict.UNKNOWN in verdicts:
            return EXIT_INCONCLUSIVE
        return EXIT_HOLDS


@dataclass(frozen=True)
class TreeFailure:
    """A tree of a run that could not be checked: the input error (exit 2) that stopped
    it: its message, place and hint."""

    tree: str
    message: str
    location: Location | None = None
    hint: str | None = None
    rule: str | None = None
    exit_code: int = EXIT_INPUT_ERROR


@dataclass(frozen=True)
class RunReport:
    """Everything one `btverify check` run checked: a `Report` per tree (`failures` for
    the trees that could not be checked), the time it took, and per tree whether it came
    from the cache."""

    reports: tuple[Report, ...]
    failures: tuple[TreeFailure, ...] = ()
    seconds: float = 0.0
    cached: tuple[str, ...] = ()

    @property
    def exit_code(self) -> int:
        """The worst of the trees' codes."""
        return worst([r.exit_code for r in self.reports]
                     + [f.exit_code for f in self.failures])

    @property
    def results(self) -> tuple[tuple[Report, PropertyResult], ...]:
        return tuple((report, result) for report in self.reports
                     for result in report.verdicts)
