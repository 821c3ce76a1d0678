"""`btverify lint`: exit codes and output, through `btverify.cli.main`."""

import json

from btverify.cli import main

CLEAN = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Script code="n := 2"/>
      <Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>
    </Sequence>
  </BehaviorTree>
</root>
"""
WARNING_ONLY = CLEAN.replace('<Script code="n := 2"/>', "<CustomThing/>")
ERROR = CLEAN.replace('num_cycles="{n}"', 'num_cycles="many"')
V3 = """<root main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <SequenceStar><AlwaysSuccess/></SequenceStar>
  </BehaviorTree>
</root>
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_clean_file_exits_0(tmp_path, capsys):
    assert main(["lint", write(tmp_path, "clean.xml", CLEAN)]) == 0
    assert "0 error(s), 0 warning(s)" in capsys.readouterr().out


def test_warnings_alone_exit_0(tmp_path, capsys):
    assert main(["lint", write(tmp_path, "warn.xml", WARNING_ONLY)]) == 0
    assert "[unknown-node]" in capsys.readouterr().out


def test_error_finding_exits_1(tmp_path, capsys):
    path = write(tmp_path, "bad.xml", ERROR)
    assert main(["lint", path]) == 1
    assert f"{path}:5:7: error: port 'num_cycles'" in capsys.readouterr().out


def test_unreadable_file_exits_2_and_other_files_are_still_linted(tmp_path, capsys):
    broken = write(tmp_path, "broken.xml", "<root><BehaviorTree ID='A'>")
    bad = write(tmp_path, "bad.xml", ERROR)
    assert main(["lint", broken, bad]) == 2
    out = capsys.readouterr().out
    assert out.startswith(f"{broken}:")
    assert "[port-type]" in out and "2 files checked" in out


def test_version_flag_forces_the_format(tmp_path, capsys):
    path = write(tmp_path, "v3.xml", V3)
    assert main(["lint", path]) == 0
    assert main(["lint", "--version", "4", path]) == 1
    assert "use 'SequenceWithMemory'" in capsys.readouterr().out


def test_json_and_sarif_formats(tmp_path, capsys):
    path = write(tmp_path, "bad.xml", ERROR)
    assert main(["lint", "--format", "json", path]) == 1
    document = json.loads(capsys.readouterr().out)
    assert [f["rule"] for f in document["findings"]] == ["port-type"]
    assert main(["lint", "--format", "sarif", path]) == 1
    log = json.loads(capsys.readouterr().out)
    assert log["runs"][0]["results"][0]["ruleId"] == "port-type"
