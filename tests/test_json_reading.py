"""The one JSON reader of user files (`btverify.userfile.read_json`): scenarios and
traces are refused alike, at the file and line of the fault, for a key written twice,
bad UTF-8, bad JSON and a file over the size limit."""

import pytest

from btverify.errors import InputError
from btverify.scenario import load_scenario
from btverify.trace.jsonio import is_trace_file, read_trace
from btverify.userfile import read_json

READERS = [load_scenario, read_trace]


@pytest.mark.parametrize("reader", READERS)
def test_a_key_written_twice_is_refused_at_its_second_line(tmp_path, reader):
    path = tmp_path / "file.json"
    path.write_text('{\n "format": 1,\n "format": 2\n}\n')
    with pytest.raises(InputError) as caught:
        reader(str(path))
    assert "appears twice" in caught.value.message
    assert (caught.value.location.file, caught.value.location.line) == (str(path), 3)


@pytest.mark.parametrize("reader", READERS)
def test_bad_json_and_bad_utf8_are_input_errors_at_their_line(tmp_path, reader):
    path = tmp_path / "file.json"
    path.write_bytes(b'{\n "a": [1,\n}\n')
    with pytest.raises(InputError) as caught:
        reader(str(path))
    assert "is not JSON" in caught.value.message and caught.value.location.line == 3
    path.write_bytes(b'{\n\n "a": "\xff"}\n')
    with pytest.raises(InputError) as caught:
        reader(str(path))
    assert "not valid UTF-8" in caught.value.message and caught.value.location.line == 3


def test_a_file_over_the_limit_is_refused_before_parsing(tmp_path):
    path = tmp_path / "big.json"
    path.write_text("[" + "0," * 100 + "0]")
    with pytest.raises(InputError):
        read_json(str(path), "trace", limit=50)
    assert read_json(str(path), "trace")[0] == [0] * 101


def test_a_file_that_is_not_a_trace_is_told_apart(tmp_path):
    path = tmp_path / "x.json"
    path.write_text('{"a": 1, "a": 2}')
    assert not is_trace_file(str(path))
    path.write_text('{"format": "btverify-trace"}')
    assert is_trace_file(str(path))
