"""tinyxml2 leniency: what BehaviorTree.CPP accepts is read, with a note per repair."""

from pathlib import Path

import pytest

from btverify.errors import InputError
from btverify.loader import load
from btverify.xmlsafe import REPAIR_RULE, parse_bytes


def repairs(document):
    return [(n.location.line, n.message) for n in document.notes if n.rule == REPAIR_RULE]


def write(tmp_path: Path, text: str | bytes) -> Path:
    path = tmp_path / "t.xml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    return path


def test_bare_ampersands_and_less_than_in_script_code(tmp_path):
    document = load(write(tmp_path, """<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Precondition if="A>-B && color != BLUE" else="FAILURE">
      <Script code="ok := a < 3 &amp;&amp; b"/>
    </Precondition>
  </BehaviorTree>
</root>"""))
    node = document.trees["T"].root
    assert node.port("if") == "A>-B && color != BLUE"
    assert node.children[0].port("code") == "ok := a < 3 && b"
    found = repairs(document)
    assert [line for line, _ in found] == [3, 3, 4]
    assert "'&'" in found[0][1] and "'<'" in found[2][1]


def test_entities_that_are_well_formed_are_not_repairs(tmp_path):
    document = load(write(tmp_path, """<root BTCPP_format="4"><BehaviorTree ID="T">
  <Script code="a := &quot;x&quot; &#38; &#x26;"/></BehaviorTree></root>"""))
    assert document.trees["T"].root.port("code") == 'a := "x" & &'
    assert repairs(document) == []


def test_dash_banner_comments(tmp_path):
    document = load(write(tmp_path, """<root main_tree_to_execute="T">
\t<!--------------------------------------->
  <BehaviorTree ID="T"><A/></BehaviorTree>
  <!-- ok -- not ok -->
</root>"""))
    assert [line for line, _ in repairs(document)] == [2, 4]
    assert document.trees["T"].root.location.line == 3


def test_text_around_the_root_element(tmp_path):
    document = load(write(tmp_path, """
// clang-format off
 <root BTCPP_format="4"><BehaviorTree ID="T"><A/>;</BehaviorTree></root>
trailing"""))
    assert [line for line, _ in repairs(document)] == [2, 4]
    assert document.trees["T"].root.id == "A"


def test_declaration_after_blank_lines_and_declared_encoding(tmp_path):
    text = '\n   <?xml version="1.0" encoding="ISO-8859-1"?>\n<root BTCPP_format="4">' \
           '<BehaviorTree ID="T"><Say text="caf\xe9"/></BehaviorTree></root>'
    document = load(write(tmp_path, text.encode("latin-1")))
    assert document.trees["T"].root.port("text") == "café"


def test_declaration_in_the_middle_is_an_error(tmp_path):
    with pytest.raises(InputError) as error:
        load(write(tmp_path, '<root BTCPP_format="4">\n<?xml version="1.0"?></root>'))
    assert error.value.location.line == 2


def test_line_and_column_of_every_element():
    parsed = parse_bytes(b'<root>\n  <a x="1 & 2"\n     y="3"/>\n\t<b><c/></b></root>', "f.xml")
    where = {e.tag: (parsed.location(e).line, parsed.location(e).column) for e in parsed.root.iter()}
    assert where == {"root": (1, 1), "a": (2, 3), "b": (4, 2), "c": (4, 5)}


def test_unrepairable_markup_is_reported_with_lxml_position(tmp_path):
    with pytest.raises(InputError) as error:
        load(write(tmp_path, '<root BTCPP_format="4">\n  <BehaviorTree ID="T"><A></B></BehaviorTree></root>'))
    assert error.value.rule == "xml-malformed" and error.value.location.line == 2
    assert "mismatch" in error.value.message.lower()
