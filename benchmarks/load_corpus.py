"""Time and memory of loading (and expanding) every tree of a corpus.

    .venv/bin/python benchmarks/load_corpus.py [DIR ...]     (default: tests/corpus)

Every `*.xml` and `*.btproj` under each DIR is loaded with `btverify.loader.load`, and
its main tree (every tree when the file names none) expanded with
`btverify.expand.expand`. Reports how many files loaded, were rejected (by error rule)
or failed to expand, the total and the per-file maximum wall time, and peak memory two
ways: the largest tracemalloc peak of a single file (Python allocations, lxml's C heap
excluded) and the process's maximum resident set size (ru_maxrss, everything).
Tracemalloc slows Python down, so the times are measured in a first pass without it.
"""

from __future__ import annotations

import argparse
import collections
import resource
import sys
import time
import tracemalloc
from pathlib import Path

from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load


def files_of(directories: list[Path]) -> list[Path]:
    found = []
    for directory in directories:
        found.extend(p for p in directory.rglob("*") if p.suffix in (".xml", ".btproj"))
    return sorted(found)


def load_and_expand(path: Path, outcome: collections.Counter) -> None:
    try:
        document = load(path)
    except InputError as error:
        outcome[f"rejected ({error.rule})"] += 1
        return
    outcome["loaded"] += 1
    for tree_id in [document.main_tree] if document.main_tree else list(document.trees):
        try:
            expand(document, tree_id)
            outcome["trees expanded"] += 1
        except InputError as error:
            outcome[f"trees not expanded ({error.rule})"] += 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directories", nargs="*", type=Path,
                        default=[Path(__file__).parent.parent / "tests" / "corpus"])
    paths = files_of(parser.parse_args().directories)

    outcome: collections.Counter = collections.Counter()
    slowest = (0.0, None)
    start = time.perf_counter()
    for path in paths:
        began = time.perf_counter()
        load_and_expand(path, outcome)
        slowest = max(slowest, (time.perf_counter() - began, path))
    total = time.perf_counter() - start

    peak = (0, None)
    tracemalloc.start()
    for path in paths:
        tracemalloc.reset_peak()
        load_and_expand(path, collections.Counter())
        peak = max(peak, (tracemalloc.get_traced_memory()[1], path))
    tracemalloc.stop()
    rss_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss

    print(f"files: {len(paths)}")
    for key, count in sorted(outcome.items()):
        print(f"  {key}: {count}")
    print(f"total time: {total:.2f} s ({1000 * total / max(len(paths), 1):.1f} ms per file)")
    print(f"slowest file: {1000 * slowest[0]:.0f} ms  {slowest[1]}")
    print(f"largest tracemalloc peak: {peak[0] / 2**20:.1f} MiB  {peak[1]}")
    print(f"ru_maxrss: {rss_kib / 1024:.1f} MiB")
    print(f"python {sys.version.split()[0]}")


if __name__ == "__main__":
    main()
