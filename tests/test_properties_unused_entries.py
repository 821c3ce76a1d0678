"""A blackboard entry the spec sets and the tree never touches is a constant.

BT.CPP keeps an entry written before the first tick until some node changes it; when
no node of the tree reads or writes it, a property may still name it (e.g. the user a
reminder is for), and it reads the spec's initial value on every tick.
"""

from pathlib import Path

from btverify.cli import main

DATA = Path(__file__).parent / "data" / "robustness"


def _spec(tmp_path, formula: str) -> Path:
    spec = (DATA / "patrol.toml").read_text()
    spec += ('\n[blackboard]\ntarget = { values = ["Sara"], initial = "Sara", open = false }\n'
             f'\n[property.about_target]\nsentence = "About an entry the tree never uses."\n'
             f'formula = "{formula}"\nassumptions = []\n')
    path = tmp_path / "spec.toml"
    path.write_text(spec)
    return path


def test_an_unused_entry_keeps_its_initial_value(tmp_path, capsys):
    spec = _spec(tmp_path, "G (target == 'Sara')")
    assert main(["check", str(DATA / "patrol.xml"), "--spec", str(spec),
                 "--property", "about_target"]) == 0
    out = capsys.readouterr().out
    assert "HOLDS (vacuous) about_target" in out  # a constant: it holds whatever the tree does
    assert "its slice keeps no state variable" in out


def test_a_property_contradicting_the_initial_value_is_violated_at_once(tmp_path, capsys):
    spec = _spec(tmp_path, "G !(target == 'Sara')")
    assert main(["check", str(DATA / "patrol.xml"), "--spec", str(spec),
                 "--property", "about_target"]) == 1
    assert "counterexample to about_target (1 tick" in capsys.readouterr().out
