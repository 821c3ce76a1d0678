"""A property that holds only because what it speaks about never happens is reported
as vacuous (`btverify.vacuity`), with the reason, and `--fail-on vacuous` fails on it."""

from __future__ import annotations

import json
import pathlib

import pytest

from benchmarks.family import spec_toml, tree_xml
from btverify.check import verify
from btverify.cli import main
from btverify.engines import Verdict

ROOT = pathlib.Path(__file__).resolve().parent.parent

OLD_SAFETY = "G ((world.navigating && sensor.face) -> X !world.navigating)"
SAFETY = "G ((Y world.navigating) && sensor.face -> !world.navigating)"


def family(tmp_path, **formulas) -> tuple[str, str]:
    """The benchmark family's member N=2, K=1, with `formulas` as its properties."""
    tree, spec = tmp_path / "patrol.xml", tmp_path / "patrol.toml"
    tree.write_text(tree_xml(2, 1))
    props = "".join(f"\n[property.{name}]\nformula = {formula!r}\n"
                    for name, formula in formulas.items())
    spec.write_text(spec_toml(1) + props)
    return str(tree), str(spec)


def only(report):
    (result,) = report.results
    return result


def test_an_unreachable_trigger_makes_the_proof_vacuous(tmp_path):
    result = only(verify(*family(tmp_path, old=OLD_SAFETY)))
    assert result.verdict is Verdict.HOLDS
    assert any("trigger `world.navigating && sensor.face` never happens" in r
               for r in result.vacuous), result.vacuous


def test_the_benchmark_safety_property_is_not_vacuous(tmp_path):
    result = only(verify(*family(tmp_path, safety=SAFETY)))
    assert (result.verdict, result.vacuous) == (Verdict.HOLDS, ())


def test_a_violated_property_is_never_called_vacuous(tmp_path):
    result = only(verify(*family(tmp_path, wrong="G ((Y world.navigating) -> !world.navigating)")))
    assert (result.verdict, result.vacuous) == (Verdict.VIOLATED, ())


def test_a_node_never_ticked_makes_the_proof_vacuous(tmp_path):
    tree = tmp_path / "t.xml"
    tree.write_text('<root BTCPP_format="4"><BehaviorTree ID="Main"><Fallback>'
                    '<AlwaysSuccess/><Sleep name="Nap" msec="200"/></Fallback>'
                    '</BehaviorTree></root>')
    spec = tmp_path / "t.toml"
    spec.write_text('tick_period_ms = 100\n[property.nap_never_halted]\n'
                    'formula = "G !halted(Nap)"\n')
    result = only(verify(str(tree), str(spec)))
    assert result.verdict is Verdict.HOLDS
    assert [r for r in result.vacuous if "Nap" in r and "never ticked" in r]


def test_a_property_that_reads_no_state_is_vacuous(tmp_path):
    result = only(verify(*family(tmp_path, tautology="G (sensor.face || !sensor.face)")))
    assert result.verdict is Verdict.HOLDS
    assert any("no state variable" in r for r in result.vacuous), result.vacuous


def test_fail_on_vacuous_sets_the_exit_code(tmp_path, capsys):
    tree, spec = family(tmp_path, old=OLD_SAFETY)
    assert main(["check", tree, "--spec", spec]) == 0
    out = capsys.readouterr().out
    assert "HOLDS (vacuous)" in out and "vacuous: its trigger" in out
    assert main(["check", tree, "--spec", spec, "--fail-on", "vacuous"]) == 1
    capsys.readouterr()
    assert main(["check", tree, "--spec", spec, "--format", "json"]) == 0
    (prop,) = json.loads(capsys.readouterr().out)["trees"][0]["properties"]
    assert prop["vacuous"] and "never happens" in prop["vacuous"][0]


@pytest.mark.parametrize("stem", ["look_for_user", "idle"])
def test_no_property_of_the_seed_trees_is_vacuous(stem):
    report = verify(str(ROOT / "trees" / f"{stem}.xml"))
    assert all(r.verdict is Verdict.HOLDS for r in report.results)
    assert {r.name: r.vacuous for r in report.results if r.vacuous} == {}
