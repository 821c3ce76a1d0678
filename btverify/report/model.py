"""What `btverify check` found: one `PropertyResult` per property, in a `Report`.

These objects are what every output format renders (`btverify.report.text`,
`btverify.report.json`; junit and sarif render the same fields) and what the Python API
(`btverify.check.verify`) returns.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from btverify.counterexample import NodeRef, Trace
from btverify.document import Location
from btverify.engines import Verdict

EXIT_HOLDS = 0
EXIT_VIOLATED = 1
EXIT_INCONCLUSIVE = 3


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
    """Every property checked on one tree. `havoc` lists the custom nodes without a leaf
    model (over-approximated: any outcome), `notes` what the loader and compiler
    assumed. `fail_on` ("vacuous") lists what else makes the exit code 1."""

    tree: str
    spec: str
    main_tree: str
    results: tuple[PropertyResult, ...]
    havoc: tuple[NodeRef, ...] = ()
    notes: tuple[str, ...] = ()
    state_variables: int = 0
    inputs: int = 0
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)
    fail_on: tuple[str, ...] = ()
    coverage: object = None
    """`btverify.coverage.Coverage` when asked for (`--coverage`), else None."""

    @property
    def exit_code(self) -> int:
        """1 if a property is violated (or vacuous, with `fail_on` "vacuous"), else 3
        if one is undecided, else 0."""
        verdicts = {r.verdict for r in self.results}
        if Verdict.VIOLATED in verdicts:
            return EXIT_VIOLATED
        if "vacuous" in self.fail_on and any(r.vacuous for r in self.results):
            return EXIT_VIOLATED
        if Verdict.UNKNOWN in verdicts:
            return EXIT_INCONCLUSIVE
        return EXIT_HOLDS
