"""Libraries shipped with btverify, imported by name from a spec."""

import pytest

from btverify import library
from btverify.errors import InputError
from btverify.spec.load import load


def write(tmp_path, text: str):
    path = tmp_path / "spec.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_spec_imports_the_nav2_library_by_name(tmp_path):
    env = load(write(tmp_path, 'import = ["btverify:nav2"]\n'))
    assert {"ComputePathToPose", "FollowPath", "Spin", "BackUp", "Wait"} <= set(env.leaves)
    assert {"moving", "path_valid", "recovering"} <= set(env.world)
    assert env.tick_period_ms == 250
    assert library.path_of("nav2") in env.files


def test_the_importing_spec_replaces_a_library_definition(tmp_path):
    env = load(write(tmp_path, 'import = ["btverify:nav2"]\ntick_period_ms = 100\n'
                               '[leaves.Spin]\nkind = "async_action"\nrunning = [2, 3]\n'
                               'outcomes = ["SUCCESS"]\n'))
    assert env.tick_period_ms == 100
    assert [o.status for o in env.leaves["Spin"].outcomes] == ["SUCCESS"]
    assert env.leaves["Spin"].running.low == 2


def test_two_user_files_still_conflict(tmp_path):
    (tmp_path / "lib.toml").write_text('[world.x]\ntype = "bool"\ninitial = false\n')
    with pytest.raises(InputError, match="defined twice"):
        load(write(tmp_path, 'import = ["lib.toml"]\n[world.x]\ntype = "bool"\n'
                             'initial = true\n'))


def test_an_unknown_library_is_an_error_naming_the_libraries(tmp_path):
    with pytest.raises(InputError, match="no library `nav3`") as caught:
        load(write(tmp_path, 'import = ["btverify:nav3"]\n'))
    assert "nav2" in caught.value.hint
