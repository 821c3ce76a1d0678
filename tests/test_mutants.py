"""Every mutant of the SHAPES trees is caught by the property listed for it.

trees/mutants/MUTANTS.toml lists each mutant (one plausible mistake in the corrected
idle or look-for-user tree), its spec and the property that must catch it. For each:
`btverify check` exits 1 with that property VIOLATED, its counterexample reproduces on
the reference executor (`btverify replay`). That every property holds on the corrected
trees is tests/test_seed_trees.py: so it is the mistake that the property catches.
"""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys
import tomllib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
MUTANTS_DIR = ROOT / "trees" / "mutants"
MUTANTS = tomllib.loads((MUTANTS_DIR / "MUTANTS.toml").read_text(encoding="utf-8"))


def btverify(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "btverify", *arguments],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)


def check(tree: str, spec: str, prop: str, trace_dir: pathlib.Path | None = None):
    arguments = ["check", tree, "--spec", spec, "--property", prop, "--format", "json"]
    if trace_dir is not None:
        arguments += ["--trace-dir", str(trace_dir)]
    result = btverify(*arguments)
    assert result.stdout, result.stderr
    return result.returncode, json.loads(result.stdout)


def test_every_mutant_file_is_listed_and_every_listed_mutant_exists():
    on_disk = {p.stem for p in MUTANTS_DIR.glob("*.xml")}
    assert on_disk == set(MUTANTS)
    assert len(MUTANTS) >= 8


@pytest.mark.parametrize("name", sorted(MUTANTS))
def test_the_listed_property_catches_the_mutant(name, tmp_path):
    entry = MUTANTS[name]
    tree = f"trees/mutants/{name}.xml"
    code, report = check(tree, entry["spec"], entry["property"], tmp_path)
    assert code == 1, report
    (result,) = report["properties"]
    assert result["name"] == entry["property"]
    assert result["verdict"] == "VIOLATED"
    assert result["trace"] and result["trace"]["steps"]
    replayed = btverify("replay", result["trace_file"])
    assert replayed.returncode == 0, replayed.stdout + replayed.stderr

