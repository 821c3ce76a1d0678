"""Property atoms comparing two string entries of different domains: decided string by
string, the domains of compared entries widened so that `<other>` means the same thing,
and refused (at the formula's column) where two open domains make it undecidable."""

from __future__ import annotations

import dataclasses
import random

import pytest

from btverify.compiler import compile_tree
from btverify.document import Location
from btverify.errors import InputError
from btverify.executor import Blackboard, Executor
from btverify.expand import expand
from btverify.leafmodels import initial_world, model_leaves
from btverify.loader import load
from btverify.properties import ast, parse_formula
from btverify.compiler.atoms import AtomCompiler
from btverify.spec.model import EnumDomain, PropertySpec, Source
from test_ts_vs_executor import ConcreteSystem, run_case, values_of
from ts_strategies import document, environment

SPEC = Location("spec.toml", 7, 11)


def tree_of(tmp_path, main: str):
    path = tmp_path / "tree.xml"
    path.write_text(document(main))
    return expand(load(str(path)))


def env_with(formula: str, **domains):
    """The generated trees' environment with these blackboard domains and one property."""
    env = environment({})
    prop = PropertySpec("p", "", Source.formula(formula, SPEC), SPEC)
    return dataclasses.replace(env, blackboard_domains=dict(env.blackboard_domains, **domains),
                               properties={"p": prop})


def atom_of(comp, env):
    source = env.properties["p"].formula
    formula = parse_formula(source.text, source.location)
    atom = next(a for a in ast.walk(formula) if isinstance(a, ast.Atom))
    return AtomCompiler(comp, source)(atom)


def atom_after_one_tick(tree, env) -> set[bool]:
    comp = compile_tree(tree, env)
    atom = atom_of(comp, env)
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    return {values_of([atom], concrete.step(concrete.initial(), random.Random(seed))[0])
            [atom.uid] for seed in range(8)}


def executor_board_after_one_tick(tree, env) -> dict:
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    executor = Executor(tree, model_leaves(env, initial_world(env), None, ()), blackboard=board)
    record = executor.tick()
    assert record.error is None, record.error
    return record.blackboard


CLOSED_AB = EnumDomain(("a", "b"), open=False)


@pytest.mark.parametrize("written,equal", [("b", True), ("a", False), ("x", False)])
def test_entries_of_two_domains_are_equal_iff_the_same_string(tmp_path, written, equal):
    """s1 lists only 'a': widened with s0's 'b', its <other> ('x') is neither."""
    tree = tree_of(tmp_path, f'<Script code="s0 := \'b\'; s1 := \'{written}\'"/>')
    env = env_with("G (s0 == s1)", s0=CLOSED_AB, s1=EnumDomain(("a",)))
    board = executor_board_after_one_tick(tree, env)
    assert (board["s0"] == board["s1"]) is equal
    assert atom_after_one_tick(tree, env) == {equal}
    assert run_case(tree, env, [0, 1]) == "end"


def test_an_open_domain_compared_with_others_lists_their_strings(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s0 := \'b\'; s1 := \'c\'; mode := \'a\'"/>')
    env = env_with("G (s0 == s1 || s1 != mode)", s0=EnumDomain(("a",), open=False),
                   s1=EnumDomain(("b",)), mode=EnumDomain(("c",)))
    sorts = compile_tree(tree, env).context.state_vars
    # its own strings, then those the tree stores (b, c, a), then the compared ones'
    assert sorts["bb.s1"].sort.values_ == ("b", "c", "a", "<other>")
    assert sorts["bb.mode"].sort.values_ == ("c", "b", "a", "<other>")
    assert sorts["bb.s0"].sort.values_ == ("a",)


def test_a_name_the_other_domain_lists_is_a_string_not_an_entry(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s0 := \'a\'; s1 := \'a\'"/>')
    env = env_with("G (s0 == s1)", s0=EnumDomain(("s1",)), s1=EnumDomain(("z",)))
    sorts = compile_tree(tree, env).context.state_vars
    assert sorts["bb.s0"].sort.values_ == ("s1", "a", "<other>")
    assert sorts["bb.s1"].sort.values_ == ("z", "a", "<other>")


def test_two_open_domains_are_refused_at_the_comparison(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s0 := \'b\'; s1 := \'b\'"/>')
    env = env_with("G (s0 == s1)", s0=EnumDomain(("a",)), s1=EnumDomain(("b",)))
    comp = compile_tree(tree, env)
    with pytest.raises(InputError) as raised:
        atom_of(comp, env)
    error = raised.value
    assert "cannot compare s0 with s1 exactly" in error.message
    assert (error.location.line, error.location.column) == (7, 11 + len("G ("))
    assert 'values = ["a", "b"], open = false' in error.hint


def test_a_world_variable_against_an_entry_is_refused_where_undecided(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s0 := \'b\'"/>')
    env = env_with("G (world.screen == s0)", s0=EnumDomain(("a", "b"), open=False))
    world = dict(env.world, screen=dataclasses.replace(
        env.world["w"], name="screen", domain=EnumDomain(("a",)), initial="a"))
    env = dataclasses.replace(env, world=world)
    comp = compile_tree(tree, env)
    with pytest.raises(InputError, match="may be one the other domain lists") as raised:
        atom_of(comp, env)
    assert 'values = ["a", "b"]' in raised.value.hint
