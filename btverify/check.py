"""`verify(tree, spec, options) -> Report`: the whole of `btverify check`, as an API.

1. find and load the spec (`btverify.spec`), load and expand the tree, compile it;
2. parse every selected property and its assumptions, and compile their atoms, before
   any search starts (so a typo in the last property fails at once);
3. translate every property to a safety or Büchi query over the one compiled system
   (`btverify.properties.translate`); the queries share an `engines.Session`, so the
   slice of the tree they read is compiled and explored once for all of them;
4. per property, run the engine within the limits, and for a violation build the trace
   and replay it on the reference executor (`btverify.counterexample.replay`). A
   counterexample the executor does not reproduce is an `InternalError`, never a
   reported violation.

Benchmarks call `verify` directly; the command line is `btverify.commands.check`.
"""

from __future__ import annotations

import difflib
import os
import time
from dataclasses import dataclass

from btverify import engines
from btverify.engines import registry
from btverify.compiler import compile_tree
from btverify.counterexample import (
    NodeRef, Trace, build_trace, check_writable, replay, source_line, write_trace,
)
from btverify.document import Location
from btverify.errors import InputError, InternalError
from btverify.expand import expand
from btverify.loader import load as load_tree
from btverify.properties import ast
from btverify.properties.atoms import AtomCompiler
from btverify.properties.parser import parse_formula
from btverify.properties.translate import Translation, query_for
from btverify.report.model import PropertyResult, Report
from btverify.spec.discover import find_spec
from btverify.spec.load import load as load_spec
from btverify.spec.model import Environment, PropertySpec

ENGINES = registry.names()


@dataclass(frozen=True)
class Options:
    """`properties`: names to check (empty: all). `max_states`, `timeout_s`: limits per
    property (reaching one gives UNKNOWN). `trace_dir`: where to write counterexamples."""

    properties: tuple[str, ...] = ()
    engine: str = registry.DEFAULT
    max_states: int | None = None
    timeout_s: float | None = None
    main_tree: str | None = None
    trace_dir: str | None = None
    certificate_dir: str | None = None


@dataclass
class _Plan:
    spec: PropertySpec
    formula: ast.Formula
    assumptions: list[tuple[str, ast.Formula]]
    atoms: dict[ast.Atom, object]
    nodes: list
    notes: list[str]


def verify(tree_path: str, spec_path: str | None = None,
           options: Options = Options()) -> Report:
    started = time.perf_counter()
    if options.engine not in ENGINES:
        raise InputError(f"unknown engine {options.engine!r}",
                         hint="engines: " + ", ".join(ENGINES))
    spec_file = find_spec(tree_path, spec_path)
    env = load_spec(spec_file)
    document = load_tree(tree_path)
    tree = expand(document, options.main_tree or env.main_tree)
    compilation = compile_tree(tree, env)
    selected = _selected(env, options.properties)
    notes = [f"{note.location}: {note.message}" for note in document.notes
             if note.severity == "warning"]
    plans = [_plan(compilation, env, spec) for spec in selected]
    for plan in plans:
        notes += plan.notes
    if options.trace_dir:
        _prepare_trace_dir(options.trace_dir, selected)
    translations = [query_for(compilation.system, plan.formula,
                              [f for _, f in plan.assumptions], plan.atoms.__getitem__)
                    for plan in plans]
    session = engines.Session([translation.query for translation in translations])
    results = [_check(compilation, env, plan, translation, options, tree_path, spec_file,
                      session)
               for plan, translation in zip(plans, translations)]
    system = compilation.system
    return Report(
        tree=tree_path, spec=spec_file, main_tree=tree.main_tree, results=tuple(results),
        havoc=tuple(_ref(inst) for inst in compilation.havoc_nodes),
        notes=tuple(notes),
        state_variables=len(system.state_vars), inputs=len(system.inputs),
        seconds=time.perf_counter() - started)


def _prepare_trace_dir(directory: str, selected: list[PropertySpec]) -> None:
    """Create `directory`, and refuse it before any search when a counterexample could
    not be written there, or would replace a file that is not a trace."""
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as error:
        raise InputError(f"cannot use {directory} as the trace directory: "
                         f"{error.strerror}", hint="give --trace-dir a directory") from None
    for spec in selected:
        check_writable(os.path.join(directory, f"{spec.name}.json"))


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


def _plan(compilation, env: Environment, spec: PropertySpec) -> _Plan:
    """Parse a property and its assumptions and compile their atoms."""
    formula = parse_formula(spec.formula.text, spec.formula.location)
    compiler = AtomCompiler(compilation, spec.formula)
    notes = [note for name in spec.nodes
             if (note := compiler.node_named(name, spec.location)) is not None]
    atoms = {a: compiler(a) for a in ast.walk(formula) if isinstance(a, ast.Atom)}
    assumptions = []
    names = env.assumptions if spec.assumptions is None else spec.assumptions
    for name in names:
        assumption = env.assumptions[name]
        parsed = parse_formula(assumption.formula.text, assumption.formula.location)
        assumption_atoms = AtomCompiler(compilation, assumption.formula)
        for a in ast.walk(parsed):
            if isinstance(a, ast.Atom) and a not in atoms:
                atoms[a] = assumption_atoms(a)
        assumptions.append((name, parsed))
    return _Plan(spec, formula, assumptions, atoms, compiler.nodes, notes)


def _check(compilation, env: Environment, plan: _Plan, translation: Translation,
           options: Options, tree_path: str, spec_file: str,
           session: engines.Session) -> PropertyResult:
    limits = engines.Limits(options.max_states, options.timeout_s)
    result = engines.check(translation.query, limits, engine=options.engine, session=session)
    spec = plan.spec
    used = tuple(name for name, _ in plan.assumptions) if translation.kind == "liveness" \
        else ()
    trace: Trace | None = None
    trace_file = None
    if result.verdict is engines.Verdict.VIOLATED:
        trace = build_trace(compilation, result, translation, plan.nodes,
                            property_name=spec.name, formula=spec.formula.text,
                            tree_path=tree_path, spec_path=spec_file)
        outcome = replay(trace, compilation.tree, env)
        if not outcome.reproduced:
            raise InternalError(
                f"the counterexample to {spec.name} does not replay on the reference "
                f"executor (tick {outcome.tick}: {outcome.difference})")
        if options.trace_dir:
            trace_file = os.path.join(options.trace_dir, f"{spec.name}.json")
            write_trace(trace, trace_file)
    if result.certificate is not None and options.certificate_dir:
        from btverify.engines.smt.certificate import save
        save(result.certificate, options.certificate_dir, spec.name,
             {"property": spec.name, "formula": spec.formula.text, "tree": tree_path,
              "spec": spec_file})
    return PropertyResult(
        name=spec.name, sentence=spec.text, formula=spec.formula.text,
        location=spec.formula.location, kind=translation.kind, verdict=result.verdict,
        engine=result.describe_method(), states=result.statistics.get("states", 0),
        transitions=result.statistics.get("transitions", 0),
        depth=result.statistics.get("depth", 0), seconds=result.seconds,
        reason=result.reason, sliced=result.slice.describe() if result.slice else "",
        assumptions=used,
        nodes=tuple(_ref(inst) for inst in plan.nodes), trace=trace,
        trace_file=trace_file)


def _ref(inst) -> NodeRef:
    return NodeRef(inst.path, inst.id, inst.node.location, source_line(inst.node.location))
