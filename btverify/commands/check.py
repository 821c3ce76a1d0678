"""`btverify check [TREE.xml|DIR]... [--spec FILE] [--property NAME]... [--engine
auto|explicit|smt] [--format FORMAT] [--output FILE] [--base-dir DIR] [--trace-dir DIR]
[--certificate DIR]
[--max-states N] [--main-tree ID] [--no-builtin-checks] [--tick-mode MODE]
[--fail-on vacuous] [--coverage] [--jobs N] [--cache-dir DIR | --no-cache]`: prove or
refute the properties of specs on trees (`btverify.check.verify`, many trees through
`btverify.batch`).

No tree named: the `trees` of `[tool.btverify]` in pyproject.toml. Several trees are
checked in parallel and reported together; the exit code is the worst of the trees':
0 every property holds, 1 one is violated, 3 none violated but one is undecided (a limit
was reached; with `--fail-on vacuous`, 1 also when one holds vacuously), 2 bad input,
4 internal error. `--format` choices come from the renderer registry (`btverify.report.formats`). The checker is imported when the command runs, so
that building the command line stays cheap.
"""

from __future__ import annotations

import argparse
import sys

HELP = "check the properties of a spec on behaviour trees"
DEFAULT_CACHE = ".btverify-cache"
TICK_MODES = ("exactly-once", "once", "while-running")
from btverify.commands import sources


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from btverify.engines import registry
    from btverify.report.formats import FORMATS

    parser.add_argument("trees", nargs="*", metavar="TREE.xml|DIR",
                        help="trees, or folders of trees, to check (default: the `trees` "
                             "of [tool.btverify] in pyproject.toml)")
    parser.add_argument("--spec", metavar="FILE",
                        help="the spec (default: [tool.btverify] in pyproject.toml, "
                             "else properties/<tree stem>.toml)")
    parser.add_argument("--property", action="append", dest="properties", default=[],
                        metavar="NAME", help="check only this property (repeatable)")
    parser.add_argument("--engine", choices=registry.names(), default=registry.DEFAULT,
                        help="; ".join(f"{e.name}: {e.summary}" for e in registry.ENGINES)
                        + f" (default: {registry.DEFAULT})")
    parser.add_argument("--format", choices=tuple(FORMATS), default="text",
                        help="report format: " + "; ".join(
                            f"{f.name}: {f.summary}" for f in FORMATS.values()))
    parser.add_argument("--output", metavar="FILE",
                        help="write the report here (only replacing a previous report)")
    parser.add_argument("--base-dir", metavar="DIR",
                        help="file URIs of sarif and junit reports are relative to DIR "
                             "(default: the repository root of the working directory, else "
                             "of the first tree, else the working directory)")
    parser.add_argument("--trace-dir", metavar="DIR",
                        help="write each counterexample as DIR/<property>.json "
                             "(several trees: DIR/<tree>/<property>.json)")
    parser.add_argument("--certificate", metavar="DIR",
                        help="write a proof certificate (SMT-LIB 2) for each property "
                             "the smt engine proves, for btverify certify DIR")
    parser.add_argument("--max-states", type=_positive_int, metavar="N",
                        help="explore at most N states per property (then UNKNOWN)")
    parser.add_argument("--no-builtin-checks", action="store_false", dest="builtin_checks",
                        help="leave out the built-in checks never_throws and "
                             "stays_in_range")
    parser.add_argument("--tick-mode", choices=TICK_MODES, default="exactly-once",
                        help="the application's tick loop: tickExactlyOnce() (verified), "
                             "tickOnce() or tickWhileRunning() (refused: they re-tick "
                             "within one call)")
    parser.add_argument("--main-tree", metavar="ID",
                        help="the BehaviorTree ID to check (default: the spec's "
                             "main_tree, else the file's main tree)")
    parser.add_argument("--jobs", type=_positive_int, metavar="N",
                        help="check at most N trees at once (default: the machine's cores)")
    parser.add_argument("--cache-dir", metavar="DIR",
                        help=f"where results are cached by content (default: "
                             f"{DEFAULT_CACHE} when several trees are checked)")
    parser.add_argument("--no-cache", action="store_true", help="neither read nor write "
                                                                "the cache")
    parser.add_argument("--fail-on", action="append", choices=("vacuous",), default=[],
                        help="exit 1 also when a property holds vacuously")
    parser.add_argument("--coverage", action="store_true",
                        help="also report what no run reaches: nodes never ticked, never "
                             "RUNNING/SUCCESS/FAILURE, branches a Parallel never ticks "
                             "again, entries never written")
    sources.add_arguments(parser)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive integer")
    return value


def run(args: argparse.Namespace) -> int:
    from btverify import report as reports
    from btverify.batch import check_all, targets
    from btverify.check import Options
    from btverify.errors import InputError
    from btverify.progress import Progress
    from btverify.report.sarif import default_base_dir
    from btverify.userfile import check_output_dir, check_output_file

    if args.output:
        check_output_file(args.output, "--output")
        reports.check_output(args.output)
    options = Options(properties=tuple(args.properties), engine=args.engine,
                      max_states=args.max_states, timeout_s=args.timeout,
                      main_tree=args.main_tree, trace_dir=args.trace_dir,
                      builtin_checks=args.builtin_checks, tick_mode=args.tick_mode,
                      fail_on=tuple(args.fail_on), coverage=args.coverage,
                      certificate_dir=args.certificate, models=tuple(args.models),
                      search_path=tuple(args.search_path))
    if args.trace_dir:
        check_output_dir(args.trace_dir, "--trace-dir", what="the trace directory")
    plan = targets(list(args.trees), args.spec, tuple(args.properties))
    if not plan.jobs:
        raise InputError("no tree to check: " + (
            f"none of the {len(plan.skipped)} XML files found has a spec"
            if plan.skipped else "the folders named hold no XML file"),
            hint="a tree needs a spec: --spec FILE, [tool.btverify] specs, or "
                 "properties/<tree stem>.toml")
    cached = not args.no_cache and (args.cache_dir or len(plan.jobs) > 1 or not args.trees)
    cache_dir = (args.cache_dir or DEFAULT_CACHE) if cached else None
    run_report = check_all(plan, options, args.jobs, cache_dir, Progress.for_stream(),
                           getattr(args, "budget", None))
    if len(plan.jobs) == 1 and run_report.failures:
        failure = run_report.failures[0]
        raise InputError(failure.message, failure.location, hint=failure.hint,
                         rule=failure.rule)
    render_options = reports.RenderOptions(
        base_dir=args.base_dir or default_base_dir(args.trees))
    content = reports.renderer(args.format).render(run_report, render_options)
    if args.output:
        reports.write(content, args.output)
    else:
        sys.stdout.write(content)
    return run_report.exit_code
