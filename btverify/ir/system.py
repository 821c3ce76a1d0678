"""A finite transition system over `btverify.ir.expr` expressions.

One transition is one root tick. The state is a valuation of the state variables; a
transition reads the current state and a valuation of the input variables (the choices
the environment makes during the tick: sensor samples, leaf outcomes) and yields the next
state through one next-state expression per state variable.

Inputs are ordered. Each input has a `guard`, an expression over state variables and
*earlier* inputs saying when the input can matter. The producer of the system (the
compiler) guarantees that when the guard is false, the next state and the constraint do
not depend on the input; consumers then fix it to its sort's first value
(`default_value`) instead of enumerating it. This is what keeps the branching of a state
to the choices of the leaves actually ticked in it.

`input_constraint` (over state and inputs) restricts the valid input valuations; it must
hold for the default value of every input whose guard is false (the compiler writes each
conjunct as `guard -> ...`).

`init` maps a state variable to a constant expression; a variable absent from `init`
starts with any value of its sort.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from btverify.document import Location
from btverify.ir.expr import Expr, ExprManager, Op, Sort


@dataclass(frozen=True, slots=True)
class StateVar:
    """A state variable: `label` says in words what it stands for ("status of
    GoTo_1 (uid 7)"), `location` the XML or spec element it comes from, if any."""

    name: str
    sort: Sort
    label: str = ""
    location: Location | None = None


@dataclass(frozen=True, slots=True)
class InputVar:
    """A choice made during a tick; `guard` (see the module docstring) says when it can
    matter."""

    name: str
    sort: Sort
    label: str
    guard: Expr


def default_value(sort: Sort):
    """The value an input takes when its guard is false: the sort's first value."""
    return sort.values()[0]


@dataclass(frozen=True)
class TransitionSystem:
    """`state_vars` and `inputs` in a fixed order; `next` defines every state variable."""

    manager: ExprManager
    state_vars: tuple[StateVar, ...]
    inputs: tuple[InputVar, ...]
    init: Mapping[str, Expr]
    next: Mapping[str, Expr]
    input_constraint: Expr
    _by_name: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        for v in self.state_vars:
            self._by_name[v.name] = v
        for i in self.inputs:
            self._by_name[i.name] = i
        self.check()

    def check(self) -> None:
        """Raise ValueError when the system is ill-formed: a state variable without a
        next-state expression, an expression over unknown variables, an init that is not
        a constant of the variable's sort, a guard reading a later input."""
        names = {v.name for v in self.state_vars}
        if len(names) != len(self.state_vars):
            raise ValueError("duplicate state variable names")
        missing = names - set(self.next)
        if missing:
            raise ValueError(f"no next-state expression for {sorted(missing)}")
        extra = set(self.next) - names
        if extra:
            raise ValueError(f"next-state expressions for unknown variables {sorted(extra)}")
        inputs = [i.name for i in self.inputs]
        known = names | set(inputs)
        for v in self.state_vars:
            self.manager.var(v.name, v.sort)  # a sort clash raises TypeError
            init = self.init.get(v.name)
            if init is not None and (init.op is not Op.CONST
                                     or init.value not in v.sort.values()):
                raise ValueError(f"init of {v.name} is not a constant of {v.sort}: {init!r}")
        m = self.manager
        outside = ~m.mask(known)
        for e in list(self.next.values()) + [self.input_constraint]:
            if e.support & outside:
                unknown = sorted(x.value for x in m.variables_of(e.support & outside))
                raise ValueError(f"expression over unknown variables {unknown}")
        allowed = m.mask(names)
        for i in self.inputs:
            if i.guard.support & ~allowed:
                unknown = sorted(x.value for x in m.variables_of(i.guard.support & ~allowed))
                raise ValueError(f"guard of input {i.name} reads {unknown}, "
                                 "which are neither state variables nor earlier inputs")
            allowed |= m.mask([i.name])

    def var(self, name: str) -> Expr:
        """The expression of the state or input variable `name`."""
        decl = self._by_name[name]
        return self.manager.var(decl.name, decl.sort)

    def declaration(self, name: str) -> StateVar | InputVar:
        return self._by_name[name]

    def is_state_var(self, name: str) -> bool:
        return isinstance(self._by_name.get(name), StateVar)

