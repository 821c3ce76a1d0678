"""The large generated trees, stage by stage: where the time of a big tree goes.

    .venv/bin/python benchmarks/large_trees.py [--nodes 500,2000,8000] [--cpu S]
        [--memory GIB] [--source DIR]

For each size, `generated.large_tree` and its two-leaf safety query (`generated.two_leaves`)
run in a forked child, from loading the XML to the explicit engine's verdict. Each stage's
CPU time (the machine is shared: wall time would measure the other jobs) and the child's
peak RSS are printed as a Markdown table row. The child may use `--cpu` seconds of CPU
in all (then it is stopped and the row says so; the engine's own time limit, which is
wall-clock time, is set far beyond); its address space is capped at `--memory` GiB. `--source DIR` runs the btverify of another checkout
(a worktree of an older commit), for before/after figures in one session.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _use_source(source: str | None) -> None:
    root = source or str(HERE.parent)
    sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in str(f)]
    sys.path.insert(0, root)


def _stages(nodes: int, timeout: float, folder: Path, connection) -> dict:
    """The stages' figures; the row so far is sent after each stage, so that a child
    stopped in the search still reports its compilation."""
    from benchmarks import generated
    from btverify.compiler import compile_tree
    from btverify.engines import Limits, check
    from btverify.expand import expand
    from btverify.loader import load
    from btverify.spec.load import load as load_spec

    tree, spec = generated.large_tree(folder, nodes)
    row = {"instances": 0}
    start = time.process_time()
    instances = expand(load(str(tree)))
    row["instances"] = len(instances.nodes)
    loaded = time.process_time()
    compiled = compile_tree(instances, load_spec(str(spec)))
    row["compile"] = time.process_time() - loaded
    row["load"] = loaded - start
    connection.send(dict(row, verdict=f"stopped in the search at {timeout:.0f} s CPU"))
    searching = time.process_time()
    result = check(generated.two_leaves(compiled), Limits(timeout_s=100 * timeout),
                   engine="explicit")
    row["search"] = time.process_time() - searching
    row["total"] = time.process_time() - start
    row["verdict"] = result.verdict.value
    row["states"] = result.statistics.get("states", 0)
    return row


def _child(connection, nodes: int, timeout: float, memory: float, source: str | None,
           folder: str) -> None:
    limit = int(memory * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    resource.setrlimit(resource.RLIMIT_CPU, (int(timeout), int(timeout) + 5))
    _use_source(source)
    try:
        row = _stages(nodes, timeout, Path(folder), connection)
    except MemoryError:
        row = {"verdict": f"out of memory (> {memory:g} GiB)"}
    connection.send(row)
    connection.close()


def measure(nodes: int, timeout: float, memory: float, source: str | None,
            folder: str) -> dict:
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child,
                            args=(sender, nodes, timeout, memory, source, folder))
    child.start()
    sender.close()
    row = {"verdict": f"stopped at {timeout:.0f} s CPU"}
    while True:
        try:
            row.update(receiver.recv())
        except EOFError:  # the child ended: what it sent last is the answer
            break
    _, _, usage = os.wait4(child.pid, 0)
    row["mib"] = usage.ru_maxrss / 1024
    row["cpu"] = usage.ru_utime + usage.ru_stime
    return row


def line(nodes: int, row: dict) -> str:
    def seconds(key):
        return f"{row[key]:.2f}" if key in row else "-"
    return (f"| {nodes} | {row.get('instances', '-')} | {seconds('load')} | "
            f"{seconds('compile')} | {seconds('search')} | {seconds('total')} | "
            f"{row['cpu']:.2f} | {row['mib']:.0f} | {row['verdict']} | "
            f"{row.get('states', '-')} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nodes", default="500,2000,8000")
    parser.add_argument("--cpu", type=float, default=120.0, dest="timeout",
                        help="CPU seconds per size")
    parser.add_argument("--memory", type=float, default=3.0, help="GiB per child")
    parser.add_argument("--source", help="the checkout whose btverify to run")
    args = parser.parse_args()
    print("| nodes | instances | load s | compile s | search s | total s | child CPU s "
          "| peak RSS MiB | verdict | states |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        for nodes in (int(n) for n in args.nodes.split(",")):
            row = measure(nodes, args.timeout, args.memory, args.source, folder)
            print(line(nodes, row), flush=True)


if __name__ == "__main__":
    main()
