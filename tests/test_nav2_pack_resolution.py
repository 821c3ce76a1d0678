"""What declares a Nav2 node: the pack, for expansion, lint and the compiler alike,
unless the file's TreeNodesModel declares that ID with another kind."""

import textwrap

from btverify import nodes
from btverify.compiler import compile_tree
from btverify.document import NodeKind
from btverify.expand import expand
from btverify.lint import lint
from btverify.loader import load
from btverify.spec.model import Environment

EMPTY = Environment(path="s.toml", tree=None, main_tree=None, tick_period_ms=100,
                    blackboard={}, blackboard_domains={}, sensors={}, world={}, leaves={},
                    assumptions={}, properties={})


def document(tmp_path, body: str, models: str = "", version: int = 4):
    path = tmp_path / "tree.xml"
    path.write_text(f'<root BTCPP_format="{version}" main_tree_to_execute="Main">'
                    f'<BehaviorTree ID="Main">{textwrap.dedent(body)}</BehaviorTree>'
                    f'{models}</root>')
    return load(path)


def test_pack_nodes_need_no_palette(tmp_path):
    doc = document(tmp_path, '<RecoveryNode><PipelineSequence><AlwaysSuccess/>'
                             '</PipelineSequence><RateController hz="2"><AlwaysFailure/>'
                             '</RateController></RecoveryNode>')
    kinds = [i.kind for i in expand(doc).nodes]
    assert kinds[:3] == [NodeKind.CONTROL, NodeKind.CONTROL, NodeKind.ACTION]
    assert kinds[3] is NodeKind.DECORATOR
    assert not [f for f in lint(doc) if f.rule == "unknown-node"]
    compile_tree(expand(doc), EMPTY)


def test_lint_checks_a_pack_nodes_children_and_ports(tmp_path):
    doc = document(tmp_path, '<RecoveryNode retries="2"><AlwaysSuccess/><AlwaysSuccess/>'
                             '<AlwaysSuccess/></RecoveryNode>')
    rules = {f.rule for f in lint(doc)}
    assert {"child-count", "unknown-port"} <= rules


def test_a_palette_declaring_another_kind_is_the_teams_own_node(tmp_path):
    models = '<TreeNodesModel><Action ID="RoundRobin"/></TreeNodesModel>'
    doc = document(tmp_path, '<Sequence><RoundRobin/></Sequence>', models)
    assert expand(doc).nodes[1].kind is NodeKind.ACTION


def test_a_humble_file_gets_humble_round_robin(tmp_path):
    doc = document(tmp_path, '<RoundRobin><AlwaysSuccess/></RoundRobin>', version=3)
    node_type = nodes.resolve("RoundRobin", doc.format_version, doc.models)
    assert node_type.pack == "nav2_humble" and node_type.executor.attribute == "RoundRobinHumble"
    assert nodes.resolve("NonblockingSequence", 3) is None
