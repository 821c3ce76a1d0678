"""Trees nested as deep as the loader accepts run through every command.

The loader accepts `xmlsafe.MAX_DEPTH` levels; ticking and compiling recurse along the
tree, so `btverify.cli.main` runs a command with a stack sized for that depth. These
tests pin that down: a 900-deep chain of decorators is ticked, compiled and checked.
"""

import json

import pytest

from btverify.cli import main

DEPTH = 900


@pytest.fixture()
def deep_tree(tmp_path):
    inner = '<Action ID="Beep"/>'
    for _ in range(DEPTH):
        inner = f"<Inverter>{inner}</Inverter>"
    tree = tmp_path / "deep.xml"
    tree.write_text(f'<root BTCPP_format="4"><BehaviorTree ID="Deep">{inner}'
                    f'</BehaviorTree></root>')
    return tree


def test_a_deep_tree_is_ticked(deep_tree, tmp_path, capsys):
    scenario = tmp_path / "deep.scenario.json"
    scenario.write_text(json.dumps(
        {"ticks": 2, "leaves": {"Beep": {"kind": "sync_action", "returns": "SUCCESS"}}}))
    assert main(["run", str(deep_tree), "--scenario", str(scenario), "--format", "json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    # 900 inverters (an even number) over a SUCCESS give SUCCESS at the root.
    assert [tick["root"] for tick in trace["ticks"]] == ["SUCCESS", "SUCCESS"]


def test_a_deep_tree_is_checked(deep_tree, tmp_path, capsys):
    spec = tmp_path / "deep.toml"
    spec.write_text(
        "tick_period_ms = 100\n"
        "[world.beeped]\ntype = \"bool\"\ninitial = false\n"
        "[leaves.Beep]\nkind = \"sync_action\"\noutcomes = [\"SUCCESS\", \"FAILURE\"]\n"
        "on_success = \"world.beeped = true\"\n"
        "[property.beeps]\nsentence = \"After the first tick the robot has beeped or failed.\"\n"
        "formula = \"G (world.beeped || !world.beeped)\"\n"
        "[property.always_beeps]\nsentence = \"It always beeps (false: Beep may fail).\"\n"
        "formula = \"G world.beeped\"\n")
    assert main(["check", str(deep_tree), "--spec", str(spec), "--property", "beeps"]) == 0
    assert main(["check", str(deep_tree), "--spec", str(spec),
                 "--property", "always_beeps"]) == 1
    assert "VIOLATED" in capsys.readouterr().out
