"""Whether two boolean expressions can never hold together, decided on the IR.

`never_both(a, b)` splits `a & b` on one variable at a time (Shannon expansion): each
value of the variable is substituted and the constructors simplify what is left, until
every branch is the constant false (then the two never hold together) or one is true.
The domains are finite, so the split is exact; it gives up (answers False, "not known
to be exclusive") after `budget` branches, which is always a safe answer for a caller
that keeps a nondeterministic choice when exclusivity is not established.
"""

from __future__ import annotations

from btverify.ir.expr import Expr, free_vars, substitute

DEFAULT_BUDGET = 4096


def never_both(a: Expr, b: Expr, budget: int = DEFAULT_BUDGET) -> bool:
    """True when no valuation of the variables makes both `a` and `b` true; False when
    one does, or when deciding it would take more than `budget` branches."""
    m = a.manager
    pending = [m.and_(a, b)]
    branches = 0
    while pending:
        e = pending.pop()
        if e.is_false:
            continue
        if e.is_true:
            return False
        branches += 1
        if branches > budget:
            return False
        var = min(free_vars(e), key=lambda v: v.uid)
        pending.extend(substitute(e, {var.value: m.const(value, var.sort)})
                       for value in var.sort.values())
    return True
