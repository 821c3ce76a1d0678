"""`btverify lint TREE.xml... [--format text|json|sarif] [--version 3|4] [--spec FILE]
[--models FILE] [--search-path DIR] [--ignore RULE] [--fail-on error|warning]`.

Lints each file (with its includes, palettes and search path) and prints every finding
that is not suppressed (`btverify.lint.suppress`: `--ignore`, `[tool.btverify] lint =
{ ignore = [...] }`, `<!-- btverify-lint: ignore RULE -->` in a file). Exit code 0 when
no finding is an error (with `--fail-on warning`: an error or a warning), 1 when one is,
2 when a file cannot be read at all (that file's problem is printed as a finding too,
so the other files are still linted and reported).
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from btverify.commands import sources

if TYPE_CHECKING:
    from btverify.errors import InputError
    from btverify.lint import Finding

HELP = "structural checks of behaviour-tree XML files (no spec needed)"

EXIT_CLEAN, EXIT_ERRORS, EXIT_UNREADABLE = 0, 1, 2
FAIL_ON = ("error", "warning")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trees", nargs="+", metavar="TREE.xml", help="files to lint")
    parser.add_argument("--format", choices=("text", "json", "sarif"), default="text",
                        help="output format (default: text)")
    parser.add_argument("--version", type=int, choices=(3, 4), dest="format_version",
                        help="read the files as this BT.CPP format, whatever they say")
    parser.add_argument("--spec", metavar="FILE",
                        help="a spec whose leaf models and initial blackboard lint may use")
    parser.add_argument("--base-dir", metavar="DIR",
                        help="SARIF file URIs are relative to DIR (default: the repository "
                             "root of the working directory, else of the first tree, "
                             "else the working directory)")
    parser.add_argument("--ignore", action="append", default=[], metavar="RULE",
                        help="suppress the findings of this rule (repeatable; also "
                             "[tool.btverify] lint = { ignore = [...] })")
    parser.add_argument("--fail-on", choices=FAIL_ON, default="error", dest="fail_on",
                        help="exit 1 when a finding is at least this severe "
                             "(default: error)")
    sources.add_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from btverify import lint as lint_rules
    from btverify.errors import InputError
    from btverify.lint import RULES
    from btverify.lint.suppress import checked, filtered
    from btverify.project import settings_for
    from btverify.loader import load
    from btverify.spec.load import load as load_spec

    environment = load_spec(args.spec) if args.spec else None
    ignore = checked(args.ignore, RULES, "--ignore")
    findings: list[Finding] = []
    unreadable = False
    for path in args.trees:
        try:
            document = load(path, force_version=args.format_version,
                            sources=sources.of(args, path))
        except InputError as error:
            unreadable = True
            findings.append(_unreadable(error, path))
            continue
        project = settings_for(path)
        everywhere = ignore | checked(project.lint_ignore, RULES,
                                      f"[tool.btverify] lint.ignore of {project.pyproject}")
        findings.extend(filtered(lint_rules.lint(document, environment), everywhere,
                                 document.files or (path,), RULES))
    sys.stdout.write(_render(args.format, findings, list(args.trees), args.base_dir))
    if unreadable:
        return EXIT_UNREADABLE
    failing = ("error",) if args.fail_on == "error" else ("error", "warning")
    return EXIT_ERRORS if any(f.severity in failing for f in findings) else EXIT_CLEAN


def _unreadable(error: InputError, path: str) -> Finding:
    from btverify.document import Location
    from btverify.lint import Finding

    location = error.location or Location(path, 1, 1)
    return Finding(location, "error", error.message, error.rule or "unreadable", error.hint)


def _render(output_format: str, findings: list[Finding], files: list[str],
            base_dir: str | None) -> str:
    from btverify import lint as lint_rules
    from btverify.lint.formats import render_json, render_sarif, render_text
    from btverify.report.sarif import default_base_dir

    if output_format == "json":
        return render_json(findings, files)
    if output_format == "sarif":
        return render_sarif(findings, files, lint_rules.RULES,
                            base_dir or default_base_dir(files))
    return render_text(findings, files)
