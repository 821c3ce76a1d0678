"""Instances that are never RUNNING are *calm* (`compile_tree`): their status in a state
that says RUNNING is read as IDLE, so the halts a completing parent asks of them fold
away. The set is shown, not assumed: a node that can be RUNNING is never calm, and
what the tree does from its reachable states is unchanged (the differential tests
against the executor run on the calm compilation)."""

from pathlib import Path

from btverify.compiler import compile_tree
from btverify.compiler.context import STATUS
from btverify.compiler.variables import NodeStatus
from btverify.engines import Limits, SafetyQuery, Verdict, check
from btverify.expand import expand
from btverify.loader import load
from btverify.spec.load import load as load_spec

SPEC = """tick_period_ms = 100
[leaves.Walk]
kind = "async_action"
running = [1, 3]
"""


def _compiled(tmp_path: Path, body: str):
    tree = tmp_path / "t.xml"
    tree.write_text(f'<root BTCPP_format="4"><BehaviorTree ID="T">{body}</BehaviorTree>'
                    '<TreeNodesModel><Condition ID="Near"/><Condition ID="Far"/>'
                    '<Action ID="Walk"/></TreeNodesModel></root>')
    spec = tmp_path / "t.toml"
    spec.write_text(SPEC)
    return compile_tree(expand(load(str(tree))), load_spec(str(spec)))


def _calm(comp) -> set[str]:
    return {comp.tree.by_uid(uid).name for uid in comp.context.calm}


def test_conditions_and_the_controls_over_them_alone_are_calm(tmp_path):
    comp = _compiled(tmp_path, '<Sequence name="root"><Fallback name="check"><Near name="n"/>'
                               '<Far name="f"/></Fallback><Walk name="w"/></Sequence>')
    assert _calm(comp) == {"check", "n", "f"}


def test_a_control_over_an_action_that_runs_is_not_calm(tmp_path):
    comp = _compiled(tmp_path, '<Fallback name="root"><Near name="n"/><Sequence name="go">'
                               '<Far name="f"/><Walk name="w"/></Sequence></Fallback>')
    assert _calm(comp) == {"n", "f"}


def test_a_calm_node_is_never_running_in_a_reachable_state(tmp_path):
    """What calm claims, checked by the explicit engine on the compiled system."""
    comp = _compiled(tmp_path, '<Sequence name="root"><Fallback name="check"><Near name="n"/>'
                               '<Far name="f"/></Fallback><Walk name="w"/></Sequence>')
    m = comp.manager
    running = m.const("RUNNING", STATUS)
    for uid in comp.context.calm:
        bad = m.eq(m.var(NodeStatus(uid).name, STATUS), running)
        result = check(SafetyQuery(comp.system, bad), Limits(timeout_s=60), engine="explicit")
        assert result.verdict is Verdict.HOLDS


def test_a_deep_nest_of_fallbacks_over_conditions_halts_nothing(tmp_path):
    """Every Fallback of a 60-deep nest over conditions is calm: no node of it is ever
    halted, so no halt event expression survives compilation."""
    body = ""
    for depth in range(60):
        body += f'<Fallback name="f{depth}"><Near name="a{depth}"/><Far name="b{depth}"/>'
    body += '<Near name="last"/>' + "</Fallback>" * 60
    comp = _compiled(tmp_path, body)
    assert _calm(comp) == {inst.name for inst in comp.tree.nodes}
    assert all(events.halted.is_false for events in comp.context.events.values())
