"""The image of a state by layers of inputs whose partial ticks merge.

`compile_image(system, labels)` generates

    successors(state, limits, deadline=None, most=None)
        -> list[tuple[bytes, int, tuple[int, ...]]]

the distinct (successor, bit mask of `labels` on the successor) of `state`, each with
the input codes of one transition to it: the least valuation in the inputs' order
(lexicographically by code) that leads there, and the list ordered by those least
valuations. That is exactly what the enumeration of `btverify.ir.codegen.compile_system`
gives once its successors are reduced to the first valuation of each: the same
successors, in the same order, with the same codes.

The enumeration walks every path through the inputs; a tick whose nodes retry within
the tick (a RecoveryNode around conditions that fail synchronously) has a product of
paths. Here the inputs are taken one *layer* at a time, in the system's order. After
layer k what the rest of the tick can still read of the inputs 0..k is the *frontier*
of k: the values of the nodes of level at most k (the index of the last input they
read, as in `codegen`) read by a node of a later level or a root (a next-state
function, a label). Two partial valuations with the same frontier values have the same
continuations, so a layer keeps one entry per distinct frontier, with the least partial
valuation that reached it. The least full valuation of a successor extends the least
partial valuation of its frontier at every layer (replacing its prefix by a smaller one
of the same frontier keeps the successor and makes it smaller), and a layer is built
from its predecessor's entries in their order, each with its input's codes in
increasing order, so the first partial valuation inserted for a frontier is its least.

Per layer k and entry: the guard of input k (false: the input is its sort's first
value, code 0, as in the enumeration), each code of it up to `limits[k]`, the level-k
values, the level-k conjuncts of the input constraint (a failing one drops that
valuation), then the frontier of k as the next layer's key. The work is the sum over
layers of the distinct frontiers times the input's values, rather than the product of
the inputs' values along the paths. Partial valuations are kept as linked pairs (code,
rest) and spelled out only for the successors returned. A layer of more than `most`
entries raises `TooManyPaths` (a bound on the work of one state: the explicit engine's
`--max-states`).
"""

from __future__ import annotations

import time
from typing import Sequence

from btverify.ir.codegen import (
    CompiledSystem, DeadlineReached, TooManyPaths, _Generator, _STATE, input_value,
)
from btverify.ir.expr import Expr, sort_size, substitute
from btverify.ir.system import TransitionSystem

_CHECK_EVERY = 1024
"""Entries expanded between two looks at the clock."""


def compile_image(system: TransitionSystem, labels: Sequence[Expr] = ()) -> CompiledSystem:
    """The layered successor function of `system` (see the module docstring); `labels`
    are over the state variables and evaluated on the successor, as `compile_system`'s."""
    next_of = {v.name: system.next[v.name] for v in system.state_vars}
    label_exprs = [substitute(label, next_of) for label in labels]
    source = _Layers(system, label_exprs, lazy=False).source()
    namespace: dict = {"clock": time.perf_counter, "DeadlineReached": DeadlineReached,
                       "TooManyPaths": TooManyPaths}
    exec(compile(source, "<btverify layered successors>", "exec"), namespace)
    limits = [sort_size(i.sort) - 1 for i in system.inputs]
    return CompiledSystem(system, namespace["successors"], limits, source)


class _Layers(_Generator):
    """The code of `compile_image`: the state-level values once, then one loop per
    input over the previous layer's entries."""

    def frontiers(self) -> list[list[Expr]]:
        """For each input k, the nodes of level 0..k (locals and input variables) that a
        later level or the successor reads (the key of the layer after input k), in
        the order of `postorder`."""
        count = len(self.system.inputs)
        level = self.level
        last_use: dict[int, int] = {}
        for node in self.order:
            for a in node.args:
                if level[a.uid] != _STATE and level[a.uid] < level[node.uid]:
                    last_use[a.uid] = max(last_use.get(a.uid, -1), level[node.uid])
        for k, guard in enumerate(self.guards):
            if level[guard.uid] != _STATE:
                last_use[guard.uid] = max(last_use.get(guard.uid, -1), k)
        for root in self.nexts + self.labels:
            if level[root.uid] != _STATE:
                last_use[root.uid] = count
        out: list[list[Expr]] = [[] for _ in range(count)]
        for node in self.order:
            for k in range(level[node.uid], last_use.get(node.uid, -1)):
                out[k].append(node)
        return out

    def source(self) -> str:
        inputs = self.system.inputs
        by_level: dict[int, list[Expr]] = {}
        for node in self.order:
            if node.uid in self.local:
                by_level.setdefault(self.level[node.uid], []).append(node)
        checks: dict[int, list[Expr]] = {}
        for c in self.constraint:
            checks.setdefault(self.level[c.uid], []).append(c)
        lines = ["def successors(state, limits, deadline=None, most=None):"]
        lines += self.unpack()
        for node in by_level.get(_STATE, []):
            self.define(node, lines, "    ")
        for c in checks.get(_STATE, []):
            lines.append(f"    if not {self.ref(c)}: return []")
        lines += ["    count = 0", "    layer = {(): None}"]
        frontiers = self.frontiers()
        before: list[Expr] = []
        for k in range(len(inputs)):
            lines += self.layer(k, before, frontiers[k], by_level.get(k, []),
                                checks.get(k, []))
            before = frontiers[k]
        lines += self.finish(before)
        return "\n".join(lines) + "\n"

    def key(self, nodes: list[Expr]) -> str:
        return "(" + "".join(f"{self.ref(n)}, " for n in nodes) + ")"

    def layer(self, k: int, before: list[Expr], after: list[Expr], nodes: list[Expr],
              checks: list[Expr]) -> list[str]:
        """The loop of input k: from `layer` (keyed by the values of `before`) to the
        next layer (keyed by those of `after`)."""
        lines = ["    following = {}",
                 "    for key, path in layer.items():",
                 f"        {self.key(before)} = key",
                 "        count += 1",
                 "        if deadline is not None and not count % "
                 f"{_CHECK_EVERY} and clock() > deadline:",
                 "            raise DeadlineReached()"]
        lines += self.choices(k)
        for node in nodes:
            self.define(node, lines, " " * 12)
        for c in checks:
            lines.append(f"            if not {self.ref(c)}: continue")
        lines += [f"            reached = {self.key(after)}",
                  "            if reached not in following:",
                  f"                following[reached] = (c{k}, path)",
                  "    if most is not None and len(following) > most:",
                  "        raise TooManyPaths()",
                  "    layer = following"]
        return lines

    def choices(self, k: int) -> list[str]:
        """`for cK in <codes of input k>: iK = <its value>` (code 0 only, the first
        value, when its guard is false)."""
        guard = self.guards[k]
        value, default = input_value(self.system.inputs[k].sort, f"c{k}")
        pad = " " * 8
        if guard.is_false:
            return [f"{pad}for c{k} in (0,):", f"{pad}    i{k} = {default}"]
        if guard.is_true:
            return [f"{pad}for c{k} in range(limits[{k}] + 1):", f"{pad}    i{k} = {value}"]
        return [f"{pad}active = {self.ref(guard)}",
                f"{pad}for c{k} in (range(limits[{k}] + 1) if active else (0,)):",
                f"{pad}    i{k} = ({value}) if active else {default}"]

    def finish(self, last: list[Expr]) -> list[str]:
        """Each entry of the last layer as a successor, its label bits and its path."""
        count = len(self.system.inputs)
        lines = ["    out = {}",
                 "    for key, path in layer.items():",
                 f"        {self.key(last)} = key"]
        packing, state, bits = self.packed()
        lines += ["        " + line for line in packing]
        lines += [f"        item = ({state}, {bits})",
                  "        if item not in out:",
                  "            out[item] = path",
                  "    found = []",
                  "    for (successor, bits), path in out.items():",
                  f"        codes = [0] * {count}",
                  f"        at = {count - 1}",
                  "        while path is not None:",
                  "            codes[at], path = path",
                  "            at -= 1",
                  "        found.append((successor, bits, tuple(codes)))",
                  "    return found"]
        return lines
