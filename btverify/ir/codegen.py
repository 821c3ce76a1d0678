"""Compile a transition system into a Python successor function.

The explicit engine spends its time computing successors, so each transition system is
turned into one generated function instead of being interpreted node by node:

    successors(state: bytes, limits: list[int], deadline: float | None = None,
               most: int | None = None)
        -> list[tuple[bytes, int, tuple[int, ...], tuple[bool, ...]]]

A state is a `bytes` object: a Bool is 0/1, an Int its value minus its lower bound, an
Enum the index of its value, each *code* in `width(sort)` bytes, little-endian (one byte
for a sort of at most 256 values, the common case, two up to 65,536, and so on), the
variables one after the other. `deadline` (a `time.perf_counter()` value) bounds the enumeration of the inputs:
past it, `DeadlineReached` is raised (checked every `_CHECK_EVERY` valuations); `most`
bounds their number: reaching it raises `TooManyPaths` (checked as often). The function returns each successor with a bit mask of `labels`
(boolean expressions over the state variables, evaluated on the successor), the code of
every input in the transition, and for every input whether it was active (its guard
held; an inactive input is at code 0, its first value). A successor reached by several
input valuations is returned once per valuation.

Levels. Every node of the expressions has a *level*: -1 when it reads only the current
state, else the index of the last input it reads. The generated code is one segment per
level, in input order:

* level -1 runs once per call: unpack the state, compute every state-only value that is
  used at a higher level or more than once;
* segment k reads input k (its code `ch[k]` when its guard holds, the sort's first value
  otherwise: an input whose guard is false is fixed, not enumerated, so a state branches
  only on the choices of what is actually ticked in it), then computes the level-k
  values, then checks the conjuncts of the input constraint of level k;
* after the last segment, the successor is emitted.

The inputs are enumerated by an odometer over the active ones (the last active input
that can still grow grows, the ones after it restart). After input k changed only the
segments from k on run again (`start`): what depends only on the state and the inputs
before k keeps its value. A constraint conjunct that fails at level k rejects every
choice of the later inputs at once: the odometer advances from k.

Within a segment, values used more than once (or by a later level) are locals, the others
are inlined in their single user, so `ite`, `and`, `or` stay lazy. Code generation walks
expressions with explicit stacks (deep DAGs cannot overflow Python's stack), and an
inlined expression taller than `_MAX_INLINE_HEIGHT` is split into locals so that Python's
parser (which limits nesting) accepts it.

The function is emitted as Python source and compiled with `compile` (building the
same code as `ast` nodes costs several times more than the search itself on the
benchmark family); every operator is parenthesised, names are `sK` (state variable
K), `iK` (input K) and `eN` (expression node N).

`limits[k]` is the largest code input k may take (its sort size minus one); passing 0
freezes input k at its first value (used when rebuilding traces on a full system).

`relevance` (input index -> `btverify.ir.relevance.Relevance`) enumerates those inputs
only where they matter: the odometer evaluates an input's condition at the end of each
valuation of the subtree where the input is at its first value (lazily: until it holds
once), and where a constraint conjunct rejects a valuation, the conjunct's own
condition for the input. A subtree
in which the condition never held is not enumerated for the input's other values: its
items are returned with the input inactive (at code 0), each standing for every value
of it, which the caller's condition guarantees changes nothing but what the caller
left out of it (the sample outputs that copy the input, which the caller fills in). An
input so skipped under another input's first value counts as that input mattering (the
skipped valuations were not evaluated for it).

`lazy=True` makes the function a generator of the same items, so that a caller looking
for one particular successor can stop early (the explicit engine's fallback when
rebuilding a trace on a full system).

A system without inputs gives a function of exactly one successor per state: the
explicit engine uses such systems as *observers* (monitor updates and labels over a
state and the monitors).
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Mapping, Sequence

from btverify.ir.expr import (
    BoolSort, EnumSort, Expr, IntSort, Op, Sort, postorder, sort_size, substitute,
)
from btverify.ir.system import TransitionSystem

if TYPE_CHECKING:
    from btverify.ir.relevance import Relevance

_MAX_INLINE_HEIGHT = 40
"""Taller inlined expressions are cut into locals (CPython's tokenizer accepts at most
200 nested parentheses)."""

_STATE = -1
"""The level of what reads no input."""


def encode(sort: Sort, value) -> int:
    if isinstance(sort, BoolSort):
        return int(bool(value))
    if isinstance(sort, IntSort):
        return value - sort.low
    return sort.index(value)


@functools.lru_cache(maxsize=4096)
def width(sort: Sort) -> int:
    """The bytes of one code of `sort` in a state."""
    return max(1, ((sort_size(sort) - 1).bit_length() + 7) // 8)


def pack(sorts: Sequence[Sort], codes: Sequence[int]) -> bytes:
    """The state of these codes."""
    return b"".join(c.to_bytes(width(s), "little") for s, c in zip(sorts, codes))


def unpack(sorts: Sequence[Sort], state: bytes) -> list[int]:
    """The codes of a state (or of its first variables, for a longer `state`)."""
    codes, at = [], 0
    for s in sorts:
        w = width(s)
        codes.append(int.from_bytes(state[at:at + w], "little"))
        at += w
    return codes


def offsets(sorts: Sequence[Sort]) -> list[int]:
    """The byte offset of each code in a state of variables of these sorts."""
    out, at = [], 0
    for sort in sorts:
        out.append(at)
        at += width(sort)
    return out


def state_bytes(sorts: Sequence[Sort]) -> int:
    """The bytes of a state of variables of these sorts."""
    return sum(width(s) for s in sorts)


def decode(sort: Sort, code: int):
    if isinstance(sort, BoolSort):
        return bool(code)
    if isinstance(sort, IntSort):
        return code + sort.low
    return sort.values_[code]


def _runtime(sort: Sort, value) -> int:
    """The value the generated code computes with: ints as themselves, enums as
    indices, bools as bools."""
    if isinstance(sort, EnumSort):
        return sort.index(value)
    return value


@dataclass
class CompiledSystem:
    """The generated successor function of a system, its source, and what it needs."""

    system: TransitionSystem
    successors: Callable
    limits: list[int]
    source: str

    def initial_states(self) -> list[bytes]:
        """Every initial state (variables without `init` take every value)."""
        states = [b""]
        for v in self.system.state_vars:
            init = self.system.init.get(v.name)
            codes = [encode(v.sort, init.value)] if init is not None else \
                range(sort_size(v.sort))
            w = width(v.sort)
            states = [s + c.to_bytes(w, "little") for s in states for c in codes]
        return states

    def encode_state(self, values) -> bytes:
        variables = self.system.state_vars
        return pack([v.sort for v in variables],
                    [encode(v.sort, values[v.name]) for v in variables])

    def decode_state(self, state: bytes) -> dict:
        variables = self.system.state_vars
        return {v.name: decode(v.sort, c)
                for v, c in zip(variables, unpack([v.sort for v in variables], state))}

    def decode_inputs(self, codes: Sequence[int], active: Sequence[bool]) -> dict:
        """The active inputs of one transition, by name."""
        return {i.name: decode(i.sort, code)
                for i, code, on in zip(self.system.inputs, codes, active) if on}


_CHECK_EVERY = 1024


class DeadlineReached(Exception):
    """The deadline given to a successor function passed during its enumeration."""


class TooManyPaths(Exception):
    """A successor function given `most` enumerated that many input valuations (it
    looks every `_CHECK_EVERY` valuations) without finishing."""


def input_value(sort: Sort, code: str) -> tuple[str, str]:
    """The generated expression of an input's value from the expression `code` of its
    code, and the literal of its first value (what an input whose guard is false holds)."""
    if isinstance(sort, IntSort) and sort.low != 0:
        value = f"{code} + {sort.low}"
    elif isinstance(sort, BoolSort):
        value = f"{code} == 1"
    else:
        value = code
    return value, repr(_runtime(sort, sort.values()[0]))


def compile_system(system: TransitionSystem, labels: Sequence[Expr] = (),
                   lazy: bool = False, relevance: Mapping[int, "Relevance"] | None = None
                   ) -> CompiledSystem:
    """Generate the successor function of `system` (see the module docstring)."""
    if lazy and relevance:
        raise ValueError("the relevance of inputs needs the list of items, not a generator")
    next_of = {v.name: system.next[v.name] for v in system.state_vars}
    label_exprs = [substitute(label, next_of) for label in labels]
    source = _Generator(system, label_exprs, lazy, relevance or {}).source()
    namespace: dict = {"clock": time.perf_counter, "DeadlineReached": DeadlineReached,
                       "TooManyPaths": TooManyPaths, "skipped": _skipped}
    exec(compile(source, "<btverify successors>", "exec"), namespace)
    limits = [sort_size(i.sort) - 1 for i in system.inputs]
    return CompiledSystem(system, namespace["successors"], limits, source)


def _skipped(out: list, first: int, k: int) -> None:
    """Mark input `k` inactive in the items `out[first:]` (a subtree it was skipped in)."""
    for n in range(first, len(out)):
        successor, bits, codes, active = out[n]
        out[n] = (successor, bits, codes, active[:k] + (False,) + active[k + 1:])


def _conjuncts(e: Expr) -> list[Expr]:
    if e.is_true:
        return []
    return list(e.args) if e.op is Op.AND else [e]


class _Generator:
    """One system's generated function. Analysis (levels, which nodes become locals)
    happens in the constructor, emission in `source`."""

    def __init__(self, system: TransitionSystem, labels: list[Expr], lazy: bool,
                 relevance: Mapping[int, "Relevance"] | None = None):
        self.system = system
        self.labels = labels
        self.lazy = lazy
        self.relevance = dict(sorted((relevance or {}).items()))
        self.nexts = [system.next[v.name] for v in system.state_vars]
        self.constraint = _conjuncts(system.input_constraint)
        self.guards = [i.guard for i in system.inputs]
        self.names: dict[int, str] = {}
        for k, v in enumerate(system.state_vars):
            self.names[system.manager.var(v.name, v.sort).uid] = f"s{k}"
        input_index = {}
        for k, i in enumerate(system.inputs):
            var = system.manager.var(i.name, i.sort)
            self.names[var.uid] = f"i{k}"
            input_index[var.uid] = k
        roots = self.nexts + labels + self.constraint + self.guards
        self.order = postorder(roots)
        level: dict[int, int] = {}
        for node in self.order:
            if node.op is Op.VAR:
                level[node.uid] = input_index.get(node.uid, _STATE)
            else:
                level[node.uid] = max((level[a.uid] for a in node.args), default=_STATE)
        self.level = level
        self.local = self._locals(roots)
        self.defined: set[int] = set()

    def _locals(self, roots: list[Expr]) -> set[int]:
        """Nodes computed into a local: roots, nodes with several users, and nodes read
        by a user of a higher level (computed once at their own level)."""
        uses: dict[int, int] = {}
        crossing: set[int] = set()
        level = self.level
        for node in self.order:
            for a in node.args:
                uses[a.uid] = uses.get(a.uid, 0) + 1
                if level[a.uid] < level[node.uid]:
                    crossing.add(a.uid)
        local = {n.uid for n in self.order
                 if n.op is not Op.CONST and n.op is not Op.VAR
                 and (uses.get(n.uid, 0) > 1 or n.uid in crossing)}
        local.update(r.uid for r in roots if r.op is not Op.CONST and r.op is not Op.VAR)
        return local

    # ---- expressions
    def ref(self, node: Expr) -> str:
        """A value already computed: a constant, a variable, a defined local."""
        if node.op is Op.CONST:
            return repr(_runtime(node.sort, node.value))
        return self.names[node.uid]

    def is_leaf(self, node: Expr) -> bool:
        return node.op is Op.CONST or node.op is Op.VAR or node.uid in self.defined

    def define(self, node: Expr, block: list[str], indent: str) -> None:
        """Append `eN = <node>` to `block`, inlining the arguments that are not locals."""
        value = self.inline(node, block, indent)
        block.append(f"{indent}{self.local_name(node)} = {value}")

    def local_name(self, node: Expr) -> str:
        self.defined.add(node.uid)
        return self.names.setdefault(node.uid, f"e{node.uid}")

    def inline(self, top: Expr, block: list[str], indent: str) -> str:
        """The code of `top` with every argument that is not yet a defined local
        inlined; inlined parts taller than `_MAX_INLINE_HEIGHT` become locals first."""
        built: dict[int, tuple[str, int]] = {}
        stack = [(top, False)]
        while stack:
            node, ready = stack.pop()
            if not ready:
                stack.append((node, True))
                stack.extend((a, False) for a in node.args
                             if not self.is_leaf(a) and a.uid not in built)
                continue
            if node.uid in built:
                continue
            parts, height = [], 0
            for a in self.arranged(node):
                if self.is_leaf(a):
                    parts.append(self.ref(a))
                    continue
                code, h = built[a.uid]
                if h >= _MAX_INLINE_HEIGHT:
                    name = self.local_name(a)
                    block.append(f"{indent}{name} = {code}")
                    code, h = name, 0
                parts.append(code)
                height = max(height, h)
            built[node.uid] = (_OPERATIONS[node.op](parts), height + 1)
        return built[top.uid][0]

    def arranged(self, node: Expr) -> tuple[Expr, ...]:
        """The arguments of `node` in the order its code evaluates them."""
        return node.args

    # ---- the function
    def source(self) -> str:
        inputs = self.system.inputs
        by_level: dict[int, list[Expr]] = {}
        for node in self.order:
            if node.uid in self.local:
                by_level.setdefault(self.level[node.uid], []).append(node)
        checks: dict[int, list[Expr]] = {}
        for c in self.constraint:
            checks.setdefault(self.level[c.uid], []).append(c)
        done = "return" if self.lazy else "return out"

        lines = ["def successors(state, limits, deadline=None, most=None):"]
        lines += self.unpack()
        lines.append("    out = []")
        for node in by_level.get(_STATE, []):
            self.define(node, lines, "    ")
        for c in checks.get(_STATE, []):
            lines.append(f"    if not {self.ref(c)}: {done}")
        lines += ["    count = 0",
                  f"    ch = [0] * {len(inputs)}",
                  f"    act = [False] * {len(inputs)}",
                  "    start = 0"]
        lines += self.relevance_start()
        lines.append("    while True:")
        for k in self.relevance:
            lines += [f"        if start < {k}:",
                      f"            rel[{k}] = False",
                      f"            first[{k}] = len(out)"]
        lines += [f"        top = {len(inputs) - 1}",
                  "        while True:"]
        for k in range(len(inputs)):
            lines.append(f"            if start <= {k}:")
            lines += self.read_input(k)
            for node in by_level.get(k, []):
                self.define(node, lines, " " * 16)
            for c in checks.get(k, []):
                lines.append(f"                if not {self.ref(c)}:")
                for j, relevance in self.relevance.items():
                    if c.uid in relevance.rejecting:
                        lines += self.relevance_test(j, relevance.rejecting[c.uid], " " * 20)
                lines += [f"                    top = {k}",
                          "                    break"]
        for k, relevance in self.relevance.items():
            lines += self.relevance_test(k, relevance.condition, " " * 12)
        lines += ["            " + line for line in self.emit()]
        lines.append("            break")
        advance = _ADVANCE_IF_RELEVANT if self.relevance else _ADVANCE
        lines += ["        " + line for line in _ODOMETER.format(
            done=done, every=_CHECK_EVERY, advance=advance).splitlines()]
        return "\n".join(lines) + "\n"

    def relevance_start(self) -> list[str]:
        """`rel[k]`: whether input k has mattered in its current subtree (true for the
        inputs always enumerated), `first[k]`: where that subtree's items start,
        `outer[k]`: the inputs with a relevance condition before k."""
        if not self.relevance:
            return []
        count = len(self.system.inputs)
        outer = tuple(tuple(j for j in self.relevance if j < k) for k in range(count))
        return [f"    rel = {[k not in self.relevance for k in range(count)]!r}",
                f"    first = [0] * {count}",
                f"    outer = {outer!r}"]

    def relevance_test(self, k: int, condition: Expr, indent: str) -> list[str]:
        """Unless input k has mattered in its subtree already, whether `condition`
        says it does here; the nodes of the condition computed only there (so only
        there marked defined)."""
        block = [f"{indent}if not rel[{k}]:"]
        defined = set(self.defined)
        self.define_shared(condition, block, indent + "    ")
        value = self.ref(condition) if self.is_leaf(condition) else \
            self.inline(condition, block, indent + "    ")
        block.append(f"{indent}    rel[{k}] = {value}")
        self.defined = defined
        return block

    def define_shared(self, root: Expr, block: list[str], indent: str) -> None:
        """Define as locals the nodes of `root`, not yet computed, that it uses more
        than once (inlining them in each user could grow the code exponentially)."""
        uses: dict[int, int] = {}
        pending = [n for n in postorder([root]) if not self.is_leaf(n)]
        for node in pending:
            for a in node.args:
                uses[a.uid] = uses.get(a.uid, 0) + 1
        for node in pending:
            if uses.get(node.uid, 0) > 1 and not self.is_leaf(node):
                self.define(node, block, indent)

    def unpack(self) -> list[str]:
        """The state variables read, as `sK`: by one tuple unpacking of the state when
        most are read, else each by its offset; then the bools read as bools and the
        ints read with their offset."""
        variables = self.system.state_vars
        read = self.read_vars()
        wanted = [k for k, v in enumerate(variables) if v.name in read]
        if not wanted:
            return []
        out = []
        if 3 * len(wanted) >= len(variables):
            names = []
            for k, v in enumerate(variables):
                w = width(v.sort)
                names += [f"s{k}"] if w == 1 else [f"s{k}_{b}" for b in range(w)]
            out.append("    " + "".join(f"{n}, " for n in names) + "= state")
            for k in wanted:
                w = width(variables[k].sort)
                if w > 1:
                    out.append(f"    s{k} = " + " | ".join(
                        f"s{k}_{b}" if b == 0 else f"s{k}_{b} << {8 * b}" for b in range(w)))
        else:
            offsets = self.offsets()
            for k in wanted:
                at, w = offsets[k], width(variables[k].sort)
                out.append(f"    s{k} = state[{at}]" if w == 1 else
                           f"    s{k} = int.from_bytes(state[{at}:{at + w}], 'little')")
        for k in wanted:
            v = variables[k]
            if isinstance(v.sort, IntSort) and v.sort.low != 0:
                out.append(f"    s{k} = s{k} + {v.sort.low}")
            elif isinstance(v.sort, BoolSort):
                out.append(f"    s{k} = s{k} == 1")
        return out

    def read_vars(self) -> set[str]:
        """The variables whose value the code computes with (a variable whose next
        value is itself is copied as bytes, not read)."""
        read = {a.value for node in self.order for a in node.args if a.op is Op.VAR}
        for root in self.labels + self.constraint + self.guards:
            if root.op is Op.VAR:
                read.add(root.value)
        for v, nxt in zip(self.system.state_vars, self.nexts):
            if nxt.op is Op.VAR and nxt.value != v.name:
                read.add(nxt.value)
        return read

    def offsets(self) -> list[int]:
        """The byte offset of each state variable in a state."""
        return offsets([v.sort for v in self.system.state_vars])

    def read_input(self, k: int) -> list[str]:
        """`act[k] = guard; ik = ch[k] (as a value) if act[k] else the first value`."""
        guard = self.guards[k]
        value, default = input_value(self.system.inputs[k].sort, f"ch[{k}]")
        pad = " " * 16
        if guard.is_true:
            return [f"{pad}act[{k}] = True", f"{pad}i{k} = {value}"]
        if guard.is_false:
            return [f"{pad}act[{k}] = False", f"{pad}i{k} = {default}"]
        g = self.ref(guard)
        return [f"{pad}act[{k}] = {g}", f"{pad}i{k} = ({value}) if {g} else {default}"]

    def emit(self) -> list[str]:
        """Append (or yield) the successor: its bytes, its label bits, the input codes
        and which inputs were active."""
        lines, state, bits = self.packed()
        item = f"{state}, {bits}, tuple(ch), tuple(act)"
        return lines + [f"yield {item}" if self.lazy else f"out.append(({item}))"]

    def packed(self) -> tuple[list[str], str, str]:
        """The lines computing the wide codes of the successor, the code of its bytes
        (runs of variables whose next value is their value copied as slices of the
        state) and the code of its label bits."""
        lines, pieces, packed = [], [], []
        offsets = self.offsets()
        variables = self.system.state_vars
        copied: list[int] = []  # [start, end) of the current run of unchanged bytes

        def flush():
            if packed:
                pieces.append(f"bytes(({''.join(packed)}))")
                packed.clear()
            if copied:
                pieces.append(f"state[{copied[0]}:{copied[1]}]")
                copied.clear()

        for k, (v, nxt) in enumerate(zip(variables, self.nexts)):
            w = width(v.sort)
            if nxt.op is Op.VAR and nxt.value == v.name:
                if packed:
                    flush()
                if copied and copied[1] == offsets[k]:
                    copied[1] += w
                else:
                    flush()
                    copied[:] = [offsets[k], offsets[k] + w]
                continue
            if copied:
                flush()
            value = self.ref(nxt)
            if isinstance(v.sort, IntSort) and v.sort.low != 0:
                value = f"{value} - {v.sort.low}"
            if w == 1:
                packed.append(value + ", ")
                continue
            lines.append(f"w{k} = {value}")
            packed += [f"w{k} & 255, " if b == 0 else f"w{k} >> {8 * b} & 255, "
                       for b in range(w)]
        flush()
        bits = " | ".join(f"({1 << j} if {self.ref(label)} else 0)"
                          for j, label in enumerate(self.labels)) or "0"
        return lines, " + ".join(pieces) or 'b""', bits


_OPERATIONS = {
    Op.NOT: lambda a: f"(not {a[0]})",
    Op.AND: lambda a: "(" + " and ".join(a) + ")",
    Op.OR: lambda a: "(" + " or ".join(a) + ")",
    Op.EQ: lambda a: f"({a[0]} == {a[1]})",
    Op.LT: lambda a: f"({a[0]} < {a[1]})",
    Op.LE: lambda a: f"({a[0]} <= {a[1]})",
    Op.ADD: lambda a: f"({a[0]} + {a[1]})",
    Op.SUB: lambda a: f"({a[0]} - {a[1]})",
    Op.MUL: lambda a: f"({a[0]} * {a[1]})",
    Op.NEG: lambda a: f"(-{a[0]})",
    Op.ITE: lambda a: f"({a[1]} if {a[0]} else {a[2]})",
}
"""The code of each operator applied to the code of its arguments."""

_ODOMETER = """\
count += 1
if not count % {every}:
    if deadline is not None and clock() > deadline:
        raise DeadlineReached()
    if most is not None and count >= most:
        raise TooManyPaths()
k = top
while k >= 0:
    if act[k] and ch[k] < limits[k]:
{advance}
    ch[k] = 0
    k -= 1
else:
    {done}
start = k"""
"""Advance the choices from input `top` down (see the module docstring); `done` ends
the function when every choice has been made, `advance` grows input k."""

_ADVANCE = """\
        ch[k] += 1
        break"""

_ADVANCE_IF_RELEVANT = """\
        if rel[k]:
            ch[k] += 1
            break
        skipped(out, first[k], k)
        for j in outer[k]:
            rel[j] = True"""
"""Grow input k only if it mattered in its subtree; else mark it inactive in the
subtree's items, which counts as mattering to the inputs before it with a relevance
condition."""


def compile_on_demand(system: TransitionSystem, labels: Sequence[Expr] = ()
                      ) -> CompiledSystem:
    """The successor function of `system` that reads each input on demand:

        successors(state, limits, deadline=None, most=None)
            -> list[tuple[bytes, int, tuple[int, ...]]]

    lists each distinct (successor, bit mask of `labels`) once, with the input codes of
    one transition to it; past `most` distinct ones it raises `TooManyPaths`. `labels`
    are over the state *before* the tick and the inputs (not substituted, unlike
    `compile_system`'s).

    The inputs are enumerated as a decision tree: the function is evaluated with the
    inputs read so far held at their codes, and an input not held yet is, at its first
    read, held at code 0 (when its guard holds; otherwise it is its first value, not a
    choice). After each evaluation the last held input that can still grow grows and
    the ones held after it are released. Evaluation is a function of the values read,
    so every valuation of the inputs extends exactly one evaluated path: every
    successor is found, and an input that no value of the current path reads (a sensor
    whose reading the property ignores in this state) is never branched on; it is at
    code 0 in the transition returned. A constraint conjunct that fails rejects every
    extension of the path read so far."""
    source = _OnDemand(system, list(labels)).source()
    namespace: dict = {"clock": time.perf_counter, "DeadlineReached": DeadlineReached,
                       "TooManyPaths": TooManyPaths, "reader": _reader(system)}
    exec(compile(source, "<btverify on-demand successors>", "exec"), namespace)
    limits = [sort_size(i.sort) - 1 for i in system.inputs]
    return CompiledSystem(system, namespace["successors"], limits, source)


_COPIED_SIZE = 3
"""Most operators of an input-level node copied into its users (see `_copied`)."""


def _reader(system: TransitionSystem) -> Callable:
    """`reader(ch, held, trail)`: the function `read(k, active)` of one call of an
    on-demand successor function, the value of input k at its first read on a path:
    at its code if held, else (when its guard holds) held at code 0, else its first
    value."""
    values = []
    for i in system.inputs:
        sort = i.sort
        if isinstance(sort, BoolSort):
            values.append((1).__eq__)
        elif isinstance(sort, IntSort) and sort.low != 0:
            values.append(int(sort.low).__add__)
        else:
            values.append(int)
    first = [_runtime(i.sort, i.sort.values()[0]) for i in system.inputs]

    def reader(ch: list, held: list, trail: list) -> Callable:
        def read(k: int, active: bool):
            if held[k]:
                return values[k](ch[k])
            if active:
                held[k] = True
                trail.append(k)
            return first[k]
        return read
    return reader


class _OnDemand(_Generator):
    """`compile_on_demand`'s code: the state-level values once, then per evaluated
    path every input-level local in order (guards first), each input read through
    `_read`. All input levels are one level: only nodes with several users and roots
    become locals, the rest stays inlined in lazy `and`, `or`, `ite`."""

    def __init__(self, system: TransitionSystem, labels: list[Expr]):
        super().__init__(system, labels, lazy=False)
        self.inputs = {system.manager.var(i.name, i.sort).uid: k
                       for k, i in enumerate(system.inputs)}
        self.level = {uid: min(level, 0) for uid, level in self.level.items()}
        roots = self.guards + self.constraint + self.nexts + labels
        self.order = postorder(roots)
        self.local = self._locals(roots) - self._copied(roots)

    def _copied(self, roots: list[Expr]) -> set[int]:
        """Input-level nodes small enough to be copied into each of their users rather
        than computed into a local (which would read their inputs on every path)."""
        size: dict[int, int] = {}
        copied: set[int] = set()
        root_ids = {r.uid for r in roots}
        for node in self.order:
            if node.op is Op.CONST or node.op is Op.VAR:
                size[node.uid] = 0
                continue
            size[node.uid] = 1 + sum(size[a.uid] for a in node.args)
            if self.level[node.uid] != _STATE and node.uid not in root_ids \
                    and size[node.uid] <= _COPIED_SIZE:
                copied.add(node.uid)
            elif node.uid in self.local:
                size[node.uid] = 0
        return copied

    def arranged(self, node: Expr) -> tuple[Expr, ...]:
        """`and` and `or` evaluate what reads no input first and a bare input (or its
        negation) last, so that short-circuits spare reads."""
        if node.op is not Op.AND and node.op is not Op.OR:
            return node.args
        return tuple(sorted(node.args, key=self._rank))

    def _rank(self, node: Expr) -> int:
        if self.level[node.uid] == _STATE:
            return 0
        bare = node.args[0] if node.op is Op.NOT else node
        return 2 if bare.op is Op.VAR else 1

    def ref(self, node: Expr) -> str:
        k = self.inputs.get(node.uid) if node.op is Op.VAR else None
        if k is None:
            return super().ref(node)
        return self._read(k)

    def _read(self, k: int) -> str:
        guard = self.guards[k]
        if guard.is_false:
            sort = self.system.inputs[k].sort
            return repr(_runtime(sort, sort.values()[0]))
        return f"(i{k} if i{k} is not None else (i{k} := read({k}, {self.ref(guard)})))"

    def source(self) -> str:
        inputs = self.system.inputs
        checks = {c.uid for c in self.constraint}
        lines = ["def successors(state, limits, deadline=None, most=None):"]
        lines += self.unpack()
        lines.append("    out = {}")
        leaf: list[Expr] = []
        for node in self.order:
            if node.uid not in self.local:
                continue
            if self.level[node.uid] == _STATE:
                self.define(node, lines, "    ")
            else:
                leaf.append(node)
        for c in self.constraint:
            if self.level[c.uid] == _STATE:
                lines.append(f"    if not {self.ref(c)}: return []")
        lines += [f"    ch = [0] * {len(inputs)}",
                  f"    held = [False] * {len(inputs)}",
                  "    trail = []",
                  "    read = reader(ch, held, trail)",
                  "    count = 0",
                  "    while True:"]
        if inputs:
            lines.append("        " + " = ".join(f"i{k}" for k in range(len(inputs)))
                         + " = None")
        lines.append("        while True:")
        pad = " " * 12
        for node in leaf:
            self.define(node, lines, pad)
            if node.uid in checks:
                lines.append(f"{pad}if not {self.ref(node)}: break")
        for c in self.constraint:
            if self.level[c.uid] != _STATE and c.uid not in self.local:
                lines.append(f"{pad}if not {self.ref(c)}: break")
        lines += [pad + line for line in self.emit()]
        lines.append(pad + "break")
        done = "return [(u, bits, codes) for (u, bits), codes in out.items()]"
        lines += ["        " + line for line in
                  _BACKTRACK.format(every=_CHECK_EVERY, done=done).splitlines()]
        return "\n".join(lines) + "\n"

    def emit(self) -> list[str]:
        lines, state, bits = self.packed()
        return lines + [f"key = ({state}, {bits})",
                        "if key not in out:",
                        "    out[key] = tuple(ch)",
                        "    if most is not None and len(out) > most: raise TooManyPaths()"]


_BACKTRACK = """\
count += 1
if deadline is not None and not count % {every} and clock() > deadline:
    raise DeadlineReached()
while trail:
    k = trail[-1]
    if ch[k] < limits[k]:
        ch[k] += 1
        break
    ch[k] = 0
    held[k] = False
    trail.pop()
else:
    {done}"""
"""Grow the last held input that can grow, releasing the ones held after it; when none
can, every path is done: `done` (the statement that returns what was found)."""
