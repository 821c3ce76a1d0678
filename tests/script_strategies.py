"""Hypothesis strategies for script syntax trees (shared by the script tests).

Generated trees are those the parser can produce: numeric literals are non-negative
(a minus sign is a `Unary`), strings are ASCII and never hold both quote characters.
"""

from __future__ import annotations

from hypothesis import strategies as st

from btverify.script import ast

KEYS = ("a", "f", "s", "b", "n", "m")
"""Blackboard keys the generated scripts use (see `test_script_btcpp.INITIAL`)."""

literals = st.one_of(
    st.integers(min_value=0, max_value=12).map(ast.Literal),
    st.sampled_from([0.0, 0.5, 1.0, 1.5, 2.5, 100.25]).map(ast.Literal),
    st.sampled_from(["", "a", "xy", "42", "1.5", "true", "it's", " 7"]).map(ast.Literal),
    st.booleans().map(ast.Literal),
)
names = st.one_of(st.sampled_from(KEYS).map(ast.Name),
                  st.sampled_from(KEYS[:2]).map(lambda key: ast.Name(key, True)))
atoms = st.one_of(literals, names)


def _extend(children):
    unary = st.builds(ast.Unary, st.sampled_from(ast.UNARY_OPERATORS), children)
    binary = st.builds(ast.Binary, st.sampled_from(ast.BINARY_OPERATORS), children, children)
    comparison = st.integers(min_value=1, max_value=3).flatmap(
        lambda count: st.builds(
            ast.Comparison,
            st.tuples(*[st.sampled_from(ast.COMPARISON_OPERATORS)] * count),
            st.tuples(*[children] * (count + 1))))
    ternary = st.builds(ast.Ternary, children, children, children)
    return st.one_of(unary, binary, comparison, ternary)


expressions = st.recursive(atoms, _extend, max_leaves=6)
"""Expressions without assignments."""

assignments = st.builds(ast.Assign, names, st.sampled_from(ast.ASSIGNMENT_OPERATORS),
                        expressions)
statements = st.one_of(assignments, expressions)
programs = st.lists(statements, min_size=1, max_size=4).map(
    lambda items: ast.Program(tuple(items)))
