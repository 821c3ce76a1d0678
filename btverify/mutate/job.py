"""Checking one mutant against the spec: the unit of work of a mutation campaign.

`check_mutant(job) -> Outcome` is a plain function of picklable frozen values, so that
it runs the same in this process, in a local worker process, or on a Dask worker. It
copies the tree's files into a fresh temporary directory (keeping their relative
layout, so includes resolve), writes the mutated file there, runs `btverify.check.verify`
on the copy with every property of the spec, and removes the copy. The user's files are
only read. The spec is read where it is: a worker must see the same paths (one machine,
or a shared file system).

Outcome status:

* `killed`: some property or built-in check (`btverify.builtin_checks`: the mutant
  makes the tree throw, or leave an entry's range) is VIOLATED (`killed_by` lists them):
  `btverify check` fails on it;
* `survived`: every property HOLDS, and the mutant is not shown equivalent;
* `equivalent`: every property HOLDS and the mutant is bisimilar to the original
  (`btverify.mutate.equivalence`);
* `unknown`: none violated, but a limit left some property UNKNOWN (or stopped the
  check before the properties were compiled: `message` says which limit);
* `invalid`: the mutant is not a tree btverify accepts (an `InputError`, e.g. a
  SubTree left without a port its model requires), reported with its message and not
  scored. A node the mutant removed is not an error of a property that names it: the
  property sees it as a node never ticked (`check.Options.absent_nodes`);
* `error`: btverify failed on the mutant (an internal error: a bug of ours), reported
  with its message and not scored.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import threading
import time
from dataclasses import dataclass

from btverify.check import Options, verify
from btverify.engines import Verdict
from btverify.errors import InputError
from btverify.limits import LimitReached
from btverify.mutate.operators import Mutant

STATUSES = ("killed", "survived", "equivalent", "unknown", "invalid", "error")


@dataclass(frozen=True)
class Job:
    tree: str
    spec: str
    files: tuple[str, ...]
    mutant: Mutant
    main_tree: str | None = None
    max_states: int | None = None
    timeout_s: float | None = None
    equivalence: bool = True


@dataclass(frozen=True)
class Outcome:
    mutant: str
    status: str
    killed_by: tuple[str, ...] = ()
    unknown: tuple[str, ...] = ()
    message: str = ""
    seconds: float = 0.0


def check_mutant(job: Job) -> Outcome:
    """Check `job.mutant` (see the module docstring); runs on a large stack, as the
    command line does, so that deep trees compile."""
    from btverify.cli import RECURSION_LIMIT, STACK_BYTES

    outcome: list[Outcome] = []
    errors: list[BaseException] = []

    def work():
        try:
            outcome.append(_check(job))
        except BaseException as error:  # re-raised in the caller's thread
            errors.append(error)

    previous_stack = threading.stack_size(STACK_BYTES)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), RECURSION_LIMIT))
    try:
        worker = threading.Thread(target=work, name="btverify-mutant")
        worker.start()
        worker.join()
    finally:
        threading.stack_size(previous_stack)
    if errors:
        raise errors[0]
    return outcome[0]


def _check(job: Job) -> Outcome:
    started = time.perf_counter()
    try:
        return _verdict(job, started)
    except InputError:
        raise
    except LimitReached as reached:
        return Outcome(job.mutant.id, "unknown", message=str(reached),
                       seconds=time.perf_counter() - started)
    except Exception as error:  # a bug of ours: one mutant's, reported with it
        return Outcome(job.mutant.id, "error", message=f"{type(error).__name__}: {error}",
                       seconds=time.perf_counter() - started)


def _verdict(job: Job, started: float) -> Outcome:
    directory = tempfile.mkdtemp(prefix="btverify-mutant-")
    try:
        tree = _copy(job, directory)
        copies = [os.path.join(directory, os.path.relpath(os.path.abspath(f), _base(job)))
                  for f in job.files]
        copied = _sources(tree, copies)
        try:
            absent = _node_names(job.tree, list(job.files), job) - \
                _node_names(tree, copies, job)
            report = verify(tree, job.spec, Options(main_tree=job.main_tree,
                                                    max_states=job.max_states,
                                                    timeout_s=job.timeout_s, vacuity=False,
                                                    models=copied.models,
                                                    search_path=copied.search_path,
                                                    absent_nodes=tuple(sorted(absent))))
        except InputError as error:
            return Outcome(job.mutant.id, "invalid", message=error.message,
                           seconds=time.perf_counter() - started)
        killed = tuple(r.name for r in report.verdicts if r.verdict is Verdict.VIOLATED)
        unknown = tuple(r.name for r in report.verdicts if r.verdict is Verdict.UNKNOWN)
        if killed:
            status = "killed"
        elif unknown:
            status = "unknown"
        elif job.equivalence and _equivalent(job, tree, copies):
            status = "equivalent"
        else:
            status = "survived"
        return Outcome(job.mutant.id, status, killed, unknown,
                       seconds=time.perf_counter() - started)
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def _copy(job: Job, directory: str) -> str:
    """Copy the tree's files into `directory`, the mutated one changed; returns the
    path of the copied main file."""
    base = _base(job)
    for path in job.files:
        target = os.path.join(directory, os.path.relpath(os.path.abspath(path), base))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        if os.path.abspath(path) == os.path.abspath(job.mutant.file):
            with open(target, "w", encoding="utf-8") as handle:
                handle.write(job.mutant.text)
        else:
            shutil.copyfile(path, target)
    return os.path.join(directory, os.path.relpath(os.path.abspath(job.tree), base))


def _base(job: Job) -> str:
    return os.path.commonpath([os.path.dirname(os.path.abspath(f)) for f in job.files])


def _sources(tree: str, files: list[str]):
    """The palettes and search path that load `tree` from `files` (its copies)."""
    from btverify.loader import recorded_sources

    return recorded_sources([f for f in files if os.path.abspath(f) != os.path.abspath(tree)])


_ORIGINALS: dict = {}
"""(tree, spec, main tree) -> the original's observed graph, once per process."""


def _equivalent(job: Job, mutant_tree: str, copies: list[str]) -> bool:
    from btverify.mutate.equivalence import bisimilar, graph

    key = (os.path.abspath(job.tree), os.path.abspath(job.spec), job.main_tree)
    if key not in _ORIGINALS:
        _ORIGINALS[key] = graph(_compiled(job.tree, list(job.files), job))
    original = _ORIGINALS[key]
    mutant = graph(_compiled(mutant_tree, copies, job))
    return original is not None and mutant is not None and bisimilar(original, mutant)


def _node_names(tree: str, files: list[str], job: Job) -> frozenset[str]:
    """The `name` and display names of the nodes of `tree`: those of the original the
    mutant lacks are the nodes it removed, which its properties see as never ticked.
    Paths are left out: they hold uids, which a mutant may renumber, so a path the
    mutant lacks may still name a node (the mutant is then invalid, the safe side)."""
    return frozenset(text for inst in _expanded(tree, files, job).nodes
                     for text in (inst.node.name, inst.name) if text)


def _expanded(tree: str, files: list[str], job: Job):
    from btverify.custom_nodes import with_custom_semantics
    from btverify.expand import expand
    from btverify.loader import load
    from btverify.spec.load import load as load_spec

    env = load_spec(job.spec)
    return with_custom_semantics(expand(load(tree, sources=_sources(tree, files)),
                                        job.main_tree or env.main_tree), env)


def _compiled(tree: str, files: list[str], job: Job):
    """The compiled `tree`, read from `files` (its own, includes, palettes, search
    path's), with the job's spec."""
    from btverify.compiler import compile_tree
    from btverify.spec.load import load as load_spec

    return compile_tree(_expanded(tree, files, job), load_spec(job.spec))
