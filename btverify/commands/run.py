"""`btverify run TREE.xml --scenario S.json [--ticks N] [--format text|json]`.

Runs a scenario (docs/semantics/FORMAT.md) on the reference executor, which ticks
as BehaviorTree.CPP 4.8.2 does. `--format json` writes the trace in exactly the golden
traces' format, so it can be compared with the real engine's; `text` (the default) is a
per-tick table: the root result, the events in order, and the statuses and blackboard
entries that changed. Exit code 0 when the run completed, 1 when the engine threw
(while building the tree or during a tick), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import sys

from btverify.commands import sources

HELP = "run a tree on the reference executor with a scripted scenario"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", metavar="TREE.xml", help="the behaviour tree to run")
    parser.add_argument("--scenario", required=True, metavar="S.json",
                        help="leaves, blackboard and tick schedule (conformance format)")
    parser.add_argument("--ticks", type=_tick_count, metavar="N",
                        help="number of steps (default: the scenario's `ticks`)")
    parser.add_argument("--format", choices=("text", "json"), default="text",
                        help="json: the conformance trace format; text: a table")
    sources.add_arguments(parser)


def _tick_count(text: str) -> int:
    from btverify.scenario import MAX_TICKS

    value = int(text)
    if not 0 <= value <= MAX_TICKS:
        raise argparse.ArgumentTypeError(f"must be between 0 and {MAX_TICKS}")
    return value


def run(args: argparse.Namespace) -> int:
    from btverify.scenario import load_scenario, run_scenario

    scenario = load_scenario(args.scenario)
    trace = run_scenario(args.tree, scenario, ticks=args.ticks,
                         sources=sources.of(args, args.tree))
    if args.format == "json":
        sys.stdout.write(json.dumps(trace, indent=1, ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(text_table(trace))
    failed = "error" in trace or any("error" in tick for tick in trace.get("ticks", ()))
    return 1 if failed else 0


def text_table(trace: dict) -> str:
    """The trace for a person: one block per step."""
    lines = [f"{trace['tree_file']} with {trace['scenario_file']} "
             f"({trace['tick_mode']} ticks)"]
    if "error" in trace:
        error = trace["error"]
        where = f" (at {error['location']})" if "location" in error else ""
        lines.append(f"the tree could not be built: {error['message']}{where}")
        return "\n".join(lines) + "\n"
    previous_status = {node["key"]: "IDLE" for node in trace["nodes"]}
    previous_board = dict(trace["initial_blackboard"])
    steps = list(trace["ticks"])
    if "halt" in trace:
        steps.append(dict(trace["halt"], tick="halt", root=None))
    for step in steps:
        root = step.get("root") or "-"
        lines.append("")
        lines.append(f"tick {step['tick']}: root {root}")
        for event in step.get("events_before_tick", ()):
            lines.append(f"  (between ticks) {event}")
        for event in step["events"]:
            lines.append(f"  {event}")
        if "error" in step:
            message = step["error"]["message"].replace("\n", " / ")
            lines.append(f"  ERROR {step['error']['type']}: {message}")
        changed = {key: status for key, status in step["status"].items()
                   if previous_status.get(key) != status}
        if changed:
            width = max(len(key) for key in changed)
            lines.append("  statuses now:")
            lines.extend(f"    {key:<{width}}  {status}" for key, status in changed.items())
        board = {key: value for key, value in step["blackboard"].items()
                 if previous_board.get(key, object()) != value}
        gone = sorted(set(previous_board) - set(step["blackboard"]))
        if board or gone:
            lines.append("  blackboard: " + ", ".join(
                [f"{key}={json.dumps(value)}" for key, value in board.items()]
                + [f"{key} unset" for key in gone]))
        previous_status, previous_board = step["status"], step["blackboard"]
    return "\n".join(lines) + "\n"
