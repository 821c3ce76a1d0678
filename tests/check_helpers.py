"""Small trees and specs written to a temporary directory and checked end to end."""

from __future__ import annotations

from btverify.check import Options, verify


def tree_xml(body: str, extra: str = "") -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'  <BehaviorTree ID="Main">\n{body}\n  </BehaviorTree>\n{extra}</root>\n')


def check_files(tmp_path, body: str, spec: str, extra: str = "", **options):
    """`verify` on `body` (the main tree's content) and `spec` (TOML text)."""
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml(body, extra))
    toml = tmp_path / "spec.toml"
    toml.write_text(spec)
    return verify(str(tree), str(toml), Options(**options))


def verdicts(report) -> dict[str, str]:
    """Property and built-in check name -> verdict name."""
    return {r.name: r.verdict.value for r in report.verdicts}


def result(report, name: str):
    (found,) = [r for r in report.verdicts if r.name == name]
    return found
