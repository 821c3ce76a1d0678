"""Strings over the abstract domains: `<other>` stands for every unlisted string, so
an equality it meets with an unlisted constant (or another `<other>`) is unknown to
the system, which must allow both answers; leaf models read their own ports
(`port.<name>`) as the executor's leaves do."""

from __future__ import annotations

import dataclasses
import random

import pytest

from btverify.compiler import compile_tree
from btverify.compiler.variables import NodeReturned
from btverify.errors import InputError
from btverify.executor import Blackboard, Executor
from btverify.expand import expand
from btverify.leafmodels import initial_world, model_leaves
from btverify.loader import load
from btverify.spec.model import EnumDomain, LeafModel, Outcome, Source
from test_ts_vs_executor import ConcreteSystem, run_case, values_of
from ts_strategies import DOMAINS, HERE, document, environment

CUSTOM = ("Check", "Act", "Job")


def with_url_port(xml: str) -> str:
    """`xml` with `Act` also declaring the input port `url`."""
    return xml.replace('<Action ID="Act"><output_port name="out"/></Action>',
                       '<Action ID="Act"><output_port name="out"/>'
                       '<input_port name="url"/></Action>')


def tree_of(tmp_path, main: str, *subtrees: str):
    path = tmp_path / "tree.xml"
    path.write_text(with_url_port(document(main, *subtrees)))
    return expand(load(str(path)))


def root_results(tree, env, seeds=range(12)) -> set[str]:
    """What the root returns in the first tick, over paths drawn with `seeds`."""
    comp = compile_tree(tree, env, [NodeReturned(tree.root.uid)])
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    return {concrete.step(concrete.initial(), random.Random(seed))[0]
            [f"obs.returned.{tree.root.uid}"] for seed in seeds}


def narrow_strings(env):
    """`env` with s0 listing only 'a' and 'b'."""
    domains = dict(env.blackboard_domains, s0=EnumDomain(("a", "b")))
    return dataclasses.replace(env, blackboard_domains=domains)


OUTSIDE_WRITER = LeafModel("Job", "sync_action", HERE, outcomes=(Outcome("SUCCESS"),),
                           writes={"out": None})
"""`Job` writes any string of its entry's domain into `out`: a string from outside the
tree, which `<other>` stands for when the domain does not list it."""


def from_outside(env):
    """`env` where `Job` is `OUTSIDE_WRITER`."""
    return dataclasses.replace(env, leaves={**env.leaves, "Job": OUTSIDE_WRITER})


def test_other_compared_with_an_unlisted_constant_may_be_equal(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Job out="{s0}"/>
      <ScriptCondition code="s0 == 'c'"/>
    </Sequence>""")
    env = from_outside(narrow_strings(environment({})))
    assert root_results(tree, env, seeds=range(40)) == {"SUCCESS", "FAILURE"}


def test_switch_on_other_may_take_an_unlisted_case(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Job out="{s0}"/>
      <Switch2 variable="{s0}" case_1="c" case_2="a">
        <AlwaysSuccess/><AlwaysFailure/><AlwaysFailure/>
      </Switch2>
    </Sequence>""")
    env = from_outside(narrow_strings(environment({})))
    assert root_results(tree, env, seeds=range(40)) == {"SUCCESS", "FAILURE"}


UNLISTED = "s0 != 'a' &amp;&amp; s0 != 'b' &amp;&amp; s1 != 'a' &amp;&amp; s1 != 'b'"


@pytest.mark.parametrize("relation", ["==", "!="])
def test_two_others_may_be_the_same_string_or_different_ones(tmp_path, relation):
    tree = tree_of(tmp_path, f"""
    <Sequence>
      <Job out="{{s0}}"/>
      <Job out="{{s1}}"/>
      <ScriptCondition code="{UNLISTED} &amp;&amp; s0 {relation} s1"/>
    </Sequence>""")
    env = with_domains(from_outside(environment({})), s0=EnumDomain(("a", "b")),
                       s1=EnumDomain(("a", "b")))
    assert "SUCCESS" in root_results(tree, env, seeds=range(200))


def test_a_string_the_tree_stores_is_that_string(tmp_path):
    """A literal the tree writes is listed in every open domain
    (`btverify.compiler.stored_strings`): read back, it is compared as itself, not as
    any unlisted string, in a script and in a Switch alike."""
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'c'"/>
      <ScriptCondition code="s0 == 'c'"/>
      <Switch2 variable="{s0}" case_1="1" case_2="c">
        <AlwaysFailure/><AlwaysSuccess/><AlwaysFailure/>
      </Switch2>
    </Sequence>""")
    assert root_results(tree, narrow_strings(environment({}))) == {"SUCCESS"}


def test_a_listed_string_is_compared_exactly(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'd'"/>
      <ScriptCondition code="s0 == 'a' || s0 == 'b'"/>
    </Sequence>""")
    assert root_results(tree, environment({})) == {"FAILURE"}


def show_model(effect: str) -> LeafModel:
    return LeafModel("Act", "sync_action", HERE, outcomes=(Outcome("SUCCESS"),),
                     effects={"on_success": Source.script(effect, HERE)})


def world_after_one_tick(tree, env, seeds=range(6)) -> set:
    comp = compile_tree(tree, env)
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    return {concrete.step(concrete.initial(), random.Random(seed))[0]["world.screen"]
            for seed in seeds}


def screens(env):
    world = dict(env.world, screen=dataclasses.replace(
        env.world["w"], name="screen", domain=EnumDomain(("home", "menu")), initial="home"))
    return dataclasses.replace(env, world=world)


def test_a_leaf_model_reads_a_literal_port(tmp_path):
    tree = tree_of(tmp_path, '<Act url="menu"/>')
    env = screens(environment({"Act": show_model("world.screen = port.url")}))
    assert world_after_one_tick(tree, env) == {"menu"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_leaf_model_reads_a_port_through_the_blackboard(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'b'"/>
      <Act url="{s0}"/>
      <ScriptCondition code="s0 == 'b'"/>
    </Sequence>""")
    model = LeafModel("Act", "sync_action", HERE,
                      outcomes=(Outcome("SUCCESS", Source.expression("port.url == 'b'", HERE)),
                                Outcome("FAILURE", Source.expression("port.url != 'b'", HERE))))
    env = environment({"Act": model})
    assert root_results(tree, env) == {"SUCCESS"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_port_read_through_a_subtree_follows_the_remapping(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s1 := 'menu'"/>
      <SubTree ID="Sub0" page="{s1}"/>
    </Sequence>""", '<Act url="{page}"/>')
    domains = dict(DOMAINS, s1=EnumDomain(("home", "menu")))
    env = screens(dataclasses.replace(environment({"Act": show_model("world.screen = port.url")}),
                                      blackboard_domains=domains))
    assert world_after_one_tick(tree, env) == {"menu"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_concatenation_of_known_strings_is_known(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'a'; s1 := 'b'"/>
      <ScriptCondition code="s0 .. s1 == 'ab' &amp;&amp; s0 .. 'c' != 'ab'"/>
    </Sequence>""")
    env = environment({})
    assert root_results(tree, env) == {"SUCCESS"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_concatenation_with_other_is_not_decided(tmp_path):
    """s0 lists 'a', 'b' and 'c': `<other>` .. 'b' is never 'ab', but the system does
    not decide concatenations with `<other>`: it may say so."""
    tree = tree_of(tmp_path, """
    <Sequence>
      <Job out="{s0}"/>
      <ScriptCondition code="s0 != 'a' &amp;&amp; s0 .. 'b' == 'ab'"/>
    </Sequence>""")
    env = from_outside(environment({}))
    assert root_results(tree, env, seeds=range(60)) == {"SUCCESS", "FAILURE"}


def test_a_concatenation_is_stored_as_its_domain_value(tmp_path):
    tree = tree_of(tmp_path, '<Act/>')
    env = screens(environment({"Act": show_model("world.screen = 'me' .. 'nu'")}))
    assert world_after_one_tick(tree, env) == {"menu"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_string_built_from_other_may_be_stored_as_any_value(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Job out="{s0}"/>
      <ScriptCondition code="s0 != 'a' &amp;&amp; s0 != 'b' &amp;&amp; s0 != 'c'"/>
      <Act/>
    </Sequence>""")
    env = screens(from_outside(environment({"Act": show_model("world.screen = s0 .. 'nu'")})))
    assert world_after_one_tick(tree, env, seeds=range(60)) == {"home", "menu", "<other>"}


def test_a_choice_between_two_strings(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s1 := (i0 &gt; 0) ? 'a' : 'b'; s0 := i0 == 0 ? 'x' : 'c'"/>
      <ScriptCondition code="s1 == 'b' &amp;&amp; s0 != 'c'"/>
    </Sequence>""")
    env = environment({})
    assert root_results(tree, env) == {"SUCCESS"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_a_concatenation_of_a_number_is_an_input_error(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s0 := i0 .. \'a\'"/>')
    with pytest.raises(InputError, match="concatenates strings only"):
        compile_tree(tree, environment({}))


# ---- values of one string domain in another

def with_domains(env, **domains):
    """`env` with these blackboard domains replaced."""
    return dataclasses.replace(env, blackboard_domains=dict(env.blackboard_domains, **domains))


def executor_root_result(tree, env) -> str:
    """What the executor's root returns in the first tick (no custom leaves)."""
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    world = initial_world(env)
    executor = Executor(tree, model_leaves(env, world, None, ()), blackboard=board)
    record = executor.tick()
    assert record.error is None, record.error
    return record.root.name


def range_errors(tree, env) -> list[str]:
    return [site.message for site in compile_tree(tree, env).error_sites
            if site.kind == "range"]


COPY_B = """
    <Sequence>
      <Script code="s0 := 'b'"/>
      <Script code="s1 := s0"/>
      <ScriptCondition code="s1 == 'b'"/>
    </Sequence>"""

COPY_OUTSIDE = """
    <Sequence>
      <Job out="{s0}"/>
      <ScriptCondition code="s0 != 'a'"/>
      <Script code="s1 := s0"/>
      <ScriptCondition code="s1 == 'b'"/>
    </Sequence>"""
"""s0 gets a string from outside the tree; where it is not 'a', it is copied into s1."""


def test_other_of_a_narrower_domain_may_be_a_string_the_wider_one_lists(tmp_path):
    """s0 lists only 'a': its <other> may be 'b', which s1 lists."""
    tree = tree_of(tmp_path, COPY_OUTSIDE)
    env = with_domains(from_outside(environment({})), s0=EnumDomain(("a",)),
                       s1=EnumDomain(("a", "b")))
    assert root_results(tree, env, seeds=range(40)) == {"SUCCESS", "FAILURE"}


def test_other_of_a_narrower_domain_is_never_a_string_it_lists(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'b'"/>
      <Script code="s1 := s0"/>
      <ScriptCondition code="s1 != 'a'"/>
    </Sequence>""")
    env = with_domains(environment({}), s0=EnumDomain(("a",)), s1=EnumDomain(("a", "b")))
    assert executor_root_result(tree, env) == "SUCCESS"
    assert root_results(tree, env) == {"SUCCESS"}


def test_comparing_entries_of_two_domains_is_exact_where_both_list_the_string(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'a'; s1 := 'b'"/>
      <ScriptCondition code="s0 != s1"/>
    </Sequence>""")
    env = with_domains(environment({}), s0=EnumDomain(("a",)), s1=EnumDomain(("a", "b")))
    assert executor_root_result(tree, env) == "SUCCESS"
    assert root_results(tree, env) == {"SUCCESS"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_other_compared_with_a_string_the_other_domain_lists_is_not_decided(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Job out="{s0}"/>
      <ScriptCondition code="s0 != 'a'"/>
      <Script code="s1 := 'b'"/>
      <ScriptCondition code="s0 == s1"/>
    </Sequence>""")
    env = with_domains(from_outside(environment({})), s0=EnumDomain(("a",)),
                       s1=EnumDomain(("a", "b")))
    assert root_results(tree, env, seeds=range(40)) == {"SUCCESS", "FAILURE"}


def test_a_listed_string_missing_from_a_closed_domain_leaves_it(tmp_path):
    """s0 lists 'b', the closed s1 does not: the copy is reported, s1 stays unchanged."""
    tree = tree_of(tmp_path, COPY_B)
    env = with_domains(environment({}), s0=EnumDomain(("a", "b")),
                       s1=EnumDomain(("a",), open=False))
    assert any("closed domain" in message for message in range_errors(tree, env))
    assert run_case(tree, env, [0], CUSTOM) == "range"


def test_other_into_a_closed_domain_may_leave_it(tmp_path):
    tree = tree_of(tmp_path, COPY_OUTSIDE)
    env = with_domains(from_outside(environment({})), s0=EnumDomain(("a",)),
                       s1=EnumDomain(("a", "b"), open=False))
    assert range_errors(tree, env)
    comp = compile_tree(tree, env, [NodeReturned(tree.root.uid)])
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    site = next(e for e in comp.error_sites if e.kind == "range")
    outcomes = set()
    for seed in range(60):
        state, inputs, _ = concrete.step(concrete.initial(), random.Random(seed))
        left = values_of([site.condition], {**concrete.initial(), **inputs})[site.condition.uid]
        outcomes.add("range" if left else state[f"obs.returned.{tree.root.uid}"])
    assert outcomes == {"range", "SUCCESS", "FAILURE"}


# ---- closed string domains

def test_a_closed_domain_compiles_and_holds_its_listed_strings(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <Script code="s0 := 'b'"/>
      <Script code="s1 := s0"/>
      <ScriptCondition code="s1 == 'b'"/>
    </Sequence>""")
    closed = EnumDomain(("a", "b", "c"), open=False)
    env = with_domains(environment({}), s0=closed, s1=closed)
    assert range_errors(tree, env) == []
    assert root_results(tree, env) == {"SUCCESS"}
    assert run_case(tree, env, [0, 1], CUSTOM) == "end"


def test_storing_an_unlisted_string_in_a_closed_domain_is_a_range_error(tmp_path):
    tree = tree_of(tmp_path, '<Script code="s1 := \'zzz\'"/>')
    env = with_domains(environment({}), s1=EnumDomain(("a", "b"), open=False))
    assert range_errors(tree, env) == \
        ["bb.s1 would hold a string its closed domain does not list (a, b)"]
    assert run_case(tree, env, [0], CUSTOM) == "range"
