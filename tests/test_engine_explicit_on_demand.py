"""Inputs read on demand: on queries whose always-active inputs are many, the explicit
engine enumerates only the inputs a state's evaluation reads. It must find the same
states, verdicts and shortest counterexamples as the enumeration of every input."""

from __future__ import annotations

import pytest

from benchmarks import gated
from btverify.compiler import compile_tree
from btverify.engines import Limits, Verdict, check
from btverify.engines import explicit
from btverify.expand import expand
from btverify.loader import load
from btverify.spec.load import load as load_spec


def _queries(tmp_path, n, k):
    tree, spec = gated.write(tmp_path, n, k)
    comp = compile_tree(expand(load(str(tree))), load_spec(str(spec)))
    return gated.queries(comp, n, k)


@pytest.mark.parametrize("name, verdict", [("gated", Verdict.HOLDS),
                                           ("deep", Verdict.VIOLATED)])
def test_reading_inputs_on_demand_finds_what_enumeration_finds(tmp_path, monkeypatch,
                                                               name, verdict):
    query = _queries(tmp_path, 3, 7)[name]
    on_demand = check(query, Limits(timeout_s=120), engine="explicit")
    monkeypatch.setattr(explicit, "_ON_DEMAND_FROM", 1 << 30)
    enumerated = check(query, Limits(timeout_s=120), engine="explicit")
    assert on_demand.verdict is enumerated.verdict is verdict
    assert on_demand.statistics["states"] == enumerated.statistics["states"]
    assert on_demand.statistics["depth"] == enumerated.statistics["depth"]
    assert len(on_demand.trace) == len(enumerated.trace)


def test_sensors_no_state_reads_are_not_enumerated(tmp_path):
    """K = 24 sensors (2^24 samples per tick) decided in a few seconds."""
    result = check(_queries(tmp_path, 8, 24)["gated"], Limits(timeout_s=60),
                   engine="explicit")
    assert result.verdict is Verdict.HOLDS
