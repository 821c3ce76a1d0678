"""Which instances may return SKIPPED (`compiler.skipping.skippable`), the static
over-approximation that decides whether a Sequence keeps "all children skipped"."""

from btverify.compiler.skipping import skippable
from btverify.expand import expand
from btverify.loader import load


def _skippable(tmp_path, body: str) -> set[str]:
    path = tmp_path / "t.xml"
    path.write_text(f'<root BTCPP_format="4"><BehaviorTree ID="T">{body}</BehaviorTree>'
                    '<TreeNodesModel><Control ID="Mystery"/><Action ID="Act"/>'
                    '</TreeNodesModel></root>')
    tree = expand(load(str(path)))
    return {tree.by_uid(uid).name for uid in skippable(tree)}


def test_a_havoc_control_may_skip_whatever_its_children_do(tmp_path):
    """A control the registry does not know returns any status, SKIPPED included: the
    Sequence above it must count skipped children (BT.CPP then returns SKIPPED and
    stays RUNNING, where a Sequence that did not count would return SUCCESS)."""
    assert _skippable(tmp_path, '<Sequence name="s"><Mystery name="m"><Act name="a"/>'
                                '</Mystery></Sequence>') == {"s", "m"}


def test_plain_leaves_and_the_controls_over_them_never_skip(tmp_path):
    assert _skippable(tmp_path, '<Sequence name="s"><Act name="a"/><AlwaysSuccess name="b"/>'
                                '</Sequence>') == set()


def test_a_skip_condition_skips_and_a_decorator_that_absorbs_stops_it(tmp_path):
    assert _skippable(tmp_path, '<Sequence name="s"><KeepRunningUntilFailure name="k">'
                                '<Act name="a" _skipIf="true"/></KeepRunningUntilFailure>'
                                '</Sequence>') == {"a"}


def test_a_subtree_skips_only_when_its_tree_may(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text('<root BTCPP_format="4" main_tree_to_execute="T">'
                    '<BehaviorTree ID="T"><Sequence name="s"><SubTree ID="U" name="u"/>'
                    '<SubTree ID="V" name="v"/></Sequence></BehaviorTree>'
                    '<BehaviorTree ID="U"><Act name="a"/></BehaviorTree>'
                    '<BehaviorTree ID="V"><Act name="b" _skipIf="true"/></BehaviorTree>'
                    '<TreeNodesModel><Action ID="Act"/></TreeNodesModel></root>')
    tree = expand(load(str(path)))
    assert {tree.by_uid(uid).name for uid in skippable(tree)} == {"s", "v", "b"}
