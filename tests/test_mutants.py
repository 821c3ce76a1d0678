"""Every property of the SHAPES specs can fail, and fails on the mistake it is meant for.

Two kinds of evidence that no property holds vacuously:

* trees/mutants/MUTANTS.toml lists each mutant (one plausible mistake in the corrected
  idle or look-for-user tree), its spec and the property that must catch it. For each,
  `verify` finds that property VIOLATED, and the counterexample it wrote reproduces on
  the reference executor when read back from its file (what `btverify replay` does).
  Every property of both specs is the expected catch of at least one mutant.
* for every property of the form `G (p -> q)`, the trigger `p` happens on the corrected
  tree: `G !p` is VIOLATED there (a property whose trigger never happens holds for no
  reason).

That every property holds on the corrected trees is tests/test_seed_trees.py: so it is
the mistake that the property catches. The checks run in-process, one property each.
"""

from __future__ import annotations

import pathlib
import tomllib

import pytest

from btverify.check import Options, verify
from btverify.trace.jsonio import read_trace
from btverify.trace.replay import replay
from btverify.engines import Verdict
from btverify.properties import ast
from btverify.properties.parser import parse_formula
from btverify.spec.load import load as load_spec

ROOT = pathlib.Path(__file__).resolve().parent.parent
MUTANTS_DIR = ROOT / "trees" / "mutants"
MUTANTS = tomllib.loads((MUTANTS_DIR / "MUTANTS.toml").read_text(encoding="utf-8"))
SPECS = {"idle": ROOT / "properties" / "idle.toml",
         "look_for_user": ROOT / "properties" / "look_for_user.toml"}


def test_every_mutant_file_is_listed_and_every_listed_mutant_exists():
    on_disk = {p.stem for p in MUTANTS_DIR.glob("*.xml")}
    assert on_disk == set(MUTANTS)


@pytest.mark.parametrize("stem", sorted(SPECS))
def test_every_property_is_the_catch_of_some_mutant(stem):
    spec = SPECS[stem]
    caught = {entry["property"] for entry in MUTANTS.values()
              if ROOT / entry["spec"] == spec}
    assert set(load_spec(str(spec)).properties) == caught


@pytest.mark.parametrize("name", sorted(MUTANTS))
def test_the_listed_property_catches_the_mutant(name, tmp_path):
    entry = MUTANTS[name]
    report = verify(str(MUTANTS_DIR / f"{name}.xml"), str(ROOT / entry["spec"]),
                    Options(properties=(entry["property"],), trace_dir=str(tmp_path)))
    assert report.exit_code == 1
    (result,) = report.results
    assert (result.name, result.verdict) == (entry["property"], Verdict.VIOLATED)
    assert result.trace is not None and result.trace.steps
    outcome = replay(read_trace(result.trace_file))
    assert outcome.reproduced, f"tick {outcome.tick}: {outcome.difference}"


# --------------------------------------------------------------------------- triggers

def triggers(spec: pathlib.Path) -> dict[str, str]:
    """property name -> the text of `p`, for each property `G (p -> q)` of the spec."""
    found = {}
    for name, prop in load_spec(str(spec)).properties.items():
        formula = parse_formula(prop.formula.text)
        if (isinstance(formula, ast.Unary) and formula.op == "G"
                and isinstance(formula.operand, ast.Binary) and formula.operand.op == "->"):
            found[name] = ast.to_text(formula.operand.left)
    return found


@pytest.mark.parametrize("stem", sorted(SPECS))
def test_the_trigger_of_every_implication_happens_on_the_corrected_tree(stem, tmp_path):
    spec = SPECS[stem]
    trigger_of = triggers(spec)
    assert len(trigger_of) >= 5
    probe = tmp_path / f"{stem}_triggers.toml"
    lines = [f"import = [{str(spec)!r}]"]
    for name, trigger in trigger_of.items():
        lines += [f"[property.{name}_trigger_never]",
                  f"formula = {f'G !({trigger})'!r}", "assumptions = []"]
    probe.write_text("\n".join(lines) + "\n", encoding="utf-8")
    report = verify(str(ROOT / "trees" / f"{stem}.xml"), str(probe),
                    Options(properties=tuple(f"{n}_trigger_never" for n in trigger_of)))
    never = [r.name for r in report.results if r.verdict is not Verdict.VIOLATED]
    assert not never, f"triggers that never happen: {never}"
