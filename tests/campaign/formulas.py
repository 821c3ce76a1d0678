"""Random properties, written in btverify's syntax and evaluated here without btverify.

A `Formula` is a small tree of our own: atoms over what one tick shows (`Observation`:
node statuses, the events ticked/started/halted/returned, root entries, world variables,
sensor samples) and the operators of the property language. `render` writes it in the
syntax of `docs/properties.md`; `PastMonitor` evaluates a past-time formula tick by
tick, with a hashable state, so that a search can merge runs that reached the same
monitor state. The semantics are those of `docs/properties.md`, implemented from the
table there and nothing else of btverify.
"""

from __future__ import annotations

import operator
import random
from dataclasses import dataclass, field
from typing import Mapping

PAST_UNARY = ("Y", "O", "H")
STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE")
RETURNED = ("SUCCESS", "FAILURE", "RUNNING", "SKIPPED")


@dataclass(frozen=True)
class Formula:
    """`op` is an atom kind (`status`, `running`, `ticked`, `started`, `halted`,
    `returned`, `entry`, `world`, `sensor`, `const`) or an operator (`!`, `&&`, `||`,
    `->`, `Y`, `O`, `H`, `S`, `G`, `F`); `args` are sub-formulas for operators and
    plain values for atoms."""

    op: str
    args: tuple = ()

    @property
    def children(self) -> tuple["Formula", ...]:
        return self.args if self.op in OPERATORS else ()


OPERATORS = ("!", "&&", "||", "->", "Y", "O", "H", "S", "G", "F")


@dataclass
class Observation:
    """What one tick shows, by node name."""

    status: Mapping[str, str]
    ticked: frozenset
    started: frozenset
    halted: frozenset
    returned: Mapping[str, str]
    entries: Mapping[str, object]
    world: Mapping[str, object]
    sensors: Mapping[str, object] = field(default_factory=dict)


def render(f: Formula) -> str:
    op, args = f.op, f.args
    if op == "const":
        return "true" if args[0] else "false"
    if op == "status":
        return f"status({args[0]}) == {args[1]}"
    if op in ("running", "ticked", "started", "halted"):
        return f"{op}({args[0]})"
    if op == "returned":
        return f"returned({args[0]}, {args[1]})"
    if op in ("entry", "world", "sensor"):
        name = args[0] if op == "entry" else f"{op}.{args[0]}"
        if len(args) == 1:
            return name
        value = f"'{args[2]}'" if isinstance(args[2], str) else str(args[2]).lower()
        return f"{name} {args[1]} {value}"
    if op == "!":
        return f"!({render(args[0])})"
    if op in ("Y", "O", "H", "G", "F"):
        return f"{op} ({render(args[0])})"
    return f"({render(args[0])}) {op} ({render(args[1])})"


def atom_value(f: Formula, obs: Observation) -> bool:
    op, args = f.op, f.args
    if op == "const":
        return args[0]
    if op == "status":
        return obs.status[args[0]] == args[1]
    if op == "running":
        return obs.status[args[0]] == "RUNNING"
    if op in ("ticked", "started", "halted"):
        return args[0] in getattr(obs, op)
    if op == "returned":
        return obs.returned.get(args[0]) == args[1]
    source = {"entry": obs.entries, "world": obs.world, "sensor": obs.sensors}[op]
    value = source[args[0]]
    if len(args) == 1:
        return bool(value)
    comparison, constant = args[1], args[2]
    return _COMPARISONS[comparison](value, constant)


_COMPARISONS = {"==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le,
                ">": operator.gt, ">=": operator.ge}


def postorder(f: Formula) -> list[Formula]:
    out: list[Formula] = []
    for child in f.children:
        out.extend(postorder(child))
    out.append(f)
    return out


def is_past(f: Formula) -> bool:
    return all(node.op not in ("G", "F") for node in postorder(f))


def sensors_of(f: Formula) -> set[str]:
    return {node.args[0] for node in postorder(f) if node.op == "sensor"}


class PastMonitor:
    """Evaluates a past-time formula along a run: `step(state, obs)` returns the new
    state and the formula's value at this position (`state` None before position 0)."""

    def __init__(self, formula: Formula):
        assert is_past(formula)
        self.nodes = list(dict.fromkeys(postorder(formula)))
        self.index = {node: k for k, node in enumerate(self.nodes)}

    def step(self, state: tuple | None, obs: Observation) -> tuple[tuple, bool]:
        values: list[bool] = []
        for node in self.nodes:
            values.append(self._value(node, values, state, obs))
        return tuple(values), values[-1]

    def _value(self, node: Formula, now: list[bool], before: tuple | None,
               obs: Observation) -> bool:
        at = self.index
        op = node.op
        if op not in OPERATORS:
            return atom_value(node, obs)
        a = now[at[node.args[0]]]
        if op == "!":
            return not a
        if op == "Y":
            return before is not None and before[at[node.args[0]]]
        if op == "O":
            return a or (before is not None and before[at[node]])
        if op == "H":
            return a and (before is None or before[at[node]])
        b = now[at[node.args[1]]]
        if op == "&&":
            return a and b
        if op == "||":
            return a or b
        if op == "->":
            return (not a) or b
        if op == "S":
            return b or (a and before is not None and before[at[node]])
        raise ValueError(op)


# ---------------------------------------------------------------- random properties

@dataclass(frozen=True)
class Vocabulary:
    """What a tree offers properties: node names (with which are leaves that may be
    RUNNING), entries with their kind and values, world variables, sensors."""

    nodes: tuple[str, ...]
    entries: Mapping[str, tuple]     # key -> ("int", values) | ("bool",) | ("str", values)
    world: Mapping[str, tuple]
    sensors: Mapping[str, tuple]


def random_atom(rng: random.Random, vocabulary: Vocabulary) -> Formula:
    kind = rng.choice(["status", "running", "ticked", "started", "halted", "returned",
                       "returned", "entry", "world", "sensor", "ticked", "running"])
    node = rng.choice(vocabulary.nodes)
    if kind == "status":
        return Formula("status", (node, rng.choice(STATUSES)))
    if kind in ("running", "ticked", "started", "halted"):
        return Formula(kind, (node,))
    if kind == "returned":
        return Formula("returned", (node, rng.choice(RETURNED)))
    table = {"entry": vocabulary.entries, "world": vocabulary.world,
             "sensor": vocabulary.sensors}[kind]
    name = rng.choice(sorted(table))
    domain = table[name]
    if domain[0] == "bool":
        return Formula(kind, (name,))
    if domain[0] == "str":
        return Formula(kind, (name, rng.choice(["==", "!="]), rng.choice(domain[1])))
    return Formula(kind, (name, rng.choice(["==", "!=", "<", "<=", ">", ">="]),
                          rng.choice(domain[1])))


def random_past(rng: random.Random, vocabulary: Vocabulary, depth: int) -> Formula:
    if depth == 0 or rng.random() < 0.3:
        return random_atom(rng, vocabulary)
    op = rng.choice(["!", "&&", "||", "->", "->", "Y", "O", "H", "S"])
    if op in ("!",) + PAST_UNARY:
        return Formula(op, (random_past(rng, vocabulary, depth - 1),))
    return Formula(op, (random_past(rng, vocabulary, depth - 1),
                        random_past(rng, vocabulary, depth - 1)))


def random_safety(rng: random.Random, vocabulary: Vocabulary) -> Formula:
    """`G φ`, φ a past formula, biased towards implications (which often hold)."""
    if rng.random() < 0.5:
        body = Formula("->", (random_past(rng, vocabulary, 2), random_past(rng, vocabulary, 1)))
    else:
        body = random_past(rng, vocabulary, 3)
    return Formula("G", (body,))


def random_liveness(rng: random.Random, vocabulary: Vocabulary) -> Formula:
    """A response `G (p -> F q)`, a recurrence `G F q`, or an eventuality `F q`."""
    q = random_past(rng, vocabulary, 1)
    shape = rng.choice(["response", "response", "recurrence", "eventually"])
    if shape == "response":
        return Formula("G", (Formula("->", (random_past(rng, vocabulary, 1),
                                            Formula("F", (q,)))),))
    if shape == "recurrence":
        return Formula("G", (Formula("F", (q,)),))
    return Formula("F", (q,))


def holds_on_lasso(formula: Formula, prefix: list[Observation], loop: list[Observation],
                   max_rounds: int = 16) -> bool | None:
    """The value at position 0 of `formula` on the infinite run prefix·loop^ω, for the
    shapes the campaign draws: past formulas under `G` and `F`, and `G (p -> F q)`.
    Past subformulas are evaluated by unrolling the loop until their monitor state at
    its start repeats (None if it has not after `max_rounds` rounds)."""
    pasts = sorted({node for node in postorder(formula) if is_past(node)}, key=render)
    monitors = {p: PastMonitor(p) for p in pasts}
    states = {p: None for p in pasts}
    values: list[dict] = []
    for obs in prefix:
        values.append(_step_all(monitors, states, obs))
    seen: dict[tuple, int] = {}
    for _ in range(max_rounds):
        key = tuple(states[p] for p in pasts)
        if key in seen:
            start = seen[key]
            return _future_value(formula, values, start)
        seen[key] = len(values)
        for obs in loop:
            values.append(_step_all(monitors, states, obs))
    return None


def _step_all(monitors, states, obs) -> dict:
    out = {}
    for p, monitor in monitors.items():
        states[p], out[p] = monitor.step(states[p], obs)
    return out


def _future_value(f: Formula, values: list[dict], loop_start: int) -> bool:
    """`f` at position 0 of the lasso values[0..], looping back to `loop_start`."""
    def at(g: Formula, i: int) -> bool:
        if g in values[i]:
            return values[i][g]
        later = range(min(i, loop_start), len(values))   # in the loop: all of it
        if g.op == "F":
            return any(at(g.args[0], j) for j in later)
        if g.op == "G":
            return all(at(g.args[0], j) for j in later)
        if g.op == "!":
            return not at(g.args[0], i)
        a, b = at(g.args[0], i), at(g.args[1], i)
        return {"&&": a and b, "||": a or b, "->": (not a) or b}[g.op]
    return at(f, 0)
