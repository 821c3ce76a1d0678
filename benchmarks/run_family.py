"""Time the explicit engine on the benchmark family (see `family.py`).

    .venv/bin/python benchmarks/run_family.py [--n 1,2,4,...] [--k 0,4,8,12] [--readme]

For each cell (N, K) and each property it loads and compiles the tree, builds the
query, and checks it; it prints a markdown table: verdict, states, transitions, states
per second of search, bytes per state (the encoding of one state), the seconds to
compile the tree, and the seconds to the verdict (load + compile + slice + code
generation + search + counterexample), as wall-clock and as CPU time of this process
(the machine is shared: CPU time is what contention does not inflate). The last column
is the cell's wall time over the N=1 cell of the same K and property, when that cell is
part of the run. `--readme` also writes the table, the command and the machine into the
"Model checking" section of benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.family import write  # noqa: E402
from btverify.compiler import compile_tree  # noqa: E402
from btverify.engines import Automaton, BuchiQuery, SafetyQuery, check  # noqa: E402
from btverify.expand import expand  # noqa: E402
from btverify.ir.expr import BOOL  # noqa: E402
from btverify.ir.system import StateVar  # noqa: E402
from btverify.loader import load  # noqa: E402
from btverify.spec.load import load as load_spec  # noqa: E402

ACTIONS = ("undock", "dock")


def safety_query(comp) -> SafetyQuery:
    """G ((Y navigating) && face -> !navigating): a monitor remembers Y navigating."""
    m = comp.manager
    nav, face = comp.world("navigating"), comp.sensor("face")
    was = m.var("monitor.premise", BOOL)
    monitor = (StateVar("monitor.premise", BOOL, "navigating in the previous tick"),)
    bad = m.and_(was, face, nav)
    return SafetyQuery(comp.observing(comp.needed_by([bad])).system, bad, monitor,
                       {"monitor.premise": m.FALSE}, {"monitor.premise": nav})


def liveness_query(comp, n: int) -> BuchiQuery:
    """The negation of F(face_found | docked again) under fairness G F !running(a): an
    automaton that waits for the robot to leave the dock, then accepts the runs that
    never reach the goal; the fairness assumptions are the query's fairness
    expressions (one per action, as NuSMV's JUSTICE)."""
    m = comp.manager
    goal = m.or_(comp.world("face_found"), comp.world("docked"))
    names = list(ACTIONS) + [f"goto_{i}" for i in range(1, n + 1)]
    idle = tuple(m.not_(m.eq(comp.status(inst), m.const("RUNNING", comp.status(inst).sort)))
                 for inst in (comp.resolve_node(x) for x in names))
    edges = (("docked", comp.world("docked"), "docked"),
             ("docked", m.not_(comp.world("docked")), "away"),
             ("away", m.not_(goal), "away"))
    automaton = Automaton(("docked", "away"), ("docked",), edges, (frozenset({"away"}),))
    return BuchiQuery(comp.system, automaton, idle)


def run_cell(directory: Path, n: int, k: int) -> list[dict]:
    tree_path, spec_path = write(directory, n, k)
    rows = []
    for prop in ("safety", "liveness"):
        start, cpu = time.perf_counter(), time.process_time()
        comp = compile_tree(expand(load(str(tree_path))), load_spec(str(spec_path)))
        query = safety_query(comp) if prop == "safety" else liveness_query(comp, n)
        compiled_at = time.perf_counter()
        result = check(query, engine="explicit")
        rows.append(dict(n=n, k=k, prop=prop, verdict=result.verdict.value,
                         states=result.statistics["states"],
                         transitions=result.statistics["transitions"],
                         rate=result.statistics["states"] / max(result.seconds, 1e-9),
                         bytes=result.statistics["bytes per state"],
                         compile=compiled_at - start,
                         total=time.perf_counter() - start, cpu=time.process_time() - cpu))
    return rows


HEADER = ("| N | K | property | verdict | states | transitions | states/s | bytes/state "
          "| compile s | verdict s | verdict CPU s | × N=1 |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|")


def row_text(r: dict, base: dict | None) -> str:
    ratio = f"{r['total'] / base['total']:.1f}" if base else "-"
    return (f"| {r['n']} | {r['k']} | {r['prop']} | {r['verdict']} | {r['states']} | "
            f"{r['transitions']} | {r['rate']:.0f} | {r['bytes']:.0f} | {r['compile']:.2f} | "
            f"{r['total']:.2f} | {r['cpu']:.2f} | {ratio} |")


def machine() -> str:
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    return (f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
            f"Python {platform.python_version()}, load average at the end {load}")


def write_readme(command: str, table: str) -> None:
    readme = Path(__file__).resolve().parent / "README.md"
    text = readme.read_text()
    begin, end = "<!-- family table -->", "<!-- end family table -->"
    block = (f"{begin}\n    {command}\n\nMachine: {machine()}.\n\n{table}\n{end}")
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{readme}: no {begin} ... {end} block to replace")
    readme.write_text(pattern.sub(lambda _: block, text))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", default="1,2,4,8,16,32,64,128")
    parser.add_argument("--k", default="0,4,8,12")
    parser.add_argument("--readme", action="store_true",
                        help="write the table into benchmarks/README.md")
    args = parser.parse_args()
    lines = [HEADER]
    print(HEADER, flush=True)
    base: dict[tuple[int, str], dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k in (int(x) for x in args.k.split(",")):
            for n in (int(x) for x in args.n.split(",")):
                for r in run_cell(Path(tmp), n, k):
                    if n == 1:
                        base[k, r["prop"]] = r
                    lines.append(row_text(r, base.get((k, r["prop"]))))
                    print(lines[-1], flush=True)
    if args.readme:
        command = (".venv/bin/python benchmarks/run_family.py "
                   f"--n {args.n} --k {args.k} --readme")
        write_readme(command, "\n".join(lines))


if __name__ == "__main__":
    main()
