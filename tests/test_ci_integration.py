"""The ready-made integration: btverify's `.pre-commit-hooks.yaml` run for real by the
`pre-commit` package on a temporary git repository (which installs btverify from this
repository into its own environment, as a user's pre-commit would), and the CI examples
of examples/ci are well-formed and call commands and options that exist."""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from btverify.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data" / "robustness"
PRE_COMMIT = [sys.executable, "-m", "pre_commit"]


def git(repo: Path, *args: str) -> None:
    subprocess.run(["git", "-c", "user.email=ci@example.invalid", "-c", "user.name=ci",
                    *args], cwd=repo, check=True, capture_output=True)


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> tuple[Path, dict]:
    """A git repository with the patrol tree and its spec, listed in [tool.btverify]."""
    repo = tmp_path_factory.mktemp("project")
    (repo / "properties").mkdir()
    shutil.copy(DATA / "patrol.xml", repo / "patrol.xml")
    spec = (DATA / "patrol.toml").read_text(encoding="utf-8")
    (repo / "properties" / "patrol.toml").write_text(spec, encoding="utf-8")
    (repo / "pyproject.toml").write_text(
        '[tool.btverify]\ntrees = ["patrol.xml"]\n'
        '[tool.btverify.properties]\n"patrol.xml" = ["stops_when_blocked"]\n')
    git(repo, "init", "-q")
    git(repo, "add", ".")
    git(repo, "commit", "-qm", "trees")
    env = {**os.environ, "PRE_COMMIT_HOME": str(tmp_path_factory.mktemp("pre-commit-home"))}
    return repo, env


def try_repo(project, hook: str, *files: str) -> subprocess.CompletedProcess:
    repo, env = project
    argv = [*PRE_COMMIT, "try-repo", str(ROOT), hook]
    argv += ["--files", *files] if files else ["--all-files"]
    return subprocess.run(argv, cwd=repo, env=env, capture_output=True, text=True,
                          timeout=900)


def test_the_hooks_pass_on_good_trees_and_stop_bad_ones(project):
    repo, _ = project
    lint = try_repo(project, "btverify-lint", "patrol.xml")
    assert lint.returncode == 0 and "Passed" in lint.stdout, lint.stdout + lint.stderr
    check = try_repo(project, "btverify-check", "patrol.xml")
    assert check.returncode == 0 and "Passed" in check.stdout, check.stdout + check.stderr
    (repo / "broken.xml").write_text("<root BTCPP_format='4'><BehaviorTree ID='M'>")
    lint = try_repo(project, "btverify-lint", "broken.xml")
    assert lint.returncode == 1 and "broken.xml:1:" in lint.stdout, lint.stdout
    (repo / "pyproject.toml").write_text(
        '[tool.btverify]\ntrees = ["patrol.xml"]\n'
        '[tool.btverify.properties]\n"patrol.xml" = ["keeps_moving"]\n')
    check = try_repo(project, "btverify-check", "pyproject.toml")
    assert check.returncode == 1 and "VIOLATED  keeps_moving" in check.stdout, check.stdout


def commands_of(workflow: dict) -> list[str]:
    if "jobs" in workflow:
        return [step["run"] for job in workflow["jobs"].values() for step in job["steps"]
                if "run" in step]
    return [line for job in workflow.values() if isinstance(job, dict)
            for line in job.get("script", [])]


@pytest.mark.parametrize("name", ["github-actions.yml", "gitlab-ci.yml"])
def test_the_ci_examples_call_options_that_exist(name):
    workflow = yaml.safe_load((ROOT / "examples" / "ci" / name).read_text())
    calls = [shlex.split(c) for c in commands_of(workflow) if c.startswith("btverify ")]
    assert calls
    parser = build_parser()
    for argv in calls:
        args = parser.parse_args(argv[1:])
        assert args.command == "check" and args.format in ("sarif", "junit")


def test_the_hook_definitions_name_real_commands():
    hooks = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    assert {hook["id"] for hook in hooks} == {"btverify-lint", "btverify-check"}
    for hook in hooks:
        command = shlex.split(hook["entry"])
        assert command[0] == "btverify" and command[1] in ("lint", "check")
