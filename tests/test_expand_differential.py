"""Expansion against the real engine (behaviortreepy = BehaviorTree.CPP 4.8.2) on random trees.

Random documents of Sequence, ForceSuccess, SubTree (with and without `name`, and named
like their ID) and one custom leaf type `Act` (with no name, its ID as name, or shared
names). Every leaf succeeds, so one tick reaches all of them; each records the uid, full
path and name the engine gave it, and they must equal what `expand` computes.
"""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import behaviortreepy as bt

from btverify.expand import expand
from btverify.loader import load

NAMES = st.sampled_from([None, "a", "b", "Act", "Sequence", "S1", "S2"])


def element(depth: int, callable_trees: list[str]):
    leaf = NAMES.map(lambda name: ("Act", name, ()))
    options = [leaf]
    if callable_trees:
        options.append(st.tuples(st.just("SubTree"), st.sampled_from(callable_trees), NAMES))
    if depth > 0:
        inner = element(depth - 1, callable_trees)
        options.append(st.tuples(st.just("Sequence"), NAMES, st.lists(inner, min_size=1, max_size=3)))
        options.append(st.tuples(st.just("ForceSuccess"), NAMES, inner.map(lambda c: [c])))
    return st.one_of(options)


def xml_of(item) -> str:
    tag = item[0]
    if tag == "SubTree":
        name = f' name="{item[2]}"' if item[2] is not None else ""
        return f'<SubTree ID="{item[1]}"{name}/>'
    name = f' name="{item[1]}"' if item[1] is not None else ""
    if tag == "Act":
        return f"<Act{name}/>"
    return f"<{tag}{name}>" + "".join(xml_of(c) for c in item[2]) + f"</{tag}>"


@st.composite
def documents(draw):
    trees = []
    for index in (2, 1, 0):  # S2 may be called by S1 and M, S1 by M: never a cycle
        callable_trees = [f"S{j}" for j in range(index + 1, 3)]
        trees.append((f"S{index}" if index else "M", draw(element(3, callable_trees))))
    body = "".join(f'<BehaviorTree ID="{tree_id}">{xml_of(root)}</BehaviorTree>'
                   for tree_id, root in trees)
    return f'<root BTCPP_format="4" main_tree_to_execute="M">{body}</root>'


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(text=documents())
def test_leaf_uids_and_paths_match_the_engine(tmp_path, text):
    seen = []
    factory = bt.BehaviorTreeFactory()

    def act(node):
        seen.append((node.uid(), node.full_path(), node.name()))
        return bt.NodeStatus.SUCCESS

    factory.register_simple_action("Act", act)
    engine_tree = factory.create_tree_from_text(text)
    engine_tree.tick_exactly_once()

    path = tmp_path / "random.xml"
    path.write_text(text, encoding="utf-8")
    ours = expand(load(path))
    leaves = [(i.uid, i.path, i.name) for i in ours.nodes if i.id == "Act"]
    assert sorted(seen) == leaves
    assert len(ours.nodes) >= len(leaves)
