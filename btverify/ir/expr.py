"""Finite-domain expressions: an immutable, hash-consed DAG owned by an `ExprManager`.

Every expression of a transition system (next-state functions, guards, property atoms)
is an `Expr` built by one `ExprManager`. The manager interns nodes: building the same
operator over the same arguments twice returns the same object, so equality is identity,
`is` compares structure, and shared sub-terms are shared in memory. There is no global
table: two managers never mix, and an expression must only be combined with expressions
of the manager that built it.

Sorts
    `BOOL`; `IntSort(low, high)` (inclusive bounds); `EnumSort(name, values)` (a finite
    set of strings). The sort of an arithmetic result is the interval its operands allow
    (`x + y` with x in 0..3, y in 1..2 has sort 1..5): arithmetic never wraps, and
    `ExprManager.in_range(e, sort)` states when a value fits a narrower sort, which is how
    callers detect overflow.

Operators (the core set; every other connective is a smart constructor over these)
    const, var, not, and, or, eq, lt, le, add, sub, mul, neg, ite.
    `implies`, `iff`, `ne`, `gt`, `ge` rewrite into the core. Constructors simplify:
    constant folding, interval reasoning on comparisons, boolean identities (flattening,
    absorption of constants, `x and not x`), `ite` with equal branches, constant
    conditions, nested `ite` on the same condition, and equality pushed through an `ite`
    whose branches are constants (so `status' == RUNNING` reduces to a boolean guard).

Support
    Every node carries `support`, the set of variables it reads as a bit mask over the
    manager's variables (bit k = the k-th variable created), computed when the node is
    interned. `free_vars` decodes it; `ExprManager.mask(names)` builds masks to test
    against, so "does e read one of these?" is one `&`, whatever the size of the DAG.

Walking
    `postorder` lists a DAG's distinct nodes, arguments first, without recursion;
    `evaluate` and `substitute` walk it bottom-up, once per distinct node.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping


# --------------------------------------------------------------------------- sorts

@dataclass(frozen=True, slots=True)
class BoolSort:
    def __str__(self) -> str:
        return "Bool"

    def values(self) -> tuple:
        return (False, True)


@dataclass(frozen=True, slots=True)
class IntSort:
    """Integers `low..high` inclusive."""

    low: int
    high: int

    def __post_init__(self):
        if self.low > self.high:
            raise ValueError(f"empty integer range {self.low}..{self.high}")

    def __str__(self) -> str:
        return f"Int[{self.low}..{self.high}]"

    def values(self) -> range:
        """The values in order, as a `range`: a Delay of 4e9 ms counts ticks in a sort
        of 40 million values, which membership and the first value must not list."""
        return range(self.low, self.high + 1)


@dataclass(frozen=True, slots=True)
class EnumSort:
    """A named finite set of string values, in a fixed order."""

    name: str
    values_: tuple[str, ...]

    def __post_init__(self):
        if not self.values_ or len(set(self.values_)) != len(self.values_):
            raise ValueError(f"enum {self.name} needs distinct values, got {self.values_}")

    def __str__(self) -> str:
        return f"Enum[{self.name}]"

    def values(self) -> tuple:
        return self.values_

    def index(self, value: str) -> int:
        return self.values_.index(value)


Sort = BoolSort | IntSort | EnumSort
BOOL = BoolSort()


def sort_size(sort: Sort) -> int:
    """How many values a sort has."""
    if isinstance(sort, BoolSort):
        return 2
    if isinstance(sort, IntSort):
        return sort.high - sort.low + 1
    return len(sort.values_)


# --------------------------------------------------------------------------- nodes

class Op(enum.Enum):
    CONST = "const"
    VAR = "var"
    NOT = "not"
    AND = "and"
    OR = "or"
    EQ = "eq"
    LT = "lt"
    LE = "le"
    ADD = "add"
    SUB = "sub"
    MUL = "mul"
    NEG = "neg"
    ITE = "ite"

    __hash__ = object.__hash__  # members are singletons; Enum's own hash is Python code


class Expr:
    """One interned node. `value` is the constant (bool, int, or enum string) of a CONST,
    the name of a VAR, None otherwise. `uid` orders nodes by creation (arguments before
    the nodes that use them); `support` is the mask of the variables the node reads (see
    the module docstring; nodes reading the same variables share one mask object).
    Do not construct directly: use an `ExprManager`."""

    __slots__ = ("op", "args", "sort", "value", "uid", "manager", "support")

    def __init__(self, op: Op, args: tuple["Expr", ...], sort: Sort, value, uid: int,
                 manager: "ExprManager", support: int):
        self.op = op
        self.args = args
        self.sort = sort
        self.value = value
        self.uid = uid
        self.manager = manager
        self.support = support

    def is_const(self, value=None) -> bool:
        if self.op is not Op.CONST:
            return False
        return value is None or (self.value == value and type(self.value) is type(value))

    @property
    def is_true(self) -> bool:
        return self.op is Op.CONST and self.value is True

    @property
    def is_false(self) -> bool:
        return self.op is Op.CONST and self.value is False

    def __repr__(self) -> str:
        return to_text(self)


# --------------------------------------------------------------------------- manager

class ExprManager:
    """Builds and interns expressions. Constructors take and return `Expr`s of this
    manager; Python values (bool, int, str) passed where an `Expr` is expected are
    rejected, use `const`."""

    def __init__(self):
        self._table: dict[tuple, Expr] = {}
        self._vars: dict[str, Expr] = {}
        self._var_list: list[Expr] = []  # bit k of a support mask = _var_list[k]
        self._eq_const: dict[tuple[int, int], Expr] = {}  # (ite uid, constant uid) -> ==
        self._supports: dict[int, int] = {}  # one object per distinct support mask
        self.TRUE = self._make(Op.CONST, (), BOOL, True)
        self.FALSE = self._make(Op.CONST, (), BOOL, False)

    def __len__(self) -> int:
        return len(self._table)

    def _make(self, op: Op, args: tuple[Expr, ...], sort: Sort, value=None) -> Expr:
        """The interned node. An operator node's sort follows from its arguments, so
        it is keyed by them alone; a constant by its value, type and sort."""
        if op is Op.CONST:
            key = (op, value, type(value), sort)
        elif op is Op.VAR:
            key = (op, value)
        else:
            key = (op, args)
        node = self._table.get(key)
        if node is None:
            if op is Op.VAR:
                support = 1 << len(self._var_list)
            else:
                support = 0
                for a in args:
                    support |= a.support
                support = self._supports.setdefault(support, support)
            node = Expr(op, args, sort, value, len(self._table), self, support)
            self._table[key] = node
            if op is Op.VAR:
                self._var_list.append(node)
        return node

    def mask(self, names: Iterable[str]) -> int:
        """The support mask of the variables named (names never built are left out)."""
        mask = 0
        for name in names:
            var = self._vars.get(name)
            if var is not None:
                mask |= var.support
        return mask

    def variables_of(self, mask: int) -> list[Expr]:
        """The VAR nodes of a support mask, in creation order (one scan of the mask's
        binary digits: clearing bits one at a time would copy a wide mask per bit)."""
        found = []
        if mask:
            digits = bin(mask)[:1:-1]  # least significant first
            var_list = self._var_list
            k = digits.find("1")
            while k >= 0:
                found.append(var_list[k])
                k = digits.find("1", k + 1)
        return found

    def _own(self, *exprs: Expr) -> None:
        for e in exprs:
            if e.__class__ is not Expr or e.manager is not self:
                raise TypeError(f"not an expression of this manager: {e!r}")

    def _own_bool(self, e: Expr) -> None:
        """`_own` and a check that every argument is Bool, in one (the hot path of the
        boolean constructors)."""
        if e.__class__ is not Expr or e.manager is not self:
            raise TypeError(f"not an expression of this manager: {e!r}")
        if e.sort.__class__ is not BoolSort:
            raise TypeError(f"expected a Bool expression, got {e.sort}: {e!r}")

    # ---- leaves
    def const(self, value, sort: Sort | None = None) -> Expr:
        """A constant. Without `sort`: bool -> BOOL, int -> IntSort(v, v); an enum
        constant needs its `EnumSort`."""
        if isinstance(value, bool):
            return self.TRUE if value else self.FALSE
        if isinstance(value, int):
            if sort is not None and not isinstance(sort, IntSort):
                raise TypeError(f"{value} is not of sort {sort}")
            return self._make(Op.CONST, (), IntSort(value, value), value)
        if isinstance(value, str):
            if not isinstance(sort, EnumSort) or value not in sort.values_:
                raise TypeError(f"{value!r} is not a value of {sort}")
            return self._make(Op.CONST, (), sort, value)
        raise TypeError(f"unsupported constant {value!r}")

    def var(self, name: str, sort: Sort) -> Expr:
        """The variable `name`; a name has one sort for the life of the manager."""
        known = self._vars.get(name)
        if known is not None:
            if known.sort != sort:
                raise TypeError(f"variable {name} already has sort {known.sort}, not {sort}")
            return known
        node = self._make(Op.VAR, (), sort, name)
        self._vars[name] = node
        return node

    def lookup(self, name: str) -> Expr | None:
        return self._vars.get(name)

    # ---- boolean
    def not_(self, a: Expr) -> Expr:
        self._own_bool(a)
        if a.op is Op.CONST:
            return self.FALSE if a.value else self.TRUE
        if a.op is Op.NOT:
            return a.args[0]
        return self._make(Op.NOT, (a,), BOOL)

    def and_(self, *args: Expr) -> Expr:
        return self._junction(Op.AND, args)

    def or_(self, *args: Expr) -> Expr:
        return self._junction(Op.OR, args)

    def _junction(self, op: Op, args: Iterable[Expr]) -> Expr:
        unit, zero = (self.TRUE, self.FALSE) if op is Op.AND else (self.FALSE, self.TRUE)
        flat: dict[int, Expr] = {}
        stack = list(args)
        const, negation = Op.CONST, Op.NOT
        while stack:
            a = stack.pop()
            if a.__class__ is not Expr or a.manager is not self or a.sort is not BOOL:
                self._own_bool(a)
            if a.op is const:
                if a is zero:
                    return zero
                continue
            if a.op is op and len(a.args) <= _FLATTEN_LIMIT:
                stack.extend(a.args)
                continue
            flat[a.uid] = a
        for a in flat.values():
            if a.op is negation and a.args[0].uid in flat:
                return zero
        if not flat:
            return unit
        if len(flat) == 1:
            return next(iter(flat.values()))
        return self._make(op, tuple(flat[k] for k in sorted(flat)), BOOL)

    def implies(self, a: Expr, b: Expr) -> Expr:
        return self.or_(self.not_(a), b)

    def iff(self, a: Expr, b: Expr) -> Expr:
        return self.eq(a, b)

    # ---- comparisons
    def eq(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_comparable(a, b)
        if a is b:
            return self.TRUE
        if a.op is Op.CONST and b.op is Op.CONST:
            return self.const(a.value == b.value)
        if a.op is Op.CONST:
            a, b = b, a
        if a.sort.__class__ is IntSort and b.sort.__class__ is IntSort:
            if a.sort.high < b.sort.low or b.sort.high < a.sort.low:
                return self.FALSE
        if b.op is Op.CONST and a.op is Op.ITE:
            return self._eq_through_ite(a, b)
        return self._eq_leaf(a, b)

    def _eq_leaf(self, a: Expr, b: Expr) -> Expr:
        """`a == b` for `a` not a constant and not an `ite` to push through."""
        if a.sort.__class__ is BoolSort:
            if b.op is Op.CONST:
                return a if b.value else self.not_(a)
            if a.op is Op.NOT and b.op is Op.NOT:
                return self.eq(a.args[0], b.args[0])
        if b.op is Op.CONST and a.sort.__class__ is EnumSort and len(a.sort.values_) == 1:
            return self.TRUE
        first, second = (a, b) if a.uid < b.uid else (b, a)
        return self._make(Op.EQ, (first, second), BOOL)

    def _eq_through_ite(self, a: Expr, b: Expr) -> Expr:
        """`ite(c, t, e) == b` as `ite(c, t == b, e == b)` for a constant `b`, through
        every `ite` below, iteratively (chains are as long as a Sequence has children).
        Each result is remembered per (ite, constant): a chain that grows by one `ite` at
        a time (a status set again and again) costs one step per new link, and an `ite`
        shared by several branches is rewritten once."""
        memo = self._eq_const
        stack = [a]
        while stack:
            node = stack[-1]
            if (node.uid, b.uid) in memo:
                stack.pop()
                continue
            waiting = [x for x in node.args[1:]
                       if x.op is Op.ITE and (x.uid, b.uid) not in memo]
            if waiting:
                stack.extend(waiting)
                continue
            stack.pop()
            cond, then, other = node.args
            memo[(node.uid, b.uid)] = self.ite(cond, self._eq_branch(then, b),
                                               self._eq_branch(other, b))
        return memo[(a.uid, b.uid)]

    def _eq_branch(self, branch: Expr, b: Expr) -> Expr:
        """`branch == b` for a branch of an `ite` `_eq_through_ite` has rewritten."""
        if branch.op is Op.ITE:
            return self._eq_const[(branch.uid, b.uid)]
        return self.eq(branch, b)

    def ne(self, a: Expr, b: Expr) -> Expr:
        return self.not_(self.eq(a, b))

    def lt(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_int(a, b)
        if a.sort.high < b.sort.low:
            return self.TRUE
        if a.sort.low >= b.sort.high:
            return self.FALSE
        if a is b:
            return self.FALSE
        return self._make(Op.LT, (a, b), BOOL)

    def le(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_int(a, b)
        if a.sort.high <= b.sort.low or a is b:
            return self.TRUE
        if a.sort.low > b.sort.high:
            return self.FALSE
        return self._make(Op.LE, (a, b), BOOL)

    def gt(self, a: Expr, b: Expr) -> Expr:
        return self.lt(b, a)

    def ge(self, a: Expr, b: Expr) -> Expr:
        return self.le(b, a)

    def in_range(self, a: Expr, sort: IntSort) -> Expr:
        """True when the value of `a` lies within `sort` (FALSE/TRUE when the interval
        of `a` decides it): the overflow check of an assignment."""
        return self.and_(self.le(self.const(sort.low), a), self.le(a, self.const(sort.high)))

    # ---- arithmetic
    def add(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_int(a, b)
        if a.op is Op.CONST and b.op is Op.CONST:
            return self.const(a.value + b.value)
        if a.is_const(0):
            return b
        if b.is_const(0):
            return a
        if b.op is Op.CONST or (a.op is not Op.CONST and b.uid < a.uid):
            a, b = b, a
        return self._make(Op.ADD, (a, b), IntSort(a.sort.low + b.sort.low,
                                                  a.sort.high + b.sort.high))

    def sub(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_int(a, b)
        if a.op is Op.CONST and b.op is Op.CONST:
            return self.const(a.value - b.value)
        if b.is_const(0):
            return a
        if a is b:
            return self.const(0)
        return self._make(Op.SUB, (a, b), IntSort(a.sort.low - b.sort.high,
                                                  a.sort.high - b.sort.low))

    def mul(self, a: Expr, b: Expr) -> Expr:
        self._own(a, b)
        _need_int(a, b)
        if a.op is Op.CONST and b.op is Op.CONST:
            return self.const(a.value * b.value)
        for x, y in ((a, b), (b, a)):
            if x.is_const(0):
                return x
            if x.is_const(1):
                return y
        corners = [p * q for p in (a.sort.low, a.sort.high) for q in (b.sort.low, b.sort.high)]
        first, second = (a, b) if a.uid < b.uid else (b, a)
        return self._make(Op.MUL, (first, second), IntSort(min(corners), max(corners)))

    def neg(self, a: Expr) -> Expr:
        self._own(a)
        _need_int(a)
        if a.op is Op.CONST:
            return self.const(-a.value)
        if a.op is Op.NEG:
            return a.args[0]
        return self._make(Op.NEG, (a,), IntSort(-a.sort.high, -a.sort.low))

    # ---- if-then-else
    def ite(self, c: Expr, t: Expr, e: Expr) -> Expr:
        self._own_bool(c)
        self._own(t, e)
        sort = t.sort if t.sort is e.sort else _join_sorts(t.sort, e.sort)
        if c.op is Op.CONST:
            return t if c.value else e
        if t is e:
            return t
        if c.op is Op.NOT:
            return self.ite(c.args[0], e, t)
        if t.op is Op.ITE and t.args[0] is c:
            return self.ite(c, t.args[1], e)
        if e.op is Op.ITE and e.args[0] is c:
            return self.ite(c, t, e.args[2])
        if sort.__class__ is BoolSort:
            if t.op is Op.CONST:
                return self.or_(c, e) if t.value else self.and_(self.not_(c), e)
            if e.op is Op.CONST:
                return self.or_(self.not_(c), t) if e.value else self.and_(c, t)
        return self._make(Op.ITE, (c, t, e), sort)

    def ite_chain(self, cases: Iterable[tuple[Expr, Expr]], default: Expr) -> Expr:
        """`ite(c1, v1, ite(c2, v2, ... default))`: the first true case wins."""
        result = default
        for cond, value in reversed(list(cases)):
            result = self.ite(cond, value, result)
        return result


_FLATTEN_LIMIT = 4
"""Nested and/or nodes with more arguments are kept as one argument: flattening a chain
built one disjunct at a time would make it quadratic."""


def _need_int(*exprs: Expr) -> None:
    for e in exprs:
        if not isinstance(e.sort, IntSort):
            raise TypeError(f"expected an Int expression, got {e.sort}: {e!r}")


def _need_comparable(a: Expr, b: Expr) -> None:
    if a.sort is b.sort:
        return
    if isinstance(a.sort, IntSort) and isinstance(b.sort, IntSort):
        return
    if a.sort != b.sort:
        raise TypeError(f"cannot compare {a.sort} with {b.sort}")


def _join_sorts(a: Sort, b: Sort) -> Sort:
    if isinstance(a, IntSort) and isinstance(b, IntSort):
        return IntSort(min(a.low, b.low), max(a.high, b.high))
    if a != b:
        raise TypeError(f"ite branches of different sorts: {a} and {b}")
    return a


# --------------------------------------------------------------------------- walking

def postorder(roots: Iterable[Expr]) -> list[Expr]:
    """Every distinct node reachable from `roots`, each after its arguments."""
    order: list[Expr] = []
    seen: set[int] = set()
    for root in roots:
        if root.uid in seen:
            continue
        stack: list[tuple[Expr, bool]] = [(root, False)]
        while stack:
            node, expanded = stack.pop()
            if expanded:
                order.append(node)
                continue
            if node.uid in seen:
                continue
            seen.add(node.uid)
            stack.append((node, True))
            for arg in reversed(node.args):
                if arg.uid not in seen:
                    stack.append((arg, False))
    return order


def free_vars(expr: Expr | Iterable[Expr]) -> frozenset[Expr]:
    """The VAR nodes an expression (or several, of one manager) depends on."""
    roots = [expr] if isinstance(expr, Expr) else list(expr)
    if not roots:
        return frozenset()
    mask = 0
    for root in roots:
        mask |= root.support
    return frozenset(roots[0].manager.variables_of(mask))


_PY_OPS: dict[Op, Callable] = {
    Op.NOT: lambda a: not a,
    Op.AND: lambda *a: all(a),
    Op.OR: lambda *a: any(a),
    Op.EQ: lambda a, b: a == b,
    Op.LT: lambda a, b: a < b,
    Op.LE: lambda a, b: a <= b,
    Op.ADD: lambda a, b: a + b,
    Op.SUB: lambda a, b: a - b,
    Op.MUL: lambda a, b: a * b,
    Op.NEG: lambda a: -a,
    Op.ITE: lambda c, t, e: t if c else e,
}


def evaluate(expr: Expr, assignment: Mapping[str, object]):
    """The value of `expr` when each variable has the value `assignment[name]` (bool,
    int or enum string). A slow reference evaluator for tests and trace decoding; the
    explicit engine compiles expressions instead (`btverify.ir.codegen`)."""
    return evaluate_all([expr], assignment)[0]


def evaluate_all(exprs: list[Expr], assignment: Mapping[str, object]) -> list:
    """`evaluate` on each of `exprs`, each shared sub-term computed once."""
    values: dict[int, object] = {}
    for node in postorder(exprs):
        if node.op is Op.CONST:
            values[node.uid] = node.value
        elif node.op is Op.VAR:
            try:
                values[node.uid] = assignment[node.value]
            except KeyError:
                raise KeyError(f"no value for variable {node.value}") from None
        else:
            values[node.uid] = _PY_OPS[node.op](*(values[a.uid] for a in node.args))
    return [values[e.uid] for e in exprs]


def substitute(expr: Expr, mapping: Mapping[str, Expr]) -> Expr:
    """`expr` with every variable named in `mapping` replaced (simplifying on the way)."""
    return substitute_all([expr], mapping)[0]


def substitute_all(exprs: list[Expr], mapping: Mapping[str, Expr]) -> list[Expr]:
    """`substitute` on each of `exprs` (of one manager), sharing the work on their
    common sub-terms; expressions that read no variable of `mapping` are returned as
    they are."""
    if not exprs:
        return []
    m = exprs[0].manager
    touched = m.mask(mapping)
    done: dict[int, Expr] = {}
    rebuild = {
        Op.NOT: m.not_, Op.AND: m.and_, Op.OR: m.or_, Op.EQ: m.eq, Op.LT: m.lt,
        Op.LE: m.le, Op.ADD: m.add, Op.SUB: m.sub, Op.MUL: m.mul, Op.NEG: m.neg,
        Op.ITE: m.ite,
    }
    for root in exprs:
        stack = [(root, False)]
        while stack:
            node, ready = stack.pop()
            if node.uid in done:
                continue
            if not node.support & touched:
                done[node.uid] = node
            elif node.op is Op.VAR:
                done[node.uid] = mapping[node.value]
            elif ready:
                done[node.uid] = rebuild[node.op](*(done[a.uid] for a in node.args))
            else:
                stack.append((node, True))
                stack.extend((a, False) for a in node.args if a.uid not in done)
    return [done[e.uid] for e in exprs]


_INFIX = {Op.AND: " & ", Op.OR: " | ", Op.EQ: " == ", Op.LT: " < ", Op.LE: " <= ",
          Op.ADD: " + ", Op.SUB: " - ", Op.MUL: " * "}


def to_text(expr: Expr, limit: int = 400) -> str:
    """A readable rendering (shared sub-terms repeated; cut at `limit` characters)."""
    text: dict[int, str] = {}
    for node in postorder([expr]):
        if node.op is Op.CONST:
            s = repr(node.value) if isinstance(node.value, str) else str(node.value).lower()
        elif node.op is Op.VAR:
            s = node.value
        elif node.op is Op.NOT:
            s = "!" + text[node.args[0].uid]
        elif node.op is Op.NEG:
            s = "-" + text[node.args[0].uid]
        elif node.op is Op.ITE:
            c, t, e = (text[a.uid] for a in node.args)
            s = f"({c} ? {t} : {e})"
        else:
            s = "(" + _INFIX[node.op].join(text[a.uid] for a in node.args) + ")"
        text[node.uid] = s if len(s) <= limit else s[: limit - 3] + "..."
    return text[expr.uid]
