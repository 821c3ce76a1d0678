"""Start-up cost: building the command line imports only what the chosen command needs.

`btverify --help` lists every subcommand but builds only the arguments of the one named
on the command line, and the command modules import their machinery when they run. So
the command line imports neither the checker, the compiler, the executor, lint, nor the
heavy libraries (networkx, z3, lxml); `btverify.check` itself leaves networkx (liveness
automata) and z3 (the smt engine) to the properties and engines that use them. Each case
runs in a fresh interpreter, whose `sys.modules` is the evidence.
"""

import json
import subprocess
import sys

import pytest

HEAVY = ("networkx", "z3", "lxml", "btverify.check", "btverify.compiler",
         "btverify.executor", "btverify.lint", "btverify.mutate")


def imported_after(code: str) -> set[str]:
    """The modules of HEAVY that running `code` in a fresh interpreter imports."""
    probe = (f"import sys\n{code}\nimport json\n"
             f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True, timeout=120)
    return set(json.loads(done.stdout.splitlines()[-1]))


def test_importing_the_command_line_imports_nothing_heavy():
    assert imported_after("import btverify.cli") == set()


def test_the_top_level_help_builds_no_subcommand_arguments():
    code = ("import contextlib, io\nfrom btverify.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    try:\n        main(['--help'])\n    except SystemExit:\n        pass\n"
            "assert 'check' in out.getvalue() and 'mutate' in out.getvalue()")
    assert imported_after(code) == set()


@pytest.mark.parametrize("command", ["check", "lint", "tree", "run", "replay", "show",
                                     "monitor", "certify"])
def test_a_command_line_builds_without_the_machinery_of_its_command(command):
    code = f"from btverify.cli import build_parser\nbuild_parser(({command!r},))"
    assert imported_after(code) == set()


def test_the_mutate_command_line_imports_only_the_operator_names():
    code = "from btverify.cli import build_parser\nbuild_parser(('mutate',))"
    assert imported_after(code) <= {"btverify.mutate"}
    assert "swap-control" in subprocess.run(
        [sys.executable, "-m", "btverify", "mutate", "--help"], capture_output=True,
        text=True, timeout=120).stdout


def test_the_checker_leaves_networkx_and_z3_to_who_needs_them():
    assert imported_after("import btverify.check") & {"networkx", "z3"} == set()


def test_the_parser_of_one_command_still_parses_its_arguments():
    from btverify.cli import build_parser, _command_named

    argv = ["check", "trees/idle.xml", "--format", "json", "--engine", "explicit"]
    args = build_parser(_command_named(argv)).parse_args(argv)
    assert (args.command, args.format, args.engine) == ("check", "json", "explicit")
