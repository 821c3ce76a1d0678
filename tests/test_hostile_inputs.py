"""Hostile and broken files: each is a clear `InputError` with a place, never a traceback.

Speed is by construction, not measured: DTDs are refused before any parser runs (no
entity is ever declared, so none can be expanded), nesting is counted by the scanner and
refused at `MAX_DEPTH`, and file size is checked before the file is read.
"""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify import xmlsafe
from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load

BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY lol "lol">
 <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
 <!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
 <!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
 <!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
 <!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
 <!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
 <!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">
]>
<root BTCPP_format="4"><BehaviorTree ID="T"><Say text="&lol9;"/></BehaviorTree></root>
"""

EXTERNAL_ENTITY = """<?xml version="1.0"?>
<!DOCTYPE root [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>
<root BTCPP_format="4"><BehaviorTree ID="T"><Say text="&xxe;"/></BehaviorTree></root>
"""


def write(tmp_path: Path, text: str | bytes, name: str = "t.xml") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def rejected(path: Path) -> InputError:
    with pytest.raises(InputError) as error:
        load(path)
    assert error.value.location is not None and error.value.location.file == str(path)
    return error.value


def test_billion_laughs_is_refused_at_the_doctype(tmp_path, monkeypatch):
    parsed = []
    monkeypatch.setattr(xmlsafe.etree, "fromstring", lambda *a, **k: parsed.append(a))
    error = rejected(write(tmp_path, BILLION_LAUGHS))
    assert error.rule == "xml-dtd" and error.location.line == 2
    assert "DTD" in error.message
    assert parsed == []  # the parser never saw the text


def test_external_entity_is_refused_and_never_read(tmp_path):
    error = rejected(write(tmp_path, EXTERNAL_ENTITY))
    assert error.rule == "xml-dtd" and error.location.line == 2
    assert "root:" not in str(error)  # nothing of /etc/passwd leaks into the message


def test_undeclared_entity_reference_is_kept_as_text(tmp_path):
    path = write(tmp_path, '<root BTCPP_format="4"><BehaviorTree ID="T">'
                           '<Say text="&xxe;"/></BehaviorTree></root>')
    document = load(path)
    assert document.trees["T"].root.port("text") == "&xxe;"
    assert any(n.rule == "xml-repaired" for n in document.notes)


def test_hundred_thousand_deep_nesting_is_refused_at_the_limit(tmp_path):
    depth = 100_000
    text = '<root BTCPP_format="4"><BehaviorTree ID="T">\n' + "<Inverter>" * depth \
        + "</Inverter>" * depth + "</BehaviorTree></root>"
    error = rejected(write(tmp_path, text))
    assert error.rule == "xml-too-deep" and str(xmlsafe.MAX_DEPTH) in error.message
    assert error.location.line == 2
    assert error.location.column == len("<Inverter>") * (xmlsafe.MAX_DEPTH - 2) + 1


def test_binary_garbage_is_refused_with_its_line(tmp_path):
    error = rejected(write(tmp_path, b"<root>\n\n\x89PNG\r\n\x1a\n\x00\x00\rIHDR"))
    assert error.rule == "xml-binary" and error.location.line == 3


def test_invalid_utf8_is_refused_with_its_line(tmp_path):
    error = rejected(write(tmp_path, b'<root BTCPP_format="4">\n<A x="\xff\xfe"/>\n</root>'))
    assert error.rule == "xml-binary" and error.location.line == 2 and "0xff" in error.message


@pytest.mark.parametrize("content", [b"", b"   \n\t\n"])
def test_empty_file_is_refused(tmp_path, content):
    error = rejected(write(tmp_path, content))
    assert error.rule == "xml-empty" and error.location.line == 1


def test_include_cycle_reports_the_chain(tmp_path):
    write(tmp_path, '<root BTCPP_format="4"><include path="b.xml"/></root>', "a.xml")
    write(tmp_path, '<root BTCPP_format="4">\n<include path="a.xml"/></root>', "b.xml")
    with pytest.raises(InputError) as error:
        load(tmp_path / "a.xml")
    assert error.value.rule == "include-cycle"
    assert error.value.location.file.endswith("b.xml") and error.value.location.line == 2
    chain = error.value.message
    assert chain.index("a.xml") < chain.index("b.xml") < chain.rindex("a.xml")


def test_oversized_file_is_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr(xmlsafe, "MAX_BYTES", 1000)
    path = write(tmp_path, '<root BTCPP_format="4">' + " " * 2000 + "</root>")
    monkeypatch.setattr(Path, "read_bytes", lambda self: pytest.fail("file was read"))
    error = rejected(path)
    assert error.rule == "xml-too-large" and "1000" in error.message


def test_truncated_file_reports_where_it_stops(tmp_path):
    error = rejected(write(tmp_path, '<root BTCPP_format="4">\n  <BehaviorTree ID="T">\n    <A/>'))
    assert error.rule == "xml-malformed" and error.location.line == 3


def test_broken_attribute_reports_line_and_column(tmp_path):
    error = rejected(write(tmp_path, '<root BTCPP_format="4">\n<BehaviorTree ID="T">\n'
                                     '  <MoveTo, goal="x"/></BehaviorTree></root>'))
    assert error.rule == "xml-malformed" and (error.location.line, error.location.column) == (3, 10)


def test_missing_file_is_an_input_error(tmp_path):
    error = rejected(tmp_path / "absent.xml")
    assert "cannot read" in error.message


def test_wrong_root_element(tmp_path):
    error = rejected(write(tmp_path, "\n<tree><BehaviorTree ID='T'><A/></BehaviorTree></tree>"))
    assert error.rule == "xml-root" and error.location.line == 2 and "<root>" in error.message


VALID = """<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="M">
  <!-- a comment -->
  <BehaviorTree ID="M">
    <Sequence name="s">
      <Script code="x := 1 &amp;&amp; y"/>
      <SubTree ID="S" k="{v}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="S"><Act/></BehaviorTree>
  <TreeNodesModel><Action ID="Act"><input_port name="p"/></Action></TreeNodesModel>
</root>
"""


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(edits=st.lists(st.tuples(st.integers(0, len(VALID)), st.integers(0, 3),
                                st.sampled_from(list("<>&\"'=/!-?[]{};\n \x00\xe9") + ["<!--", "-->",
                                                "<![CDATA[", "]]>", "<?xml ", "&lt;", "&#0;"])),
                      min_size=1, max_size=4))
def test_mutated_files_load_or_fail_with_an_input_error(tmp_path, edits):
    text = VALID
    for position, removed, inserted in edits:
        position = min(position, len(text))
        text = text[:position] + inserted + text[position + removed:]
    path = write(tmp_path, text.encode("utf-8"))
    try:
        document = load(path)
    except InputError as error:
        assert error.location is not None and error.location.line >= 1
        return
    if document.main_tree in document.trees:
        try:
            expand(document)
        except InputError as error:
            assert error.location is not None
