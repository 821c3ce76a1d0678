"""Lint on every real-world tree of `tests/corpus/` that loads: it never raises, and every
finding is well formed and points into the files of the document."""

from pathlib import Path

import pytest

from btverify.errors import InputError
from btverify.lint import SEVERITIES, lint
from btverify.loader import load

CORPUS = Path(__file__).parent / "corpus"


def loadable(path):
    try:
        return load(path)
    except InputError:
        return None


LOADABLE = [p for p in sorted(CORPUS.rglob("*.xml")) if loadable(p) is not None]
"""The files that load (`test_corpus.py` checks that exactly the expected ones do not)."""


def test_most_of_the_corpus_loads():
    assert len(LOADABLE) >= 250


@pytest.mark.parametrize("path", LOADABLE, ids=lambda p: str(p.relative_to(CORPUS)))
def test_lint_never_raises_and_findings_are_well_formed(path):
    document = load(path)
    for finding in lint(document):
        assert finding.severity in SEVERITIES
        assert finding.rule and finding.message
        assert finding.location.line >= 1 and finding.location.column >= 1
        assert finding.location.file in document.files or finding.location.file == document.path


FUZZING = CORPUS / "BehaviorTree__BehaviorTree.CPP@HEAD" / "fuzzing" / "corpus" / "bt_corpus"


@pytest.mark.parametrize("name, expected", [
    ("corpus2.xml", {"missing-port", "unknown-port"}),   # <Timeout timeout_ms=..>
    ("corpus3.xml", {"missing-port", "unknown-port"}),   # <SetBlackboard key=..>
    ("corpus4.xml", {"child-count"}),                    # <ForceSuccess/> without a child
])
def test_known_defects_of_the_fuzzing_corpus_are_errors(name, expected):
    errors = {f.rule for f in lint(load(FUZZING / name)) if f.severity == "error"}
    assert errors == expected
