"""A spec's formulas, leaf expressions and scripts are parsed once per run.

The spec loader parses every user text into the `Source`'s parse tree; the property
planner, the compiler (leaf models, sensor constraints, compared entries) and the replay
of counterexamples on the executor (leaf models evaluated on every tick) read that tree.
Every parser of the script and property languages starts from `TokenStream.of`, so
counting its calls per (text, location) counts the parses of each source.
"""

from __future__ import annotations

import collections
import pathlib

import pytest

from btverify.check import Options, verify
from btverify.engines import Verdict
from btverify.script import parser
from btverify.spec.load import load
from btverify.spec.model import Environment, Source

ROOT = pathlib.Path(__file__).resolve().parent.parent
SPEC = ROOT / "properties" / "look_for_user.toml"


def spec_sources(env: Environment) -> list[Source]:
    """Every user text of `env` that a run may parse."""
    sources = [p.formula for p in env.properties.values()]
    sources += [a.formula for a in env.assumptions.values()]
    sources += [s.constraint for s in env.sensors.values() if s.constraint is not None]
    for leaf in env.leaves.values():
        sources += [o.when for o in leaf.outcomes if o.when is not None]
        sources += [w for w in leaf.writes.values() if w is not None]
        sources += list(leaf.effects.values())
    return sources


@pytest.fixture
def parses(monkeypatch) -> collections.Counter:
    """Counts the texts tokenized for parsing, by (text, location)."""
    counted: collections.Counter = collections.Counter()
    original = parser.TokenStream.of.__func__

    def counting(cls, text, *args, location=None, **kwargs):
        counted[(text, location)] += 1
        return original(cls, text, *args, location=location, **kwargs)

    monkeypatch.setattr(parser.TokenStream, "of", classmethod(counting))
    return counted


def _assert_each_source_parsed_once(counted: collections.Counter) -> None:
    counted = collections.Counter(counted)
    env = load(str(SPEC))
    expected = collections.Counter((s.text, s.location) for s in spec_sources(env))
    assert expected, "the spec has sources"
    parsed_from_spec = {key: n for key, n in counted.items()
                        if key[1] is not None and key[1].file in env.files}
    assert parsed_from_spec == dict(expected)


def test_a_verified_tree_parses_each_spec_source_once(parses):
    report = verify(str(ROOT / "trees" / "look_for_user.xml"), str(SPEC))
    assert report.results and all(r.verdict is Verdict.HOLDS for r in report.results)
    _assert_each_source_parsed_once(parses)


def test_replaying_counterexamples_does_not_parse_again(parses, tmp_path):
    """The paper's version violates two properties: both counterexamples are replayed
    on the executor, tick by tick, with the spec's leaf models."""
    violated = ("stops_for_face", "target_gets_reminder")
    report = verify(str(ROOT / "trees" / "paper" / "look_for_user.xml"), str(SPEC),
                    Options(properties=violated, trace_dir=str(tmp_path)))
    results = {r.name: r for r in report.results}
    assert all(results[name].verdict is Verdict.VIOLATED for name in violated)
    assert all(results[name].trace is not None and len(results[name].trace.steps) > 1
               for name in violated)
    _assert_each_source_parsed_once(parses)
