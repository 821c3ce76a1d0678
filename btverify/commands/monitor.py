"""`btverify monitor LOG --spec FILE [--tree TREE.xml] [--topic NAME] [--tick-ms N]
[--format text|json]`: check the spec's properties on a recorded run
(`btverify.monitor`): a BehaviorTree.CPP FileLogger2 `.btlog`, or a rosbag2 (directory,
`.mcap`, `.db3`) with Nav2's behavior_tree_log topic.

Exit codes: 0 no monitored property fails in the log, 1 one does, 2 bad input, 4
internal error. Properties a log cannot show are listed with the reason.
"""

from __future__ import annotations

import argparse
import json
import sys

HELP = "runtime verification: check the spec's properties on a recorded run"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", metavar="LOG", help="a .btlog file or a rosbag2")
    parser.add_argument("--spec", metavar="FILE", required=True, help="the spec")
    parser.add_argument("--tree", metavar="TREE.xml",
                        help="the tree that ran (default: the spec's `tree`, else the XML "
                             "a .btlog stores)")
    parser.add_argument("--topic", default="/behavior_tree_log",
                        help="the rosbag2 topic (default: /behavior_tree_log)")
    parser.add_argument("--tick-ms", type=_positive_int, metavar="N",
                        help="the period the tree was ticked at (default: the spec's "
                             "tick_period_ms)")
    parser.add_argument("--format", choices=("text", "json"), default="text")


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number of milliseconds: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError("must be a positive number of milliseconds")
    return value


def run(args: argparse.Namespace) -> int:
    from btverify.monitor import monitor

    report = monitor(args.log, args.spec, args.tree, args.topic, args.tick_ms)
    sys.stdout.write(render_json(report) if args.format == "json" else render_text(report))
    return report.exit_code


def render_text(report) -> str:
    lines = [f"btverify monitor report: {report.log} ({report.format}, {report.ticks} ticks "
             f"of {report.period_ms} ms; tree {report.tree}, spec {report.spec})", ""]
    for r in report.results:
        if r.reason:
            lines.append(f"{'UNMONITORED':<12}{r.name}: {r.reason}")
        elif r.violated_at:
            lines.append(f"{'VIOLATED':<12}{r.name}  at tick {r.violated_at}")
        else:
            lines.append(f"{'HOLDS':<12}{r.name}  in all {report.ticks} ticks of the log")
    for r in report.results:
        if r.violated_at:
            lines += ["", f"{r.name}: {r.location}: {r.formula}",
                      f"violated in the log at tick {r.violated_at}", r.timeline]
    counts = [sum(1 for r in report.results if not r.reason and not r.violated_at),
              sum(1 for r in report.results if r.violated_at),
              sum(1 for r in report.results if r.reason)]
    lines += ["", f"{counts[0]} hold, {counts[1]} violated, {counts[2]} not monitorable"]
    return "\n".join(lines) + "\n"


def render_json(report) -> str:
    return json.dumps({
        "format": "btverify-monitor", "version": 1, "log": report.log,
        "log_format": report.format, "tree": report.tree, "spec": report.spec,
        "ticks": report.ticks, "tick_ms": report.period_ms, "exit_code": report.exit_code,
        "properties": [{"name": r.name, "formula": r.formula, "file": r.location.file,
                        "line": r.location.line, "violated_at": r.violated_at,
                        "monitorable": not r.reason, "reason": r.reason}
                       for r in report.results]}, indent=1) + "\n"
