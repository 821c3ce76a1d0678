"""The generated successor function agrees with the reference evaluator.

Hypothesis draws small transition systems (Bool, Int and Enum state variables; inputs
whose guards read the state and earlier inputs; next-state functions, labels and a
conjunctive input constraint over everything) and, for every state, the successors of
`compile_system` must be exactly those obtained by enumerating every input valuation
with `btverify.ir.expr.evaluate`: inactive inputs at their first value, the constraint
true, each valuation once, with the input codes and the active inputs it reports; the
generator form (`lazy`) yields the same items.
"""

from __future__ import annotations

import itertools

from hypothesis import given, settings, strategies as st

from btverify.ir.codegen import compile_on_demand, compile_system, decode, encode, pack, width
from btverify.ir.expr import (
    BOOL, EnumSort, ExprManager, IntSort, evaluate, sort_size, substitute_all,
)
from btverify.ir.system import InputVar, StateVar, TransitionSystem, default_value

COLOUR = EnumSort("colour", ("red", "green", "blue"))
SMALL = IntSort(0, 3)
OFFSET = IntSort(-1, 1)
SORTS = (BOOL, SMALL, OFFSET, COLOUR)


def _expr(data, m, sort, names, depth):
    """A random expression of `sort` over the variables `names` (name -> sort)."""
    same = [n for n, s in names.items() if s == sort
            or (isinstance(s, IntSort) and isinstance(sort, IntSort))]
    leaf = depth <= 0 or data.draw(st.integers(0, 3)) == 0
    if leaf:
        if same and data.draw(st.booleans()):
            name = data.draw(st.sampled_from(same))
            var = m.var(name, names[name])
            if isinstance(sort, IntSort) and var.sort != sort:
                return m.ite(m.in_range(var, sort), var, m.const(sort.low))
            return var
        return m.const(data.draw(st.sampled_from(sort.values())), sort)
    sub = depth - 1
    if isinstance(sort, type(BOOL)):
        kind = data.draw(st.sampled_from(("not", "and", "or", "eq", "lt", "ite")))
        if kind == "not":
            return m.not_(_expr(data, m, BOOL, names, sub))
        if kind in ("and", "or"):
            parts = [_expr(data, m, BOOL, names, sub) for _ in range(data.draw(st.integers(2, 4)))]
            return m.and_(*parts) if kind == "and" else m.or_(*parts)
        if kind == "eq":
            other = data.draw(st.sampled_from(SORTS))
            return m.eq(_expr(data, m, other, names, sub), _expr(data, m, other, names, sub))
        if kind == "lt":
            return m.lt(_expr(data, m, SMALL, names, sub), _expr(data, m, SMALL, names, sub))
    elif isinstance(sort, IntSort) and data.draw(st.booleans()):
        a, b = _expr(data, m, SMALL, names, sub), _expr(data, m, OFFSET, names, sub)
        total = m.add(a, b) if data.draw(st.booleans()) else m.sub(a, b)
        return m.ite(m.in_range(total, sort), total, m.const(sort.high))
    return m.ite(_expr(data, m, BOOL, names, sub), _expr(data, m, sort, names, sub),
                 _expr(data, m, sort, names, sub))


@st.composite
def systems(draw):
    data = draw(st.data())
    m = ExprManager()
    state = {f"x{k}": draw(st.sampled_from(SORTS)) for k in range(draw(st.integers(1, 4)))}
    names = dict(state)
    inputs = []
    for k in range(draw(st.integers(0, 4))):
        sort = draw(st.sampled_from(SORTS))
        guard = _expr(data, m, BOOL, names, 2) if draw(st.booleans()) else m.TRUE
        inputs.append(InputVar(f"u{k}", sort, f"input {k}", guard))
        names[f"u{k}"] = sort
    nexts = {n: _expr(data, m, s, names, 3) for n, s in state.items()}
    constraint = m.and_(*(_expr(data, m, BOOL, names, 1)
                          for _ in range(draw(st.integers(0, 3)))))
    labels = [_expr(data, m, BOOL, state, 2) for _ in range(draw(st.integers(0, 2)))]
    init = {n: m.const(default_value(s), s) for n, s in state.items()}
    system = TransitionSystem(m, tuple(StateVar(n, s) for n, s in state.items()),
                              tuple(inputs), init, nexts, constraint)
    return system, labels


def _reference(system, labels, values):
    """Every successor of the state `values` by enumeration: (bytes, label bits,
    active input indices)."""
    out = []
    domains = [i.sort.values() for i in system.inputs]
    for choice in itertools.product(*domains):
        env = dict(values)
        active = []
        for k, (i, v) in enumerate(zip(system.inputs, choice)):
            if evaluate(i.guard, env):
                active.append(k)
            elif v != default_value(i.sort):
                break
            env[i.name] = v
        else:
            if not evaluate(system.input_constraint, env):
                continue
            new = {v.name: evaluate(system.next[v.name], env) for v in system.state_vars}
            bits = sum(1 << j for j, label in enumerate(labels) if evaluate(label, new))
            packed = bytes(encode(v.sort, new[v.name]) for v in system.state_vars)
            out.append((packed, bits, tuple(active)))
    return sorted(out)


@settings(max_examples=150, deadline=None)
@given(drawn=systems())
def test_successors_match_enumeration(drawn):
    system, labels = drawn
    compiled = compile_system(system, labels)
    lazy = compile_system(system, labels, lazy=True)
    sizes = [range(sort_size(v.sort)) for v in system.state_vars]
    for codes in itertools.product(*sizes):
        state = bytes(codes)
        values = {v.name: decode(v.sort, c) for v, c in zip(system.state_vars, codes)}
        expected = _reference(system, labels, values)
        got = compiled.successors(state, compiled.limits)
        assert sorted((t, bits, tuple(k for k, on in enumerate(active) if on))
                      for t, bits, _codes, active in got) == expected
        for t, _bits, codes, active in got:
            assert all(on or code == 0 for code, on in zip(codes, active))
        assert list(lazy.successors(state, lazy.limits)) == got


def test_deep_chains_compile_without_recursion():
    """A next-state function 10000 operators deep, each node used once (so inlined)."""
    m = ExprManager()
    x, y = m.var("x", BOOL), m.var("y", SMALL)
    u = m.var("u", BOOL)
    value = x
    for k in range(5000):
        value = m.or_(m.and_(value, m.eq(y, m.const(k % 4))), m.and_(u, m.eq(y, m.const(k % 3))))
    system = TransitionSystem(m, (StateVar("x", BOOL), StateVar("y", SMALL)),
                              (InputVar("u", BOOL, "u", m.TRUE),),
                              {"x": m.FALSE, "y": m.const(0, SMALL)}, {"x": value, "y": y},
                              m.TRUE)
    compiled = compile_system(system)
    for x0, y0 in itertools.product((False, True), range(4)):
        got = sorted((t, bits) for t, bits, _, _ in compiled.successors(bytes([x0, y0]),
                                                                         compiled.limits))
        expected = sorted((bytes([evaluate(value, {"x": x0, "y": y0, "u": b}), y0]), 0)
                          for b in (False, True))
        assert got == expected


def _witness_step(system, labels_before, values, codes):
    """The successor and label bits of one transition given the input codes (inputs
    whose guard is false at their first value), or None when the constraint fails."""
    env = dict(values)
    for i, code in zip(system.inputs, codes):
        env[i.name] = decode(i.sort, code) if evaluate(i.guard, env) else default_value(i.sort)
    if not evaluate(system.input_constraint, env):
        return None
    new = {v.name: evaluate(system.next[v.name], env) for v in system.state_vars}
    bits = sum(1 << j for j, label in enumerate(labels_before) if evaluate(label, env))
    return pack([v.sort for v in system.state_vars],
                [encode(v.sort, new[v.name]) for v in system.state_vars]), bits


@settings(max_examples=150, deadline=None)
@given(drawn=systems())
def test_on_demand_successors_are_the_distinct_successors(drawn):
    """Reading inputs on demand finds each distinct (successor, labels) once, with
    input codes that lead to it."""
    system, labels = drawn
    after = {v.name: system.next[v.name] for v in system.state_vars}
    before = substitute_all(labels, after)
    compiled = compile_on_demand(system, before)
    sizes = [range(sort_size(v.sort)) for v in system.state_vars]
    for codes in itertools.product(*sizes):
        state = bytes(codes)
        values = {v.name: decode(v.sort, c) for v, c in zip(system.state_vars, codes)}
        expected = sorted({(t, bits) for t, bits, _ in _reference(system, labels, values)})
        got = compiled.successors(state, compiled.limits)
        assert sorted((t, bits) for t, bits, _ in got) == expected
        for t, bits, witness in got:
            assert _witness_step(system, before, values, witness) == (t, bits)


def test_wide_variables_take_several_bytes():
    """A counter of 70,000 values takes three bytes of the state, little-endian."""
    m = ExprManager()
    wide = IntSort(-5, 69_994)
    x = m.var("x", wide)
    u = m.var("u", BOOL)
    step = m.ite(u, m.ite(m.lt(x, m.const(wide.high)), m.add(x, m.const(1)), x), x)
    system = TransitionSystem(m, (StateVar("x", wide), StateVar("b", BOOL)),
                              (InputVar("u", BOOL, "u", m.TRUE),),
                              {"x": m.const(-5, wide), "b": m.FALSE},
                              {"x": step, "b": m.lt(m.const(300), x)}, m.TRUE)
    assert width(wide) == 3
    for make in (compile_system, compile_on_demand):
        compiled = make(system)
        state = compiled.encode_state({"x": 1000, "b": False})
        assert len(state) == 4
        got = {compiled.decode_state(item[0])["x"]
               for item in compiled.successors(state, compiled.limits)}
        assert got == {1000, 1001}
        assert compiled.decode_state(compiled.initial_states()[0]) == {"x": -5, "b": False}


def test_unchanged_variables_are_copied_and_few_read_ones_indexed():
    """Of eight variables (two of them wide) only one is read and only one changes:
    the successor copies the others' bytes and reads the one by its offset."""
    m = ExprManager()
    wide = IntSort(0, 999)
    names = [f"v{k}" for k in range(8)]
    sorts = [wide if k in (2, 5) else SMALL for k in range(8)]
    variables = tuple(StateVar(n, s) for n, s in zip(names, sorts))
    v5 = m.var("v5", wide)
    nexts = {n: m.var(n, s) for n, s in zip(names, sorts)}
    nexts["v3"] = m.ite(m.lt(v5, m.const(500)), m.const(1, SMALL), m.const(2, SMALL))
    system = TransitionSystem(m, variables, (), {}, nexts, m.TRUE)
    compiled = compile_system(system)
    assert "= int.from_bytes(state[6:8]" in compiled.source and "state[0:4]" in compiled.source
    for v5_value, v3_after in ((499, 1), (500, 2), (999, 2)):
        values = {n: k % 4 for k, n in enumerate(names)}
        values.update(v2=777, v5=v5_value)
        state = compiled.encode_state(values)
        after = compiled.decode_state(compiled.successors(state, compiled.limits)[0][0])
        assert after == {**values, "v3": v3_after}
