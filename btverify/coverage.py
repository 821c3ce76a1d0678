"""Coverage of the reachable behaviour: what no run the spec allows ever does.

`coverage(compilation, limits) -> Coverage` asks the explicit engine about *goals*, each
an event of one tick:

* a node is ticked; it returns RUNNING, SUCCESS, FAILURE (a goal the compiled tree
  makes impossible by construction, such as FAILURE under ForceSuccess, is not asked);
* a node below a Parallel is ticked in a tick after the Parallel's first one (the
  Parallel was RUNNING after the previous tick): a branch the Parallel never ticks
  again looks at the world only once per activation;
* a blackboard entry some node writes takes a value (or a presence) other than its
  initial one. A write of the value the entry already holds is not seen, so the finding
  says "never changes".

The goals are decided together by repeated reachability queries in one session: the
query "some open goal happens" is answered with a shortest run, every goal that run
achieves is closed, and the next query asks for the rest. When the query HOLDS, the open
goals are unreachable: each becomes a `Finding` at the node's (or entry's) file:line
(only the topmost node of a part that is never ticked, and nothing else about it). A
query stopped by a limit leaves its goals `undecided`, never reported as unreachable.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify import engines
from btverify.compiler.context import RETURNED, STATUS
from btverify.compiler.variables import Entry, EntryPresence, NodeEvent, NodeReturned
from btverify.document import Location, NodeKind
from btverify.errors import InternalError
from btverify.ir.expr import BOOL, Expr, evaluate
from btverify.ir.system import StateVar
from btverify.lint.finding import Finding, Rule

RULES = {rule.id: rule for rule in (
    Rule("never-ticked", "a node no run ticks", "warning"),
    Rule("never-returns", "a node that never returns RUNNING, SUCCESS or FAILURE", "note"),
    Rule("never-ticked-again", "a branch a Parallel ticks only in its first tick",
         "warning"),
    Rule("never-written", "a blackboard entry written by the tree that never changes",
         "note"),
)}

PARALLELS = ("Parallel", "ParallelAll")


@dataclass(frozen=True)
class _Goal:
    """Happens in a tick where `now` holds after it and, if given, `before` held after
    the previous tick. `inst` is the node it is about (None for an entry)."""

    rule: str
    message: str
    location: Location
    now: Expr
    before: Expr | None = None
    inst: object = None


@dataclass(frozen=True)
class Coverage:
    """`findings`: goals no run reaches; `undecided`: goals a limit left open;
    `goals`: how many were asked; `queries`: how many reachability queries it took."""

    findings: tuple[Finding, ...]
    undecided: tuple[str, ...]
    goals: int
    queries: int


def coverage(compilation, limits: engines.Limits = engines.Limits()) -> Coverage:
    events = compilation.context.events
    compilation = compilation.observing(
        [NodeEvent(inst.uid, "ticked") for inst in compilation.tree.nodes
         if inst.uid in events]
        + [NodeReturned(inst.uid) for inst in compilation.tree.nodes if inst.uid in events])
    goals = _goals(compilation)
    system = compilation.system
    full = _query(system, goals)
    session = engines.Session([full])
    open_goals = list(goals)
    queries = 0
    while open_goals:
        queries += 1
        result = engines.check(_query(system, open_goals), limits, session=session)
        if result.verdict is not engines.Verdict.VIOLATED:
            break
        states = [result.trace_init] + [step.state for step in result.trace]
        reached = {id(g) for g in open_goals if _reached(g, states)}
        if not reached:
            raise InternalError("coverage: a run reaching an open goal reached none")
        open_goals = [g for g in open_goals if id(g) not in reached]
    if open_goals and result.verdict is engines.Verdict.UNKNOWN:
        return Coverage((), tuple(f"{g.location}: {g.message}" for g in open_goals),
                        len(goals), queries)
    return Coverage(tuple(sorted(_findings(open_goals))), (), len(goals), queries)


# --------------------------------------------------------------------------- goals

def _goals(compilation) -> list[_Goal]:
    """Every goal of the tree (`compilation` observes the events they read)."""
    m = compilation.manager
    tree = compilation.tree
    events = compilation.context.events
    insts = [inst for inst in tree.nodes if inst.uid in events]
    ticked = {inst.uid: compilation.event("ticked", inst) for inst in insts}
    returned = {inst.uid: compilation.returned(inst) for inst in insts}
    goals = []
    for inst in insts:
        where = inst.node.location
        goals.append(_Goal("never-ticked", f"{_name(inst)} is never ticked", where,
                           ticked[inst.uid], inst=inst))
        event = events[inst.uid]
        for status in ("RUNNING", "SUCCESS", "FAILURE"):
            possible = m.and_(event.ticked, m.eq(event.returned, m.const(status, STATUS)))
            if possible.is_false or (status == "RUNNING" and _synchronous(compilation, inst)):
                continue
            goals.append(_Goal("never-returns", f"{_name(inst)} never returns {status}",
                               where, m.eq(returned[inst.uid], m.const(status, RETURNED)),
                               inst=inst))
    for parallel in insts:
        if parallel.id not in PARALLELS:
            continue
        running = m.eq(compilation.status(parallel), m.const("RUNNING", STATUS))
        for inst in parallel.walk():
            if inst is not parallel and inst.uid in ticked:
                goals.append(_Goal(
                    "never-ticked-again",
                    f"{_name(inst)} is ticked only in the first tick of Parallel "
                    f"{parallel.name} ({parallel.node.location}): never ticked again while "
                    "it runs", inst.node.location, ticked[inst.uid], running, inst))
    return goals + _entry_goals(compilation)


def _entry_goals(compilation) -> list[_Goal]:
    system = compilation.system
    m = system.manager
    root = compilation.tree.root.node.location
    declared = {v.name: v for v in system.state_vars}
    goals = []
    for var in system.state_vars:
        entry = compilation.variables[var.name]
        if not isinstance(entry, Entry):
            continue
        changes = []
        for name in (var.name, EntryPresence(entry.scope, entry.key).name):
            here = m.var(name, declared[name].sort) if name in declared else None
            if (here is not None and name in system.init
                    and system.next[name] is not here):
                changes.append(m.not_(m.eq(here, system.init[name])))
        if changes:
            goals.append(_Goal("never-written",
                               f"{var.label} never changes: no run writes it a new value",
                               var.location or root, m.or_(*changes)))
    return goals


def _synchronous(compilation, inst) -> bool:
    """A condition, or a leaf the spec models as a synchronous action."""
    leaf = compilation.env.leaves.get(inst.id)
    return inst.kind is NodeKind.CONDITION or (
        leaf is not None and inst.kind is NodeKind.ACTION and leaf.kind != "async_action")


def _name(inst) -> str:
    return f"{inst.id} at {inst.path}" if inst.name == inst.id else f"{inst.id} \"{inst.name}\""


# --------------------------------------------------------------------------- queries

def _query(system, goals: list[_Goal]) -> engines.SafetyQuery:
    """Some goal happens: the `before` conditions as monitors (`seen.k` is the condition
    after this tick, `was.k` after the previous one)."""
    m = system.manager
    befores = list(dict.fromkeys(g.before for g in goals if g.before is not None))
    index = {b.uid: k for k, b in enumerate(befores)}
    monitor, init, nexts = [], {}, {}
    for k, before in enumerate(befores):
        for name in (f"coverage.seen.{k}", f"coverage.was.{k}"):
            monitor.append(StateVar(name, BOOL, "coverage monitor"))
            init[name] = m.FALSE
        nexts[f"coverage.seen.{k}"] = before
        nexts[f"coverage.was.{k}"] = m.var(f"coverage.seen.{k}", BOOL)
    bad = m.or_(*(g.now if g.before is None
                  else m.and_(g.now, m.var(f"coverage.was.{index[g.before.uid]}", BOOL))
                  for g in goals))
    return engines.SafetyQuery(system, bad, tuple(monitor), init, nexts)


def _reached(goal: _Goal, states: list) -> bool:
    """Whether `goal` happens in some tick of the run `states` (the state before the
    first tick, then the state after each tick)."""
    return any(evaluate(goal.now, after) and
               (goal.before is None or (k > 0 and evaluate(goal.before, before)))
               for k, (before, after) in enumerate(zip(states, states[1:])))


def _findings(goals: list[_Goal]) -> list[Finding]:
    """The unreachable goals as findings: only the topmost never-ticked node of a part
    never ticked, and nothing else about the nodes below it."""
    never = {g.inst.uid for g in goals if g.rule == "never-ticked"}
    again = {g.inst.uid for g in goals if g.rule == "never-ticked-again"}
    below = _below(goals, never)
    below_again = _below(goals, again)
    findings = []
    for g in goals:
        inst = g.inst.uid if g.inst is not None else None
        if inst in below or (g.rule == "never-returns" and inst in never):
            continue
        if g.rule == "never-ticked-again" and (inst in never or inst in below_again):
            continue
        findings.append(Finding(g.location, RULES[g.rule].severity, g.message, g.rule))
    return findings


def _below(goals: list[_Goal], uids: set[int]) -> set[int]:
    """The uids of nodes strictly below a node of `uids`."""
    found = set()
    for g in goals:
        if g.inst is not None and g.inst.uid in uids:
            found |= {d.uid for d in g.inst.walk() if d is not g.inst}
    return found
