"""A variable the explicit engine cannot encode is the user's to narrow, not a crash.

The explicit engine packs every state variable and input into one byte. A spec whose
property reads a world variable of 1001 values gets an input error (exit 2) naming the
variable and where the spec declares it, with a hint, never an internal error.
"""

from pathlib import Path

from btverify.cli import main

DATA = Path(__file__).parent / "data" / "robustness"


def test_a_variable_of_more_than_256_values_is_an_input_error(tmp_path, capsys):
    spec = (DATA / "patrol.toml").read_text().replace(
        'on_start = "world.moving = true"',
        'on_start = "world.moving = true; world.odometer = 1"')
    spec += ('\n[world.odometer]\ntype = "int"\nrange = [0, 1000]\ninitial = 0\n'
             '\n[property.odometer_small]\nsentence = "The odometer stays small."\n'
             'formula = "G (world.odometer < 900)"\n')
    path = tmp_path / "wide.toml"
    path.write_text(spec)
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(path),
                 "--property", "odometer_small"])
    err = capsys.readouterr().err
    assert code == 2
    line = spec.splitlines().index("[world.odometer]") + 1
    assert f"{path}:{line}:" in err
    assert "world variable odometer takes 1001 values" in err
    assert "hint:" in err
