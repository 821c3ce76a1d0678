"""IR sorts and expressions as Z3 terms.

Two encodings of the finite sorts, chosen per query (`benchmarks/` compares them):

`IntEncoding`
    a Bool as a Z3 Bool; an `IntSort(low, high)` as a Z3 Int and an `EnumSort` as the
    Z3 Int of its value's index, with `bounds` stating the range;
`BitVecEncoding(width)`
    the same with signed bit-vectors of one `width` wide enough for every value any
    node of the translated expressions can take (the IR's interval sorts say how wide),
    so arithmetic never wraps.

No sort has a size limit. `Translator` turns a DAG of one `ExprManager` into Z3 terms
under an environment (variable name -> Z3 term), each distinct node once.
"""

from __future__ import annotations

from typing import Iterable, Mapping

import z3

from btverify.ir.expr import BoolSort, EnumSort, Expr, IntSort, Op, Sort, postorder


class IntEncoding:
    name = "int"

    def __init__(self, ctx: z3.Context | None = None):
        self.ctx = ctx

    def declare(self, name: str, sort: Sort) -> z3.ExprRef:
        if isinstance(sort, BoolSort):
            return z3.Bool(name, self.ctx)
        return z3.Int(name, self.ctx)

    def z3_sort(self, sort: Sort) -> z3.SortRef:
        return z3.BoolSort(self.ctx) if isinstance(sort, BoolSort) else z3.IntSort(self.ctx)

    def number(self, value: int) -> z3.ExprRef:
        return z3.IntVal(value, self.ctx)

    def constant(self, value, sort: Sort) -> z3.ExprRef:
        if isinstance(sort, BoolSort):
            return z3.BoolVal(bool(value), self.ctx)
        if isinstance(sort, EnumSort):
            return self.number(sort.index(value))
        return self.number(value)

    def bounds(self, term: z3.ExprRef, sort: Sort) -> z3.BoolRef | None:
        """The range of `term` as a formula (None for a Bool)."""
        if isinstance(sort, BoolSort):
            return None
        low, high = _range(sort)
        return z3.And(self.number(low) <= term, term <= self.number(high))

    def value(self, term: z3.ExprRef, sort: Sort):
        """The IR value of a model's value `term` (a Z3 numeral or Bool)."""
        if isinstance(sort, BoolSort):
            return z3.is_true(term)
        number = self.integer(term)
        return sort.values_[number] if isinstance(sort, EnumSort) else number

    def integer(self, term: z3.ExprRef) -> int:
        return term.as_long()


class BitVecEncoding(IntEncoding):
    name = "bitvec"

    def __init__(self, width: int, ctx: z3.Context | None = None):
        super().__init__(ctx)
        self.width = width

    def declare(self, name: str, sort: Sort) -> z3.ExprRef:
        if isinstance(sort, BoolSort):
            return z3.Bool(name, self.ctx)
        return z3.BitVec(name, self.width, self.ctx)

    def z3_sort(self, sort: Sort) -> z3.SortRef:
        if isinstance(sort, BoolSort):
            return z3.BoolSort(self.ctx)
        return z3.BitVecSort(self.width, self.ctx)

    def number(self, value: int) -> z3.ExprRef:
        return z3.BitVecVal(value, self.width, self.ctx)

    def integer(self, term: z3.ExprRef) -> int:
        return term.as_signed_long()


def _range(sort: Sort) -> tuple[int, int]:
    if isinstance(sort, IntSort):
        return sort.low, sort.high
    return 0, len(sort.values_) - 1


def width_for(exprs: Iterable[Expr], sorts: Iterable[Sort] = ()) -> int:
    """A signed bit-vector width holding every value of every node of `exprs` and of
    `sorts`."""
    largest = 1
    for sort in list(sorts) + [node.sort for node in postorder(list(exprs))]:
        if not isinstance(sort, BoolSort):
            low, high = _range(sort)
            largest = max(largest, abs(low), abs(high))
    return largest.bit_length() + 1


def encoding_named(name: str, exprs: Iterable[Expr], sorts: Iterable[Sort]) -> IntEncoding:
    """The encoding called `name` ("int" or "bitvec") for these expressions."""
    if name == "bitvec":
        return BitVecEncoding(width_for(exprs, sorts))
    if name == "int":
        return IntEncoding()
    raise ValueError(f"unknown encoding {name!r}")


class Translator:
    """IR expressions as Z3 terms under `env` (variable name -> term); results are
    memoised for the life of the translator."""

    def __init__(self, encoding: IntEncoding, env: Mapping[str, z3.ExprRef]):
        self.encoding = encoding
        self.env = env
        self.memo: dict[int, z3.ExprRef] = {}

    def __call__(self, expr: Expr) -> z3.ExprRef:
        memo = self.memo
        if expr.uid in memo:
            return memo[expr.uid]
        for node in postorder([expr]):
            if node.uid not in memo:
                memo[node.uid] = self._node(node, [memo[a.uid] for a in node.args])
        return memo[expr.uid]

    def _node(self, node: Expr, args: list[z3.ExprRef]) -> z3.ExprRef:
        op = node.op
        if op is Op.CONST:
            return self.encoding.constant(node.value, node.sort)
        if op is Op.VAR:
            return self.env[node.value]
        if op is Op.NOT:
            return z3.Not(args[0])
        if op is Op.AND:
            return z3.And(*args)
        if op is Op.OR:
            return z3.Or(*args)
        if op is Op.EQ:
            return args[0] == args[1]
        if op is Op.LT:
            return args[0] < args[1]
        if op is Op.LE:
            return args[0] <= args[1]
        if op is Op.ADD:
            return args[0] + args[1]
        if op is Op.SUB:
            return args[0] - args[1]
        if op is Op.MUL:
            return args[0] * args[1]
        if op is Op.NEG:
            return -args[0]
        return z3.If(args[0], args[1], args[2])
