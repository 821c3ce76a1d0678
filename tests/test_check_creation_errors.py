"""A tree BehaviorTree.CPP refuses to build has no behaviour to verify: `check` stops
with the engine's creation error at its XML location, and `lint` reports it, both
through `btverify.creation` (the executor's own creation checks). The real engine is
the witness that each tree is refused."""

from __future__ import annotations

import pytest

from btverify.errors import InputError
from btverify.lint import lint
from btverify.loader import load
from btverify.spec.load import load as load_spec
from btcpp_oracle import run_btcpp
from check_helpers import check_files, tree_xml

SPEC = """
[blackboard]
x = { type = "int", range = [0, 2], initial = 0 }
y = { type = "int", range = [0, 2], initial = 0 }
[leaves.Act]
kind = "sync_action"
outcomes = ["SUCCESS"]
[property.anything]
formula = "G true"
"""
ACT = {"Act": {"kind": "sync_action", "returns": "SUCCESS"}}
INT_ENTRY_IN_A_STRING_PORT = """
    <Switch2 variable="{x}" case_1="a" case_2="b">
      <Act/><Act/><Act/>
    </Switch2>"""


def test_an_int_entry_used_by_a_string_port_stops_check_at_the_port(tmp_path):
    real = run_btcpp(tree_xml(INT_ENTRY_IN_A_STRING_PORT), ACT, 1, blackboard={"x": 0})
    assert "initially created with type [int]" in real.create_error
    with pytest.raises(InputError, match=r"initially created with type \[int\]") as raised:
        check_files(tmp_path, INT_ENTRY_IN_A_STRING_PORT, SPEC)
    assert raised.value.location.line == 4


def test_lint_with_the_spec_reports_the_same_creation_error(tmp_path):
    (tmp_path / "tree.xml").write_text(tree_xml(INT_ENTRY_IN_A_STRING_PORT))
    (tmp_path / "spec.toml").write_text(SPEC)
    findings = lint(load(str(tmp_path / "tree.xml")), load_spec(str(tmp_path / "spec.toml")))
    (creation,) = [f for f in findings if f.rule == "creation"]
    assert creation.severity == "error" and creation.location.line == 4
    assert "initially created with type [int]" in creation.message


def test_without_the_initial_entry_the_tree_builds_and_is_checked(tmp_path):
    spec = SPEC.replace('x = { type = "int", range = [0, 2], initial = 0 }\n', "") \
        + '[blackboard.s]\ntype = "enum"\nvalues = ["a", "b"]\ninitial = "a"\n'
    body = INT_ENTRY_IN_A_STRING_PORT.replace("{x}", "{s}")
    assert run_btcpp(tree_xml(body), ACT, 1, blackboard={"s": "a"}).create_error is None
    report = check_files(tmp_path, body, spec)
    assert report.exit_code == 0


LITERALS_THE_ENGINE_REFUSES = [
    '<Timeout msec="-5"><Act/></Timeout>',
    '<Sleep msec="-5"/>',
    '<LoopInt queue="1;;2" value="{y}"><Act/></LoopInt>',
    '<Repeat num_cycles=" 3"><Act/></Repeat>',
]


@pytest.mark.parametrize("body", LITERALS_THE_ENGINE_REFUSES)
def test_a_literal_the_engine_cannot_convert_stops_check(tmp_path, body):
    assert run_btcpp(tree_xml(body), ACT, 1, blackboard={"y": 0}).create_error is not None
    with pytest.raises(InputError, match="cannot build this tree") as raised:
        check_files(tmp_path, body, SPEC)
    assert raised.value.location.line == 3
