"""Check-level differential test: btverify's verdicts against exhaustive runs.

Each case (`tests/campaign/trees.py`) is a random tree over every builtin node, custom
leaves with free or guarded outcomes, a custom leaf without a model, pre/post
conditions and a SubTree with remapping, with eight random properties (safety over
statuses, events and entries with past operators; a response, recurrence or
eventuality under fairness assumptions). `btverify.check.verify` decides them, and
`tests/campaign/differential.py` judges every verdict: a HOLDS of a safety property
must survive the bounded exhaustive search on the reference executor (every leaf
outcome and sensor value, 6 ticks), whose runs must show the same on the real engine
where the tree can run there; a VIOLATED trace must replay on the executor, falsify the
formula by our own evaluation, and replay on the real engine. The suite runs a fixed set
of seeds (the same every run) and every regression case kept under
`tests/campaign/regressions/`; `python -m tests.campaign` runs thousands more.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from campaign.differential import check_case
from campaign.explore import explore
from campaign.formulas import Formula, Observation, PastMonitor, holds_on_lasso
from campaign.trees import case_from_json, random_case

SUITE_SEEDS = range(80)
REGRESSIONS = sorted((Path(__file__).parent / "campaign" / "regressions").glob("*.json"))


@pytest.mark.parametrize("seed", SUITE_SEEDS)
def test_verdicts_agree_with_exhaustive_runs(seed, tmp_path):
    outcome = check_case(random_case(seed), str(tmp_path))
    assert outcome.findings == []


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.stem for p in REGRESSIONS])
def test_kept_campaign_cases_agree(path, tmp_path):
    outcome = check_case(case_from_json(json.loads(path.read_text())), str(tmp_path))
    assert outcome.findings == []


def test_the_suite_sample_has_both_verdicts_and_runs_on_the_real_engine(tmp_path):
    """The sample judges verdicts of both kinds; btverify refuses few of its cases (the
    generator draws what BT.CPP accepts, and a refusal is counted, not judged)."""
    outcomes = [check_case(random_case(seed), str(tmp_path)) for seed in range(12)]
    verdicts = [v for outcome in outcomes for v in outcome.verdicts.values()]
    assert verdicts.count("HOLDS") >= 5 and verdicts.count("VIOLATED") >= 5
    assert sum(outcome.engine_runs for outcome in outcomes) >= 10
    assert all(outcome.searched_depth >= 6 for outcome in outcomes
               if outcome.refused is None)
    assert sum(outcome.refused is not None for outcome in outcomes) <= 2


def _obs(**flags) -> Observation:
    return Observation(status={"a": flags.get("status", "IDLE")},
                       ticked=frozenset({"a"} if flags.get("ticked") else ()),
                       started=frozenset(), halted=frozenset(), returned={},
                       entries={}, world={})


def test_the_past_monitor_follows_the_table_of_the_property_language():
    ticked = Formula("ticked", ("a",))
    run = [_obs(ticked=True), _obs(), _obs(), _obs(ticked=True)]

    def values(formula):
        monitor, state, out = PastMonitor(formula), None, []
        for obs in run:
            state, value = monitor.step(state, obs)
            out.append(value)
        return out
    assert values(Formula("Y", (ticked,))) == [False, True, False, False]
    assert values(Formula("O", (ticked,))) == [True, True, True, True]
    assert values(Formula("H", (ticked,))) == [True, False, False, False]
    assert values(Formula("S", (Formula("!", (ticked,)), ticked))) == [True, True, True, True]
    assert values(Formula("S", (ticked, Formula("!", (ticked,))))) == \
        [False, True, True, True]


def test_lasso_values_follow_the_loop_forever():
    ticked = Formula("ticked", ("a",))
    idle, busy = _obs(), _obs(ticked=True)
    eventually = Formula("G", (Formula("F", (ticked,)),))
    assert holds_on_lasso(eventually, [busy], [idle]) is False
    assert holds_on_lasso(eventually, [idle], [idle, busy]) is True
    assert holds_on_lasso(Formula("F", (ticked,)), [busy], [idle]) is True
    once_then_never = Formula("G", (Formula("->", (Formula("Y", (ticked,)),
                                                   Formula("!", (ticked,)))),))
    assert holds_on_lasso(once_then_never, [busy], [idle]) is True
    assert holds_on_lasso(once_then_never, [], [busy]) is False
    response = Formula("G", (Formula("->", (Formula("O", (ticked,)),
                                            Formula("F", (Formula("!", (ticked,)),)))),))
    assert holds_on_lasso(response, [idle, busy], [busy]) is False
    assert holds_on_lasso(response, [busy], [busy, idle]) is True


def test_the_executor_search_finds_a_violation_a_few_ticks_deep(tmp_path):
    """A sequence of two free conditions: both succeed in some tick, so
    `G !(returned(c2, SUCCESS))` is falsified, first at tick 1; `G !running(s)` never is."""
    from btverify.expand import expand
    from btverify.loader import load
    from btverify.spec.load import load as load_spec
    (tmp_path / "t.xml").write_text(
        '<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M">'
        '<Sequence name="s"><Check name="c1"/><Check name="c2"/></Sequence>'
        '</BehaviorTree></root>')
    (tmp_path / "t.toml").write_text(
        '[leaves.Check]\nkind = "condition"\noutcomes = ["SUCCESS", "FAILURE"]\n')
    tree = expand(load(str(tmp_path / "t.xml")))
    env = load_spec(str(tmp_path / "t.toml"))
    succeeded = PastMonitor(Formula("!", (Formula("returned", ("c2", "SUCCESS")),)))
    never_running = PastMonitor(Formula("!", (Formula("running", ("s",)),)))
    search = explore(tree, env, [succeeded, never_running], 6)
    assert len(search.violations[0]) == 1
    assert [step.choices for step in search.violations[0]] == [[0, 0]]
    assert 1 not in search.violations
    assert search.depth == 6 and not search.truncated
