"""The executor's havoc control offers, for each position of its selection, only the
children it has not ticked yet in this tick, as the compiled system requires (each
child at most once). It offered every child at every position, so the campaign's
executor search (which tries every answer) ticked a child twice in one tick, a run the
compiled system rightly excludes, and reported a wrong HOLDS (campaign seed 500145:
an AsyncSequence under a `Mystery` node ticked twice)."""

from __future__ import annotations

from btverify.executor import Blackboard, Executor
from btverify.expand import expand
from btverify.leafmodels import initial_world, model_leaves
from btverify.loader import load
from btverify.spec.load import load as load_spec

TREE = """<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M">
    <Mystery name="m">
      <AlwaysSuccess name="a"/>
      <AlwaysSuccess name="b"/>
    </Mystery>
  </BehaviorTree>
  <TreeNodesModel><Control ID="Mystery"/></TreeNodesModel>
</root>"""


class LastChildOracle:
    """Answers every choice with the last value offered, and records the offers."""

    def __init__(self):
        self.offers: list[list[str]] = []

    def sensor(self, name):
        raise AssertionError(name)

    def outcome(self, instance, allowed):
        self.offers.append(list(allowed))
        return allowed[-1]

    def write(self, instance, port):
        raise AssertionError(port)


def test_a_havoc_control_offers_only_children_not_ticked_yet(tmp_path):
    (tmp_path / "t.xml").write_text(TREE)
    (tmp_path / "t.toml").write_text("")
    env = load_spec(str(tmp_path / "t.toml"))
    tree = expand(load(str(tmp_path / "t.xml")))
    oracle = LastChildOracle()
    executor = Executor(tree, model_leaves(env, initial_world(env), oracle, ("Mystery",)),
                        blackboard=Blackboard())
    executor.tick()
    selection = [offer for offer in oracle.offers if "none" in offer]
    assert [offer[1:] for offer in selection] == [["tick 0", "tick 1"],
                                                  ["tick 0"]]
