"""An instance hashes in constant time: dicts and caches keyed by instances stay linear
on deep trees, such as the 252-deep nest of Fallbacks of BehaVerify's
`bigger_fish_selector` benchmark."""

from btverify.expand import expand
from btverify.loader import load


class _Unhashable:
    def __hash__(self):
        raise AssertionError("an instance's hash walked into its children")


def test_hashing_an_instance_does_not_walk_its_subtree(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text('<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><AlwaysSuccess/>'
                    '</Sequence></BehaviorTree></root>')
    root = expand(load(str(path))).root
    poisoned = root.__class__(root.uid, root.path, root.node, root.kind, root.tree_id,
                              root.scope, (_Unhashable(),))
    assert hash(poisoned) == hash(root)


def test_instances_of_different_places_differ_and_equal_ones_are_equal(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text('<root BTCPP_format="4"><BehaviorTree ID="T"><Sequence><AlwaysSuccess/>'
                    '<AlwaysSuccess/></Sequence></BehaviorTree></root>')
    first, second = expand(load(str(path))), expand(load(str(path)))
    assert first.root == second.root and hash(first.root) == hash(second.root)
    one, other = first.root.children
    assert one != other and len({one, other, *second.root.children}) == 2
