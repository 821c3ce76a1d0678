"""Both engines side by side on the engine benchmarks (one run, same machine).

    .venv/bin/python benchmarks/run_engines.py [--timeout S] [--only SET,...] [--readme]

Sets: `family` (benchmarks/family.py, N = 8 and 64, K = 4), `gated` (benchmarks/gated.py:
every sensor gates a step and the property reads them all, K = 4 .. 24 at N = 8 and
N = 64, and `deep`, violated at depth 25 at N = 24), `counters` (Repeat num_cycles and a
Timeout at 20 Hz around the patrol), `shapes` (the SHAPES trees, every property, at 500,
100 and 50 ms), `large` (generated Sequence/Fallback trees). Each cell runs in a forked
child from loading the XML to the verdict (counterexamples rebuilt and, for `shapes`,
replayed), with `--timeout` seconds per engine and query; the table gives the verdict,
what the engine counted (states for explicit; depth, k, diameter or PDR frames for smt),
the wall time, the child's CPU time (user + system: what the load of a shared
machine does not inflate) and its peak RSS (imports included, about 60 MiB). `--readme`
writes the table into benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import re
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks import family, gated, generated  # noqa: E402
from benchmarks.run_family import liveness_query, machine, safety_query  # noqa: E402

ENGINES = ("explicit", "smt", "auto")


def _compiled(tree, spec):
    from btverify.compiler import compile_tree
    from btverify.expand import expand
    from btverify.loader import load
    from btverify.spec.load import load as load_spec
    return compile_tree(expand(load(str(tree))), load_spec(str(spec)))


def _query_cell(make, engine: str, timeout: float) -> dict:
    from btverify.engines import Limits, check
    query = make()
    result = check(query, Limits(timeout_s=timeout), engine=engine)
    return {"verdict": result.verdict.value, "how": _how(result)}


def _how(result) -> str:
    stats = result.statistics
    if result.engine == "explicit" or "states" in stats:
        return f"{result.engine}: {stats.get('states', 0)} states"
    shown = ", ".join(f"{k} {stats[k]}" for k in ("reachable", "depth", "k", "diameter",
                                                  "frames")
                      if k in stats)
    return f"{result.engine} {result.method}: {shown}"


def _verify_cell(tree: Path, spec: Path, engine: str, timeout: float) -> dict:
    from btverify.check import Options, verify
    report = verify(str(tree), str(spec), Options(engine=engine, timeout_s=timeout))
    counts = {}
    for r in report.results:
        counts[r.verdict.value] = counts.get(r.verdict.value, 0) + 1
    deciders = sorted({r.engine.split(" ")[0] for r in report.results})
    return {"verdict": ", ".join(f"{n} {v}" for v, n in sorted(counts.items())),
            "how": f"{len(report.results)} properties, by {'/'.join(deciders)}"}


def _child(connection, job) -> None:
    started = time.perf_counter()
    cpu = time.process_time()
    try:
        row = job()
    except Exception as error:  # reported in the table
        row = {"verdict": "ERROR", "how": f"{type(error).__name__}: {error}"[:80]}
    row["seconds"] = time.perf_counter() - started
    row["cpu"] = time.process_time() - cpu
    connection.send(row)
    connection.close()


def measure(job, hard_limit: float) -> dict:
    """Run `job` in a forked child: its row, wall time and peak RSS (MiB)."""
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(sender, job))
    child.start()
    sender.close()
    row = None
    if receiver.poll(hard_limit):
        row = receiver.recv()
    else:
        child.kill()
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = status
    if row is None:
        row = {"verdict": "KILLED", "how": f"past {hard_limit:.0f} s", "seconds": hard_limit,
               "cpu": float("nan")}
    row["mib"] = usage.ru_maxrss / 1024
    row["cpu"] = usage.ru_utime + usage.ru_stime
    return row


def cells(timeout: float, sets: set[str], tmp: Path):
    """(set, case, engine, job) for every cell of the selected sets."""
    def query(tree_spec, build):
        return lambda: _compiled(*tree_spec), build

    if "family" in sets:
        for n in (8, 64):
            paths = family.write(tmp, n, 4)
            for name, build in (("safety", safety_query),
                                ("liveness", lambda c, n=n: liveness_query(c, n))):
                yield "family", f"N={n} K=4 {name}", paths, build
    if "gated" in sets:
        for n, ks in ((8, (4, 8, 12, 16, 20, 24)), (64, (4, 8, 12, 16, 24))):
            for k in ks:
                paths = gated.write(tmp, n, k)
                yield "gated", f"N={n} K={k} gated", paths, \
                    lambda c, n=n, k=k: gated.queries(c, n, k)["gated"]
        paths = gated.write(tmp, 24, 8)
        yield "gated", "N=24 K=8 deep", paths, lambda c: gated.queries(c, 24, 8)["deep"]
    if "counters" in sets:
        for kind, sizes in (("repeat", (10, 100, 1000, 10000)), ("timeout", (1, 30, 600))):
            for size in sizes:
                paths = generated.counter_member(tmp, kind, size)
                label = f"Repeat {size}" if kind == "repeat" else f"Timeout {size} s @20 Hz"
                yield "counters", label, paths, safety_query
    if "large" in sets:
        for nodes in (500, 2000, 8000):
            paths = generated.large_tree(tmp, nodes)
            yield "large", f"{nodes} nodes", paths, generated.two_leaves


def run(timeout: float, sets: set[str], engines, cases: list[str] = ()) -> list[str]:
    lines = ["| set | case | engine | verdict | how | s | CPU s | MiB |",
             "|---|---|---|---|---|---|---|---|"]
    print("\n".join(lines), flush=True)
    hard = 2 * timeout + 60
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        for set_name, case, paths, build in cells(timeout, sets, tmp):
            if cases and not any(c == case for c in cases):
                continue
            for engine in engines:
                job = (lambda p=paths, b=build, e=engine:
                       _query_cell(lambda: b(_compiled(*p)), e, timeout))
                lines.append(_line(set_name, case, engine, measure(job, hard)))
                print(lines[-1], flush=True)
        if "shapes" in sets:
            for period, longest in ((500, 2), (100, 4), (50, 8)):
                root = generated.shapes_copy(tmp, period, longest)
                for tree in ("look_for_user", "idle"):
                    paths = (root / "trees" / f"{tree}.xml",
                             root / "properties" / f"{tree}.toml")
                    for engine in engines:
                        job = (lambda p=paths, e=engine: _verify_cell(*p, e, timeout))
                        case = f"{tree} @{period} ms, actions 1..{longest} ticks"
                        lines.append(_line("shapes", case, engine, measure(job, hard * 12)))
                        print(lines[-1], flush=True)
    return lines


def _line(set_name: str, case: str, engine: str, row: dict) -> str:
    return (f"| {set_name} | {case} | {engine} | {row['verdict']} | {row['how']} | "
            f"{row['seconds']:.2f} | {row.get('cpu', 0):.2f} | {row['mib']:.0f} |")


def write_readme(command: str, table: str) -> None:
    readme = Path(__file__).resolve().parent / "README.md"
    text = readme.read_text()
    begin, end = "<!-- engines table -->", "<!-- end engines table -->"
    block = f"{begin}\n    {command}\n\nMachine: {machine()}.\n\n{table}\n{end}"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{readme}: no {begin} ... {end} block to replace")
    readme.write_text(pattern.sub(lambda _: block, text))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--only", default="family,gated,counters,large,shapes")
    parser.add_argument("--engines", default=",".join(ENGINES))
    parser.add_argument("--cases", default="",
                        help="only these cases (their labels, separated by ';')")
    parser.add_argument("--readme", action="store_true")
    args = parser.parse_args()
    cases = [c for c in args.cases.split(";") if c]
    lines = run(args.timeout, set(args.only.split(",")), args.engines.split(","), cases)
    if args.readme:
        command = (f".venv/bin/python benchmarks/run_engines.py --timeout {args.timeout:g} "
                   f"--only {args.only} --engines {args.engines} --readme")
        write_readme(command, "\n".join(lines))


if __name__ == "__main__":
    main()
