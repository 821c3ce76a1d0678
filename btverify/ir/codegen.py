"""Compile a transition system into a Python successor function (built with `ast`).

The explicit engine spends its time computing successors, so each transition system is
turned into one generated function instead of being interpreted node by node:

    successors(state: bytes, limits: list[int]) -> list[tuple[bytes, int]]

A state is a `bytes` object, one byte per state variable: a Bool is 0/1, an Int its
value minus its lower bound, an Enum the index of its value (every sort must have at
most 256 values). The function returns each successor with a bit mask of `labels`
(boolean expressions over the state variables, evaluated on the successor).

Inside, the generated code

* unpacks the state into locals and computes every sub-expression that depends only on
  the state once, before enumerating inputs;
* enumerates inputs with an odometer over the inputs that are *active*: an input whose
  guard is false is fixed to its first value and not enumerated, so a state branches only
  on the choices of what is actually ticked in it (guards may read earlier inputs; the
  odometer always advances the last active input first, which keeps earlier guards
  unchanged);
* evaluates the input-dependent sub-expressions in topological order, with
  sub-expressions used more than once as locals and the others inlined, so `ite`,
  `and`, `or` stay lazy;
* `limits[k]` is the largest code input k may take (its sort size minus one); passing 0
  freezes input k at its first value (used when rebuilding traces on a full system).

`with_inputs=True` makes the function a generator (so that a caller looking for one
particular successor can stop early) and adds to each result the tuple of input codes and the tuple of the
indices of the inputs that were active (the others were fixed, not chosen).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from typing import Callable, Sequence

from btverify.ir.expr import (
    BoolSort, EnumSort, Expr, IntSort, Op, Sort, postorder, sort_size, substitute,
)
from btverify.ir.system import TransitionSystem

_MAX_INLINE_DEPTH = 30


def encode(sort: Sort, value) -> int:
    if isinstance(sort, BoolSort):
        return int(bool(value))
    if isinstance(sort, IntSort):
        return value - sort.low
    return sort.index(value)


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
    """The generated successor function of a system and what it needs."""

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
                list(range(sort_size(v.sort)))
            states = [s + bytes([c]) for s in states for c in codes]
        return states

    def encode_state(self, values) -> bytes:
        return bytes(encode(v.sort, values[v.name]) for v in self.system.state_vars)

    def decode_state(self, state: bytes) -> dict:
        return {v.name: decode(v.sort, c) for v, c in zip(self.system.state_vars, state)}

    def decode_inputs(self, codes: Sequence[int], active: Sequence[int]) -> dict:
        """The active inputs of one transition, by name."""
        inputs = self.system.inputs
        return {inputs[k].name: decode(inputs[k].sort, codes[k]) for k in sorted(active)}


def compile_system(system: TransitionSystem, labels: Sequence[Expr] = (),
                   with_inputs: bool = False) -> CompiledSystem:
    """Generate the successor function of `system` (see the module docstring)."""
    for v in list(system.state_vars) + list(system.inputs):
        if sort_size(v.sort) > 256:
            raise ValueError(f"{v.name}: sorts of more than 256 values are not supported "
                             "by the explicit engine")
    next_of = {v.name: system.next[v.name] for v in system.state_vars}
    label_exprs = [substitute(label, next_of) for label in labels]
    return _Generator(system, label_exprs, with_inputs).build()


class _Generator:
    def __init__(self, system: TransitionSystem, labels: list[Expr], with_inputs: bool):
        self.system = system
        self.labels = labels
        self.with_inputs = with_inputs
        self.state_index = {v.name: k for k, v in enumerate(system.state_vars)}
        self.input_index = {i.name: k for k, i in enumerate(system.inputs)}
        self.names: dict[int, str] = {}

    # ---- analysis
    def build(self) -> CompiledSystem:
        system = self.system
        roots = [system.next[v.name] for v in system.state_vars] + self.labels \
            + [system.input_constraint] + [i.guard for i in system.inputs]
        order = postorder(roots)
        depends: dict[int, bool] = {}
        uses: dict[int, int] = {}
        for node in order:
            if node.op is Op.VAR:
                depends[node.uid] = node.value in self.input_index
            else:
                depends[node.uid] = any(depends[a.uid] for a in node.args)
            for a in node.args:
                uses[a.uid] = uses.get(a.uid, 0) + 1
        for root in roots:
            uses[root.uid] = uses.get(root.uid, 0) + 1
        for i in system.inputs:
            uses[i.guard.uid] = uses.get(i.guard.uid, 0) + 1
        self.depends = depends
        self.shared = {n.uid for n in order
                       if n.op not in (Op.CONST,) and (uses.get(n.uid, 0) > 1 or n.op is Op.VAR)}
        self.order = order
        module = self.module()
        source = ast.unparse(module)
        namespace: dict = {}
        exec(compile(module, "<btverify successors>", "exec"), namespace)
        limits = [sort_size(i.sort) - 1 for i in system.inputs]
        return CompiledSystem(system, namespace["successors"], limits, source)

    # ---- expressions
    def name_of(self, node: Expr) -> str:
        name = self.names.get(node.uid)
        if name is None:
            name = f"e{node.uid}"
            self.names[node.uid] = name
        return name

    def expr(self, node: Expr, depth: int = 0) -> ast.expr:
        if node.op is Op.CONST:
            return ast.Constant(_runtime(node.sort, node.value))
        if node.uid in self.shared and node.uid in self.defined:
            return ast.Name(self.name_of(node), ast.Load())
        if depth > _MAX_INLINE_DEPTH:
            self.define(node)
            return ast.Name(self.name_of(node), ast.Load())
        args = [self.expr(a, depth + 1) for a in node.args]
        op = node.op
        if op is Op.NOT:
            return ast.UnaryOp(ast.Not(), args[0])
        if op is Op.AND:
            return ast.BoolOp(ast.And(), args)
        if op is Op.OR:
            return ast.BoolOp(ast.Or(), args)
        if op in (Op.EQ, Op.LT, Op.LE):
            cmp = {Op.EQ: ast.Eq(), Op.LT: ast.Lt(), Op.LE: ast.LtE()}[op]
            return ast.Compare(args[0], [cmp], [args[1]])
        if op in (Op.ADD, Op.SUB, Op.MUL):
            binop = {Op.ADD: ast.Add(), Op.SUB: ast.Sub(), Op.MUL: ast.Mult()}[op]
            return ast.BinOp(args[0], binop, args[1])
        if op is Op.NEG:
            return ast.UnaryOp(ast.USub(), args[0])
        if op is Op.ITE:
            return ast.IfExp(args[0], args[1], args[2])
        raise AssertionError(op)

    def define(self, node: Expr) -> None:
        """Emit `eN = <expr>` into the current block (once)."""
        if node.uid in self.defined:
            return
        value = self.expr_body(node)
        self.block.append(ast.Assign([ast.Name(self.name_of(node), ast.Store())], value))
        self.defined.add(node.uid)

    def expr_body(self, node: Expr) -> ast.expr:
        saved = node.uid in self.shared
        self.shared.discard(node.uid)
        try:
            return self.expr(node, 0)
        finally:
            if saved:
                self.shared.add(node.uid)

    # ---- the function
    def module(self) -> ast.Module:
        system = self.system
        self.defined: set[int] = set()
        pre: list[ast.stmt] = []
        loop: list[ast.stmt] = []
        state_names = [f"s{k}" for k in range(len(system.state_vars))]
        if state_names:
            target = ast.Tuple([ast.Name(n, ast.Store()) for n in state_names], ast.Store()) \
                if len(state_names) > 1 else ast.Tuple([ast.Name(state_names[0], ast.Store())],
                                                      ast.Store())
            pre.append(ast.Assign([target], ast.Name("state", ast.Load())))
        for k, v in enumerate(system.state_vars):
            var = system.manager.var(v.name, v.sort)
            self.names[var.uid] = f"s{k}"
            if isinstance(v.sort, IntSort) and v.sort.low != 0:
                pre.append(_assign(f"s{k}", ast.BinOp(ast.Name(f"s{k}", ast.Load()), ast.Add(),
                                                      ast.Constant(v.sort.low))))
            elif isinstance(v.sort, BoolSort):
                pre.append(_assign(f"s{k}", ast.Compare(ast.Name(f"s{k}", ast.Load()),
                                                        [ast.Eq()], [ast.Constant(1)])))
            self.defined.add(var.uid)
        guard_of = {i.name: i.guard for i in system.inputs}
        self.block = pre
        for node in self.order:
            if node.op in (Op.CONST, Op.VAR) or self.depends[node.uid]:
                continue
            if node.uid in self.shared:
                self.define(node)
        self.block = loop
        loop.append(_assign("act", ast.List([], ast.Load())))
        for node in self.order:
            if not self.depends[node.uid]:
                continue
            if node.op is Op.VAR:
                self.read_input(node, guard_of[node.value])
            elif node.uid in self.shared:
                self.define(node)
        packed = []
        for v in system.state_vars:
            value = self.expr(system.next[v.name])
            if isinstance(v.sort, IntSort) and v.sort.low != 0:
                value = ast.BinOp(value, ast.Sub(), ast.Constant(v.sort.low))
            packed.append(value)
        label_bits: ast.expr = ast.Constant(0)
        for j, label in enumerate(self.labels):
            bit = ast.IfExp(self.expr(label), ast.Constant(1 << j), ast.Constant(0))
            label_bits = ast.BinOp(label_bits, ast.BitOr(), bit)
        item = [ast.Call(ast.Name("bytes", ast.Load()), [ast.Tuple(packed, ast.Load())], []),
                label_bits]
        if self.with_inputs:
            for listed in ("ch", "act"):
                item.append(ast.Call(ast.Name("tuple", ast.Load()),
                                     [ast.Name(listed, ast.Load())], []))
        if self.with_inputs:
            emit = ast.Expr(ast.Yield(ast.Tuple(item, ast.Load())))
        else:
            emit = ast.Expr(ast.Call(ast.Attribute(ast.Name("out", ast.Load()), "append",
                                                   ast.Load()), [ast.Tuple(item, ast.Load())], []))
        loop.append(ast.If(self.expr(system.input_constraint), [emit], []))
        loop.extend(_odometer(self.with_inputs))
        body = pre + [
            _assign("out", ast.List([], ast.Load())),
            _assign("ch", ast.BinOp(ast.List([ast.Constant(0)], ast.Load()), ast.Mult(),
                                    ast.Constant(len(system.inputs)))),
            ast.While(ast.Constant(True), loop, []),
        ]
        func = ast.FunctionDef(
            "successors",
            ast.arguments([], [ast.arg("state"), ast.arg("limits")], None, [], [], None, []),
            body, [], None)
        module = ast.Module([func], [])
        return ast.fix_missing_locations(module)

    def read_input(self, var: Expr, guard: Expr) -> None:
        """`if guard: x = ch[k] (+low); act.append(k)  else: x = first value`."""
        k = self.input_index[var.value]
        sort = var.sort
        name = self.name_of(var)
        code = ast.Subscript(ast.Name("ch", ast.Load()), ast.Constant(k), ast.Load())
        if isinstance(sort, IntSort) and sort.low != 0:
            value = ast.BinOp(code, ast.Add(), ast.Constant(sort.low))
        elif isinstance(sort, BoolSort):
            value = ast.Compare(code, [ast.Eq()], [ast.Constant(1)])
        else:
            value = code
        default = _runtime(sort, sort.values()[0])
        active = [_assign(name, value),
                  ast.Expr(ast.Call(ast.Attribute(ast.Name("act", ast.Load()), "append",
                                                  ast.Load()), [ast.Constant(k)], []))]
        if guard.is_true:
            self.block.extend(active)
        elif guard.is_false:
            self.block.append(_assign(name, ast.Constant(default)))
        else:
            self.block.append(ast.If(self.expr(guard), active,
                                     [_assign(name, ast.Constant(default))]))
        self.defined.add(var.uid)


def _assign(name: str, value: ast.expr) -> ast.stmt:
    return ast.Assign([ast.Name(name, ast.Store())], value)


_ODOMETER = """
def advance():
    if len(act) > 1:
        act.sort()
    k = len(act) - 1
    while k >= 0:
        j = act[k]
        if ch[j] < limits[j]:
            ch[j] += 1
            break
        ch[j] = 0
        k -= 1
    else:
        return out
"""


def _odometer(generator: bool) -> list[ast.stmt]:
    """Advance the choice vector: the last active input that can still grow grows, the
    active inputs after it restart; when none can grow, every choice has been made and
    the function returns (a generator just stops). A fixed template, parsed per use."""
    body = ast.parse(_ODOMETER).body[0].body
    if generator:
        body[-1].orelse = [ast.Return(None)]
    return body
