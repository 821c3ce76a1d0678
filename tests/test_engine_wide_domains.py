"""Variables of more than 256 values: every engine decides (the explicit engine encodes
such a variable in two bytes); a huge but legal model is never a crash."""

from pathlib import Path

import pytest

from btverify.cli import main

DATA = Path(__file__).parent / "data" / "robustness"


@pytest.fixture()
def wide_spec(tmp_path):
    spec = (DATA / "patrol.toml").read_text().replace(
        'on_start = "world.moving = true"',
        'on_start = "world.moving = true; world.odometer = 1"')
    spec += ('\n[world.odometer]\ntype = "int"\nrange = [0, 60000]\ninitial = 0\n'
             '\n[property.odometer_small]\nsentence = "The odometer stays small."\n'
             'formula = "G (world.odometer < 900)"\n')
    path = tmp_path / "wide.toml"
    path.write_text(spec)
    return path


def _check(spec, engine, capsys):
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(spec),
                 "--property", "odometer_small", "--engine", engine, "--timeout", "60"])
    return code, capsys.readouterr().out


@pytest.mark.parametrize("engine", ["explicit", "smt", "auto"])
def test_every_engine_decides_a_variable_wider_than_a_byte(wide_spec, engine, capsys):
    code, out = _check(wide_spec, engine, capsys)
    assert code == 0
    assert "HOLDS     odometer_small  (safety, " in out
