"""Proof certificates: what `check --certificate` writes, `certify` accepts, and a
certificate edited afterwards (its invariant, its transition relation, its kind) is
rejected."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest

from btverify.cli import main

DATA = Path(__file__).resolve().parent / "data" / "check"


@pytest.fixture(scope="module")
def certificates(tmp_path_factory):
    folder = tmp_path_factory.mktemp("certificates")
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--engine", "smt", "--certificate", str(folder), "--timeout", "120"])
    assert code == 1  # two of the properties are violated on purpose
    return folder


def _copy(certificates, tmp_path) -> Path:
    folder = tmp_path / "copy"
    shutil.copytree(certificates, folder)
    return folder


def test_every_proof_has_a_certificate_that_certify_accepts(certificates, capsys):
    capsys.readouterr()
    assert main(["certify", str(certificates)]) == 0
    out = capsys.readouterr().out
    assert "ACCEPTED  stops_eventually (inductive" in out  # liveness, through PDR
    assert "ACCEPTED  moves_only_when_clear" in out
    assert "REJECTED" not in out


def test_a_weakened_invariant_is_rejected(certificates, tmp_path, capsys):
    folder = _copy(certificates, tmp_path)
    smt = folder / "stops_eventually.smt2"
    text = smt.read_text()
    head, tail = text.split("(define-fun invariant ", 1)
    signature = tail.split(" Bool\n", 1)[0]
    smt.write_text(head + f"(define-fun invariant {signature} Bool\n  true)\n")
    capsys.readouterr()
    assert main(["certify", str(folder)]) == 1
    assert "REJECTED  stops_eventually.json: safety does not hold" in capsys.readouterr().out


def test_an_edited_transition_relation_is_rejected(certificates, tmp_path, capsys):
    """`trans` made false would make any invariant inductive: the comparison with the
    system compiled from the tree catches it."""
    folder = _copy(certificates, tmp_path)
    smt = folder / "moves_only_when_clear.smt2"
    text = smt.read_text()
    text = re.sub(r"(\(define-fun trans \(.*?\) Bool\n)  .*?\n(?=\(define-fun bad)",
                  r"\1  false)\n", text, flags=re.S)
    smt.write_text(text)
    capsys.readouterr()
    assert main(["certify", str(folder)]) == 1
    assert "REJECTED  moves_only_when_clear.json: its trans is not the compiled system's" \
        in capsys.readouterr().out


def test_a_certificate_claiming_another_kind_is_rejected(certificates, tmp_path, capsys):
    folder = _copy(certificates, tmp_path)
    manifest = folder / "stops_when_blocked.json"
    data = json.loads(manifest.read_text())
    data["kind"] = "obviously-true"
    manifest.write_text(json.dumps(data))
    capsys.readouterr()
    assert main(["certify", str(folder)]) == 1
    assert "unknown certificate kind" in capsys.readouterr().out


def test_a_directory_without_certificates_is_an_input_error(tmp_path, capsys):
    assert main(["certify", str(tmp_path)]) == 2
    assert "no certificate" in capsys.readouterr().err


def test_a_file_that_is_not_a_certificate_is_never_replaced(tmp_path, capsys):
    folder = tmp_path / "mixed"
    folder.mkdir()
    mine = folder / "moves_only_when_clear.json"
    mine.write_text('{"my": "notes"}\n')
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--engine", "smt", "--property", "moves_only_when_clear",
                 "--certificate", str(folder)])
    assert code == 2
    assert "is not a btverify certificate" in capsys.readouterr().err
    assert mine.read_text() == '{"my": "notes"}\n'


def test_auto_writes_the_smt_certificate_of_what_the_explicit_engine_proved(tmp_path, capsys):
    """Under `auto` the explicit engine decides these properties; the smt engine's proof
    is then run for the certificate, and `certify` accepts every one written, while
    the report names the engine that decided."""
    folder = tmp_path / "auto"
    code = main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--engine", "auto", "--certificate", str(folder), "--timeout", "120"])
    assert code == 1
    report = capsys.readouterr().out
    assert "explicit (" in report and "states" in report
    written = sorted(p.stem for p in folder.glob("*.json"))
    assert "moves_only_when_clear" in written
    assert main(["certify", str(folder)]) == 0
    out = capsys.readouterr().out
    assert all(f"ACCEPTED  {name}" in out for name in written) and "REJECTED" not in out
