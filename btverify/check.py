"""`verify(tree, spec, options) -> Report`: the whole of `btverify check`, as an API.

1. find and load the spec (`btverify.spec`), load and expand the tree, refuse it where
   BT.CPP could not build it (`btverify.creation`), compile it;
2. parse every selected property and its assumptions, and compile their atoms, before
   any search starts (so a typo in the last property fails at once); the compilation
   checked is then the one `observing` every observation those atoms (and the vacuity
   probes) read, made once and frozen;
3. translate every property to a safety or Büchi query over the one compiled system
   (`btverify.properties.translate`); the queries share an `engines.Session`, so the
   slice of the tree they read is compiled and explored once for all of them;
4. per property, run the engine within the limits, and for a violation build the trace
   and replay it on the reference executor (`btverify.trace.replay`). A
   counterexample the executor does not reproduce is an `InternalError`, never a
   reported violation.

Benchmarks call `verify` directly; the command line is `btverify.commands.check`.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import time
from dataclasses import dataclass
from typing import Callable

from btverify import builtin_checks, engines, vacuity
from btverify.engines import registry
from btverify.builtin_checks import (
    CHECKS, NEVER_THROWS, STAYS_IN_RANGE, BuiltinCheck, ending, site_reached,
)
from btverify.compiler import compile_tree
from btverify.coverage import coverage
from btverify.creation import refuse_uncreatable
from btverify.trace.build import build_trace, node_ref
from btverify.trace.files import check_writable, write_trace
from btverify.trace.model import Trace
from btverify.trace.replay import replay
from btverify.document import Location
from btverify.errors import InputError, InternalError
from btverify.expand import expand
from btverify.limits import Budget, LimitReached
from btverify.loader import load as load_tree
from btverify.custom_nodes import with_custom_semantics
from btverify.project import sources_for
from btverify.properties import ast
from btverify.compiler.atoms import AtomCompiler
from btverify.properties.translate import Translation, query_for
from btverify.report.model import PropertyResult, Report, ReportNote
from btverify.spec.discover import find_spec
from btverify.spec.load import load as load_spec
from btverify.spec.model import Environment, PropertySpec

ENGINES = registry.names()
TICK_MODES = {"exactly-once": "tickExactlyOnce", "once": "tickOnce",
              "while-running": "tickWhileRunning"}


@dataclass(frozen=True)
class Options:
    """`properties`: names to check (empty: all). `max_states`: a limit per property,
    `timeout_s`: one for the whole run, unless `verify` is given a `Budget` (reaching one
    gives UNKNOWN). `trace_dir`: where to write counterexamples. `builtin_checks`: decide
    the built-in checks too (`btverify.builtin_checks`). `tick_mode`: the loop the
    application runs (`TICK_MODES`); only `tickExactlyOnce()` is verified, the others are
    refused. `fail_on` ("vacuous"): what else fails the report; `coverage`: also compute
    `btverify.coverage`; `vacuity`: ask the vacuity probes (`btverify.vacuity`).
    `progress(done, total, property, result)` is called before (result None) and after
    each property; `search_progress(states, depth, rate)` about once a second during a
    long search. `models`, `search_path`: palettes and SubTree folders for the tree,
    before those of its `[tool.btverify]` (`btverify.project`)."""

    properties: tuple[str, ...] = ()
    engine: str = registry.DEFAULT
    max_states: int | None = None
    timeout_s: float | None = None
    main_tree: str | None = None
    trace_dir: str | None = None
    builtin_checks: bool = True
    tick_mode: str = "exactly-once"
    fail_on: tuple[str, ...] = ()
    coverage: bool = False
    vacuity: bool = True
    progress: Callable[[int, int, str, PropertyResult | None], None] | None = None
    search_progress: Callable[[int, int, float], None] | None = None
    certificate_dir: str | None = None
    models: tuple[str, ...] = ()
    search_path: tuple[str, ...] = ()
    absent_nodes: tuple[str, ...] = ()
    """Node names the properties may use that name no node of this tree (a mutant
    removed it): such a node is never ticked (`btverify.compiler.atoms`)."""


@dataclass
class _Plan:
    spec: PropertySpec
    formula: ast.Formula
    assumptions: list[tuple[str, ast.Formula]]
    atoms: dict[ast.Atom, object]
    nodes: list
    notes: list[ReportNote]


def verify(tree_path: str, spec_path: str | None = None,
           options: Options = Options(), budget: Budget | None = None) -> Report:
    """Check the properties; `budget` (default: from `options.timeout_s`) bounds the time
    and memory of every stage. A limit reached before the properties are compiled raises
    `LimitReached`; after, the properties not yet decided are UNKNOWN, with the reason."""
    started = time.perf_counter()
    budget = budget or Budget(options.timeout_s)
    if options.engine not in ENGINES:
        raise InputError(f"unknown engine {options.engine!r}",
                         hint="engines: " + ", ".join(ENGINES))
    _refuse_tick_mode(options.tick_mode)
    with budget.stage("loading the spec"):
        spec_file = find_spec(tree_path, spec_path)
        env = load_spec(spec_file)
    with budget.stage("loading the tree"):
        document = load_tree(tree_path, sources=sources_for(
            tree_path, options.models, options.search_path))
    with budget.stage("expanding the tree"):
        tree = with_custom_semantics(
            expand(document, options.main_tree or env.main_tree, budget), env)
        refuse_uncreatable(tree, env)
    with budget.stage("compiling the tree"):
        compilation = compile_tree(tree, env)
    selected = _selected(env, options.properties)
    notes = [ReportNote(note.message, note.location) for note in document.notes
             if note.severity == "warning"]
    with budget.stage("compiling the properties"):
        plans = [_plan(compilation, env, spec, frozenset(options.absent_nodes))
                 for spec in selected]
    for plan in plans:
        notes += plan.notes
    builtins = list(CHECKS) if options.builtin_checks else []
    _refuse_clashes(env, builtins)
    if options.trace_dir:
        _prepare_trace_dir(options.trace_dir, [spec.name for spec in selected]
                           + [check.name for check in builtins])
    probes = [vacuity.Probes(compilation, plan.spec.formula, plan.formula)
              for plan in plans if options.vacuity]
    compilation = compilation.observing(compilation.needed_by(
        [e for plan in plans for e in plan.atoms.values()]
        + [e for probe in probes for e in probe.atoms.values()]))
    alive = compilation.manager.not_(compilation.error())
    with budget.stage("building the property automata"):
        translations = [query_for(compilation.system, plan.formula,
                                  [f for _, f in plan.assumptions], plan.atoms.__getitem__,
                                  alive)
                        for plan in plans]
        checked = [builtin_checks.translation(compilation, check) for check in builtins]
        ranges = _range_query(compilation, builtins)
    session = engines.Session([t.query for t in translations + checked] + ranges
                              + [q for probe in probes
                                 for q in probe.queries(compilation.system)])
    run = _Run(compilation, env, options, tree_path, spec_file, session, budget)
    subjects = [(_Subject.of(plan), t) for plan, t in zip(plans, translations)] + \
        [(_Subject.of_check(check, tree_path), t) for check, t in zip(builtins, checked)]
    decided = [run.decide(subject, t, index, len(subjects))
               for index, (subject, t) in enumerate(subjects)]
    results, builtin = decided[:len(plans)], decided[len(plans):]
    results = _not_resting_on_cut_values(compilation, results, builtin, ranges, options,
                                         session)
    results = _liveness_beside_throws(results, builtin)
    if options.vacuity:
        try:
            with budget.stage("deciding vacuity"):
                limits = engines.Limits(options.max_states, budget.remaining())
                results = [probe.judge(result, translation.query, session, limits)
                           for result, translation, probe in zip(results, translations,
                                                                  probes)]
        except LimitReached as reached:
            notes.append(ReportNote(f"vacuity not decided: {reached}"))
    measured = _coverage(compilation, options, budget, notes)
    system = compilation.system
    return Report(
        tree=tree_path, spec=spec_file, main_tree=tree.main_tree, results=tuple(results),
        builtin=tuple(builtin), tick_mode=TICK_MODES["exactly-once"],
        run_model=env.run_model,
        havoc=tuple(node_ref(inst) for inst in compilation.havoc_nodes),
        notes=tuple(notes),
        state_variables=len(system.state_vars), inputs=len(system.inputs),
        coverage=measured,
        seconds=time.perf_counter() - started, fail_on=options.fail_on)


def _coverage(compilation, options: Options, budget: Budget, notes: list[ReportNote]):
    """`btverify.coverage` when asked for; None, with a note, when the budget runs out."""
    if not options.coverage:
        return None
    try:
        with budget.stage("measuring coverage"):
            return coverage(compilation,
                            engines.Limits(options.max_states, budget.remaining()))
    except LimitReached as reached:
        notes.append(ReportNote(f"coverage not measured: {reached}"))
        return None


def _refuse_tick_mode(mode: str) -> None:
    if mode not in TICK_MODES:
        raise InputError(f"unknown tick mode {mode!r}", hint="tick modes: "
                         + ", ".join(TICK_MODES))
    if mode != "exactly-once":
        raise InputError(
            f"{TICK_MODES[mode]}() is not verified: it ticks the root again within one "
            "call while a node has asked to be woken up (and tickWhileRunning() until the "
            "root completes), so each call is not one step of the model",
            hint="verify with --tick-mode exactly-once; the verdicts then hold for an "
                 "application that calls tickExactlyOnce()")


def _range_query(compilation, builtins: list[BuiltinCheck]) -> list[engines.Query]:
    """The range check's query, when a value can leave its range and the built-in
    checks, which include it, were left out."""
    if STAYS_IN_RANGE in builtins or \
            not any(site.kind == "range" for site in compilation.error_sites):
        return []
    return [builtin_checks.translation(compilation, STAYS_IN_RANGE).query]


def _not_resting_on_cut_values(compilation, results: list[PropertyResult],
                               builtin: list[PropertyResult], ranges: list[engines.Query],
                               options: Options,
                               session: engines.Session) -> list[PropertyResult]:
    """The spec's verdicts, where a HOLDS may rest on a run cut where a value leaves its
    spec range made UNKNOWN: such a run goes on in BT.CPP, beyond what was explored.
    `ranges` is the range check's query when it is not among the built-in checks."""
    if not any(site.kind == "range" for site in compilation.error_sites):
        return results
    if ranges:
        limits = engines.Limits(options.max_states, options.timeout_s)
        verdict = engines.check(ranges[0], limits, engine=options.engine, session=session).verdict
        where = "a value can leave its spec range"
    else:
        (checked,) = [r for r in builtin if r.name == STAYS_IN_RANGE.name]
        verdict, where = checked.verdict, f"{checked.location}: {checked.formula}"
    if verdict is engines.Verdict.HOLDS:
        return results
    reason = (f"the search stops where {where}" if verdict is engines.Verdict.VIOLATED
              else "whether a value leaves its spec range is undecided")
    reason += "; BT.CPP goes on there, so the verdict holds only for the ticks before " \
              "(widen the range in the spec)"
    return [dataclasses.replace(r, verdict=engines.Verdict.UNKNOWN, reason=reason)
            if r.verdict is engines.Verdict.HOLDS else r for r in results]


def _liveness_beside_throws(results: list[PropertyResult],
                            builtin: list[PropertyResult]) -> list[PropertyResult]:
    """The spec's verdicts, a liveness HOLDS made UNKNOWN when some run may throw: a run
    that throws is finite, and the search of infinite runs says nothing about it."""
    throws = next((r for r in builtin if r.name == NEVER_THROWS.name), None)
    if throws is None or throws.verdict is engines.Verdict.HOLDS:
        return results
    reason = ("it holds on the runs that never throw; a run may throw "
              f"({NEVER_THROWS.name} is {throws.verdict.value}), and such a finite run "
              "is not judged by a liveness property")
    return [dataclasses.replace(r, verdict=engines.Verdict.UNKNOWN, reason=reason)
            if r.kind == "liveness" and r.verdict is engines.Verdict.HOLDS else r
            for r in results]


def _refuse_clashes(env: Environment, builtins: list[BuiltinCheck]) -> None:
    for check in builtins:
        spec = env.properties.get(check.name)
        if spec is not None:
            raise InputError(f"the property name `{check.name}` is the name of a built-in "
                             "check", spec.location,
                             hint="rename the property, or leave the built-in checks out "
                                  "with --no-builtin-checks")


def _prepare_trace_dir(directory: str, names: list[str]) -> None:
    """Create `directory`, and refuse it before any search when a counterexample could
    not be written there, or would replace a file that is not a trace."""
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as error:
        raise InputError(f"cannot use {directory} as the trace directory: "
                         f"{error.strerror}", hint="give --trace-dir a directory") from None
    for name in names:
        check_writable(os.path.join(directory, f"{name}.json"))


def _selected(env: Environment, names: tuple[str, ...]) -> list[PropertySpec]:
    if not names:
        return list(env.properties.values())
    for name in names:
        if name not in env.properties:
            close = difflib.get_close_matches(name, env.properties, n=1)
            hint = (f"did you mean `{close[0]}`?" if close else
                    "properties: " + ", ".join(env.properties) if env.properties
                    else f"{env.path} declares no property")
            raise InputError(f"no property named `{name}` in {env.path}",
                             Location(env.path, 1), hint=hint)
    return [env.properties[name] for name in dict.fromkeys(names)]


def _plan(compilation, env: Environment, spec: PropertySpec,
          absent: frozenset[str] = frozenset()) -> _Plan:
    """Compile the atoms of a property and its assumptions (parsed by the spec loader)."""
    formula = spec.formula.tree
    compiler = AtomCompiler(compilation, spec.formula, absent)
    notes = [ReportNote(note) for name in spec.nodes
             if (note := compiler.node_named(name, spec.location)) is not None]
    atoms = {a: compiler(a) for a in ast.walk(formula) if isinstance(a, ast.Atom)}
    assumptions = []
    names = env.assumptions if spec.assumptions is None else spec.assumptions
    for name in names:
        assumption = env.assumptions[name]
        parsed = assumption.formula.tree
        assumption_atoms = AtomCompiler(compilation, assumption.formula, absent)
        for a in ast.walk(parsed):
            if isinstance(a, ast.Atom) and a not in atoms:
                atoms[a] = assumption_atoms(a)
        assumptions.append((name, parsed))
    return _Plan(spec, formula, assumptions, atoms, compiler.nodes, notes)


@dataclass(frozen=True)
class _Subject:
    """What one verdict is about: a spec property (with its plan) or a built-in check."""

    name: str
    sentence: str
    formula: str
    location: Location
    nodes: tuple
    assumptions: tuple[str, ...] = ()
    builtin: BuiltinCheck | None = None

    @staticmethod
    def of(plan: _Plan) -> "_Subject":
        spec = plan.spec
        return _Subject(spec.name, spec.text, spec.formula.text, spec.formula.location,
                        tuple(plan.nodes), tuple(name for name, _ in plan.assumptions))

    @staticmethod
    def of_check(check: BuiltinCheck, tree_path: str) -> "_Subject":
        return _Subject(check.name, check.sentence, "(built-in check)", Location(tree_path, 1),
                        (), (), check)


@dataclass
class _Run:
    """What every verdict of one `verify` shares: the compilation, the engines' session
    and the run-wide budget."""

    compilation: object
    env: Environment
    options: Options
    tree_path: str
    spec_file: str
    session: engines.Session
    budget: Budget

    def decide(self, subject: "_Subject", translation: Translation, index: int,
               total: int) -> PropertyResult:
        """The verdict on `subject`, the `index`th of `total` (told to the progress
        callback); UNKNOWN when the run's time or memory runs out."""
        progress = self.options.progress
        if progress:
            progress(index, total, subject.name, None)
        result = self._decide(subject, translation)
        if progress:
            progress(index + 1, total, subject.name, result)
        return result

    def _decide(self, subject: "_Subject", translation: Translation) -> PropertyResult:
        try:
            with self.budget.stage(f"checking property {subject.name}"):
                return _check(self, subject, translation)
        except LimitReached as reached:
            return _undecided(subject, translation, str(reached))
        except MemoryError:
            self.session = engines.Session(self.session.queries)
            return _undecided(subject, translation, f"{self.budget.memory_limit()} reached "
                              f"while checking property {subject.name}")


def _undecided(subject: "_Subject", translation: Translation, reason: str) -> PropertyResult:
    return PropertyResult(
        name=subject.name, sentence=subject.sentence, formula=subject.formula,
        location=subject.location, kind=translation.kind,
        verdict=engines.Verdict.UNKNOWN, engine="explicit",
        reason=f"{reason}; this property was not decided",
        nodes=tuple(node_ref(inst) for inst in subject.nodes))


CERTIFICATE_S = 10.0
"""At most this (and half the time left) for the smt proof of a property the explicit
engine proved under `auto`, for its certificate."""


def _check(run: _Run, subject: _Subject, translation: Translation) -> PropertyResult:
    if subject.builtin and translation.query.bad.is_false:
        return _no_site(subject, translation)
    compilation, env, options = run.compilation, run.env, run.options
    tree_path, spec_file = run.tree_path, run.spec_file
    limits = engines.Limits(options.max_states, run.budget.remaining())
    result = engines.check(translation.query, limits, options.search_progress,
                           engine=options.engine, session=run.session)
    used = subject.assumptions if translation.kind == "liveness" else ()
    trace: Trace | None = None
    trace_file = None
    formula, location = subject.formula, subject.location
    if result.verdict is engines.Verdict.VIOLATED:
        run.budget.current = f"rebuilding the counterexample to {subject.name}"
        trace = build_trace(compilation, result, translation, list(subject.nodes),
                            property_name=subject.name, formula=subject.formula,
                            tree_path=tree_path, spec_path=spec_file)
        site = None
        if subject.builtin:
            before = result.trace[-2].state if len(result.trace) > 1 else result.trace_init
            site = site_reached(compilation, before, result.trace[-1].inputs)
        if site is not None:
            trace = dataclasses.replace(
                trace, replay={**trace.replay, "ends_with": ending(compilation, site)})
            formula, location = site.message, site.location or location
        outcome = replay(trace, compilation.tree, env)
        if not outcome.reproduced:
            raise InternalError(
                f"the counterexample to {subject.name} does not replay on the reference "
                f"executor (tick {outcome.tick}: {outcome.difference})")
        if options.trace_dir:
            trace_file = os.path.join(options.trace_dir, f"{subject.name}.json")
            write_trace(trace, trace_file)
    if result.verdict is engines.Verdict.HOLDS and result.certificate is None and \
            options.certificate_dir and options.engine == "auto":
        from btverify.engines.portfolio import certificate_for
        left = run.budget.remaining()
        slot = CERTIFICATE_S if left is None else min(left / 2, CERTIFICATE_S)
        why_not = certificate_for(translation.query, result, engines.Limits(None, slot))
        result.method = "; ".join(p for p in (result.method, why_not) if p)
    if result.certificate is not None and options.certificate_dir:
        from btverify.engines.smt.certificate import save
        save(result.certificate, options.certificate_dir, subject.name,
             {"property": subject.name, "formula": subject.formula, "tree": tree_path,
              "spec": spec_file})
    return PropertyResult(
        name=subject.name, sentence=subject.sentence, formula=formula,
        location=location, kind=translation.kind, verdict=result.verdict,
        engine=result.describe_method(), states=result.statistics.get("states", 0),
        transitions=result.statistics.get("transitions", 0),
        depth=result.statistics.get("depth", 0), seconds=result.seconds,
        reason=result.reason, sliced=result.slice.describe() if result.slice else "",
        assumptions=used,
        nodes=tuple(node_ref(inst) for inst in subject.nodes), trace=trace,
        trace_file=trace_file)


def _no_site(subject: _Subject, translation: Translation) -> PropertyResult:
    """A built-in check no node of the tree can violate: HOLDS without a search."""
    return PropertyResult(
        name=subject.name, sentence=subject.sentence, formula=subject.formula,
        location=subject.location, kind=translation.kind, verdict=engines.Verdict.HOLDS,
        engine="none", sliced="no node of the tree can raise such an error")


