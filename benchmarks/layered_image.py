"""The explicit engine's two ways of computing a state's successors, side by side.

    .venv/bin/python benchmarks/layered_image.py [--cpu S] [--only NAME,...]

For each case, `btverify.check.verify` with `--engine explicit` (every property, the
built-in checks and the vacuity probes, as `btverify check` runs them) in a forked
child, twice: *enumeration only* (the explicit engine as before the layered image:
`explicit._LAYERED_FROM = None`, every input valuation walked) and *automatic* (the
default: a core switches to the layered image, `btverify.ir.image`, once a state has
`_LAYERED_FROM` valuations). Each child gets `--cpu` seconds of CPU (beyond, it is
stopped and its row says so; the run's own time limit, wall-clock time, is set far
beyond, since the machine is shared). Printed: one Markdown row per case and way, CPU
seconds of the child (imports excluded), peak RSS, the verdicts, and the ratio of the
enumeration's CPU time to the automatic one's.
"""

from __future__ import annotations

import argparse
import multiprocessing
import resource
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
NAV2 = ROOT / "trees" / "nav2"
SPECS = ROOT / "properties" / "nav2"


def _cases(folder: Path) -> dict[str, tuple[Path, Path]]:
    from benchmarks import generated
    shapes = generated.shapes_copy(folder, 50, 8)
    return {
        "nav2 through-poses (main)": (
            NAV2 / "navigate_through_poses_w_replanning_and_recovery.xml",
            SPECS / "through_poses.toml"),
        "nav2 routing": (
            NAV2 / "navigate_w_routing_global_planning_and_control_w_recovery.xml",
            SPECS / "routing.toml"),
        "look_for_user @50 ms, actions 1..8 ticks": (
            shapes / "trees" / "look_for_user.xml",
            shapes / "properties" / "look_for_user.toml"),
    }


def _child(tree: Path, spec: Path, enumeration_only: bool, cpu: float, connection) -> None:
    from btverify.check import Options, verify
    from btverify.engines import explicit
    resource.setrlimit(resource.RLIMIT_CPU, (int(cpu) + 1, int(cpu) + 2))
    if enumeration_only:
        explicit._LAYERED_FROM = None
    start = time.process_time()
    report = verify(str(tree), str(spec), Options(engine="explicit", timeout_s=cpu * 100))
    verdicts: dict[str, int] = {}
    for result in report.results:
        verdicts[result.verdict.value] = verdicts.get(result.verdict.value, 0) + 1
    connection.send({"cpu": time.process_time() - start,
                     "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                     "verdicts": ", ".join(f"{n} {v}" for v, n in sorted(verdicts.items()))})


def _measure(tree: Path, spec: Path, enumeration_only: bool, cpu: float) -> dict:
    receiving, sending = multiprocessing.Pipe(duplex=False)
    child = multiprocessing.get_context("fork").Process(
        target=_child, args=(tree, spec, enumeration_only, cpu, sending))
    child.start()
    child.join()
    if receiving.poll():
        return receiving.recv()
    return {"cpu": cpu, "rss": 0.0, "verdicts": f"stopped at {cpu:.0f} s CPU", "stopped": True}


def more_of(row: dict) -> str:
    return "> " if row.get("stopped") else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", type=float, default=120.0)
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT))
    print("| case | successors | CPU s | peak RSS MiB | verdicts | enumeration / automatic |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for name, (tree, spec) in _cases(Path(folder)).items():
            if args.only and not any(part in name for part in args.only.split(",")):
                continue
            before = _measure(tree, spec, True, args.cpu)
            after = _measure(tree, spec, False, args.cpu)
            for way, row in (("enumeration only", before), ("automatic", after)):
                more = more_of(row)
                ratio = ""
                if way == "automatic" and not after.get("stopped"):
                    ratio = more_of(before) + f"{before['cpu'] / after['cpu']:.2f}"
                rss = f"{row['rss']:.0f}" if row["rss"] else "-"
                print(f"| {name} | {way} | {more}{row['cpu']:.2f} | {rss} | "
                      f"{row['verdicts']} | {ratio} |", flush=True)


if __name__ == "__main__":
    main()
