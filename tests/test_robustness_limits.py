"""The run-wide limits and the input boundary, in process (the hostile suite runs the
same as a program): limits that are not limits are usage errors, a limit reached is an
UNKNOWN naming the stage, outputs that would block are refused before any work, and
what is printed cannot drive the terminal."""

import os
import sys
import threading

import pytest

from btverify.check import Options, verify
from btverify.cli import main
from btverify.engines import Verdict
from btverify.errors import InputError, printable
from btverify.limits import Budget, LimitReached, UsageError, parse_memory, parse_timeout
from tests import hostile_cases


@pytest.mark.parametrize("text", ["nan", "inf", "-1", "0", "abc"])
def test_a_timeout_that_is_not_a_duration_is_refused(text):
    with pytest.raises(UsageError):
        parse_timeout(text)


@pytest.mark.parametrize("text", ["nan", "-5G", "1", "inf", "2X"])
def test_a_memory_size_that_is_not_one_is_refused(text):
    with pytest.raises(UsageError):
        parse_memory(text)


def test_memory_sizes_are_read_in_powers_of_1024():
    assert parse_memory("2G") == 2 * 1024 ** 3
    assert parse_memory("512MiB") == 512 * 1024 ** 2


def test_a_bad_limit_on_the_command_line_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["tree", "t.xml", "--timeout", "nan"])
    assert stop.value.code == 2
    assert "--timeout" in capsys.readouterr().err


def test_a_stage_past_the_deadline_raises_limit_reached_naming_the_stage():
    budget = Budget(timeout_s=1e-9)
    with pytest.raises(LimitReached) as reached:
        with budget.stage("compiling the tree"):
            pass
    assert "time limit" in str(reached.value) and "compiling the tree" in str(reached.value)


def test_a_memory_budget_below_what_is_used_is_reached():
    budget = Budget(max_memory=1)
    assert budget.exceeded() == budget.memory_limit()


def _case_dir(tmp_path, case):
    hostile_cases.write(case, tmp_path)
    return tmp_path


class _ExpiresAtTheSearch(Budget):
    """A budget whose deadline passes when the first search starts."""

    def stage(self, doing):
        if doing.startswith("checking property"):
            self.started -= 2 * self.timeout_s
        return super().stage(doing)


def test_properties_left_when_the_time_is_up_are_unknown_with_the_reason(tmp_path):
    directory = _case_dir(tmp_path, hostile_cases.on_spec("x", "y", hostile_cases.SPEC))
    tree, spec = str(directory / "t.xml"), str(directory / "t.toml")
    report = verify(tree, spec, Options(), Budget(timeout_s=3600))
    assert {r.verdict for r in report.results} == {Verdict.VIOLATED, Verdict.HOLDS}
    report = verify(tree, spec, Options(), _ExpiresAtTheSearch(timeout_s=3600))
    assert [r.verdict for r in report.results] == [Verdict.UNKNOWN, Verdict.UNKNOWN]
    assert all("time limit of 3600 s reached while checking property" in r.reason
               for r in report.results)
    assert report.exit_code == 3


def test_a_fifo_as_output_is_refused_before_any_work(tmp_path, capsys):
    directory = _case_dir(tmp_path, hostile_cases.on_spec("x", "y", hostile_cases.SPEC))
    os.mkfifo(directory / "out")
    code = main(["check", str(directory / "t.xml"), "--spec", str(directory / "t.toml"),
                 "--output", str(directory / "out")])
    err = capsys.readouterr().err
    assert code == 2 and "FIFO" in err and "--output" in err


def test_an_include_of_a_device_says_what_it_is_at_the_include(tmp_path):
    from btverify.loader import load
    (tmp_path / "zero.xml").symlink_to("/dev/zero")
    (tmp_path / "t.xml").write_text(hostile_cases.tree_file(
        "<AlwaysSuccess/>", '\n<include path="zero.xml"/>'))
    with pytest.raises(InputError) as error:
        load(tmp_path / "t.xml")
    assert "device" in error.value.message
    assert error.value.location.file == str(tmp_path / "t.xml")
    assert error.value.location.line == 2


def test_control_and_bidi_characters_are_escaped_and_newlines_kept():
    assert printable("a\x1b[31mb\u202ec\nd\te") == "a\\x1b[31mb\\u202ec\nd\te"
    assert printable("plain é ✓") == "plain é ✓"


def test_an_escape_in_an_option_is_printed_escaped(tmp_path, capsys):
    directory = _case_dir(tmp_path, hostile_cases.on_spec("x", "y", hostile_cases.SPEC))
    code = main(["check", str(directory / "t.xml"), "--spec", str(directory / "t.toml"),
                 "--property", "\x1b[2J"])
    captured = capsys.readouterr()
    assert code == 2 and "\x1b" not in captured.err and "\\x1b[2J" in captured.err


def test_a_limit_arriving_after_the_command_answered_is_no_traceback(monkeypatch, capsys):
    """The watcher raises a limit in the worker thread; when it lands just after the
    command's own handlers (the command had answered: an input error printed, say), the
    run still ends with one exit code and no traceback of the thread."""
    import btverify.cli as cli

    def answered_then_stopped(args):
        print("t.xml:1:1: error: too deep", file=sys.stderr)
        raise LimitReached("time limit of 10 s", "starting")

    monkeypatch.setattr(cli, "_run", answered_then_stopped)
    code = main(["tree", "t.xml"])
    err = capsys.readouterr().err
    assert code == 3
    assert "Traceback" not in err and "Exception in thread" not in err
    assert "UNKNOWN: time limit of 10 s reached while starting" in err


def test_no_limit_is_raised_in_a_command_that_has_answered(monkeypatch):
    import btverify.cli as cli

    raised = []
    monkeypatch.setattr(cli, "_raise_in", lambda *arguments: raised.append(arguments))
    monkeypatch.setattr(cli, "_run", lambda args: 0)
    command = cli._Command(None)
    command()
    command.interrupt(threading.current_thread(), LimitReached, ("time limit", "x"))
    assert command.code == 0 and raised == []


def test_a_counter_of_a_trillion_values_is_built_without_listing_them():
    """A Delay of 4e9 ms at 100 ms a tick counts in a sort of 40 million values; the
    system's own checks (an initial value in its sort) must not enumerate the sort."""
    from btverify.ir.expr import ExprManager, IntSort
    from btverify.ir.system import StateVar, TransitionSystem

    m = ExprManager()
    huge = IntSort(0, 10 ** 12)
    x = m.var("x", huge)
    system = TransitionSystem(m, (StateVar("x", huge),), (), {"x": m.const(0, huge)},
                              {"x": x}, m.TRUE)
    assert system.state_vars[0].sort.values()[-1] == 10 ** 12


def test_a_json_number_past_python_s_conversion_limit_is_placed_at_its_column():
    from btverify.userfile import parse_json

    with pytest.raises(InputError) as refused:
        parse_json(b'{"ticks": 2,\n "blackboard": {"n": ' + b"9" * 5000 + b"}}", "s.json",
                   "scenario")
    assert (refused.value.location.line, refused.value.location.column) == (2, 22)


@pytest.mark.parametrize("option", ["--output", "--trace-dir"])
def test_an_output_in_a_folder_this_user_cannot_write_is_refused_before_any_work(
        tmp_path, capsys, monkeypatch, option):
    """Root may write anywhere, so the permission is what `os.access` answers here."""
    directory = _case_dir(tmp_path, hostile_cases.on_spec("x", "y", hostile_cases.SPEC))
    (directory / "locked").mkdir()
    locked = str(directory / "locked")
    real = os.access
    monkeypatch.setattr(os, "access", lambda path, mode, **kw:
                        False if os.fspath(path) == locked else real(path, mode, **kw))
    target = os.path.join(locked, "out" if option == "--output" else "traces")
    code = main(["check", str(directory / "t.xml"), "--spec", str(directory / "t.toml"),
                 option, target])
    err = capsys.readouterr().err
    assert code == 2 and "not writable" in err and option in err, err


def test_max_states_bounds_the_successors_of_one_state_too(tmp_path):
    """Twenty latched sensors: the first tick alone has 2^20 successors. The explicit
    engine stops listing them past `max_states` and answers UNKNOWN, instead of
    listing all of them before it first compares the states with the limit."""
    directory = _case_dir(tmp_path, hostile_cases.Case(
        "limits", "latched", hostile_cases.latched_sensors(20), ()))
    report = verify(str(directory / "t.xml"), str(directory / "t.toml"),
                    Options(engine="explicit", max_states=10, builtin_checks=False))
    [result] = report.results
    assert result.verdict is Verdict.UNKNOWN
    assert "state limit 10 reached while listing the successors of one state" in result.reason
    assert result.states <= 10
