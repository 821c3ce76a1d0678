"""Checking many trees in one run: which trees, in parallel, with a cache.

`targets(paths, project)` lists the trees of a run: a file named is checked (no spec
found for it is that tree's input error); a folder contributes every `*.xml` below it
that has a spec (the others, such as included files, are listed as skipped); no path at
all means the `trees` list of `[tool.btverify]` in the nearest `pyproject.toml`
(files, folders or glob patterns, relative to that file), with `properties` naming, per
tree, the properties that gate it (default: all).

`check_all(jobs, options, workers, cache)` checks the trees in parallel processes (at
most `workers`, default the machine's cores) and returns one `RunReport`, whose exit
code is the worst of the trees'. A tree that cannot be checked (bad input) becomes a
`TreeFailure` of that tree; the others are still checked.

`ResultCache` keys a tree's report by the content of the tree, its includes, the spec,
its imports, the options and the btverify version; an entry is stored as JSON (never
pickled: a cache directory is not trusted code) and used only while every file it was
computed from still has the content it had.
"""

from __future__ import annotations

import concurrent.futures
import glob
import hashlib
import dataclasses
import json
import os
import time
import tomllib
from dataclasses import dataclass, replace

from btverify import __version__
from btverify.check import Options, verify
from btverify.document import Location
from btverify.errors import InputError
from btverify.limits import Budget
from btverify.outputfile import write_output
from btverify.progress import Progress
from btverify.report.json import tree_json, tree_report
from btverify.report.model import Report, RunReport, TreeFailure
from btverify.spec.discover import find_spec
from btverify.trace.btlog import write_btlog
from btverify.trace.files import write_trace
from btverify.trace.html import write_html
from btverify.userfile import read_bytes


@dataclass(frozen=True)
class Job:
    """One tree to check: its spec (None: found as `find_spec` finds it) and the
    properties that gate it (empty: all)."""

    tree: str
    spec: str | None = None
    properties: tuple[str, ...] = ()


@dataclass(frozen=True)
class Plan:
    jobs: tuple[Job, ...]
    skipped: tuple[str, ...] = ()


def _has_spec(tree: str) -> bool:
    try:
        find_spec(tree)
    except InputError:
        return False
    return True


def targets(paths: list[str], spec: str | None, properties: tuple[str, ...],
            start: str = ".") -> Plan:
    """The trees of a run (see the module docstring)."""
    if not paths:
        return _project_plan(start, properties)
    jobs, skipped = [], []
    for path in paths:
        if os.path.isdir(path):
            for tree in sorted(glob.glob(os.path.join(path, "**", "*.xml"), recursive=True)):
                if spec is not None or _has_spec(tree):
                    jobs.append(Job(tree, spec, properties))
                else:
                    skipped.append(tree)
        else:
            jobs.append(Job(path, spec, properties))
    return Plan(tuple(jobs), tuple(skipped))


def _project_plan(start: str, properties: tuple[str, ...]) -> Plan:
    pyproject = _nearest_pyproject(start)
    where = Location(pyproject or os.path.join(start, "pyproject.toml"), 1, 1)
    hint = ("name trees on the command line, or list them in pyproject.toml: "
            "[tool.btverify] trees = [\"trees/*.xml\"]")
    if pyproject is None:
        raise InputError("no tree to check: no pyproject.toml here or above", None, hint=hint)
    try:
        data = tomllib.loads(read_bytes(pyproject, "pyproject.toml").decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise InputError(f"cannot read {pyproject}: {error}", where) from None
    table = data.get("tool", {}).get("btverify")
    if not isinstance(table, dict) or not isinstance(table.get("trees"), list) or not all(
            isinstance(t, str) for t in table["trees"]):
        raise InputError("no tree to check: [tool.btverify] has no `trees` list of paths",
                         where, hint=hint)
    gates = table.get("properties", {})
    if not isinstance(gates, dict) or not all(
            isinstance(v, list) and all(isinstance(p, str) for p in v)
            for v in gates.values()):
        raise InputError("[tool.btverify] `properties` must map trees to lists of "
                         "property names", where)
    root = os.path.dirname(pyproject)
    patterns = [os.path.join(root, pattern) for pattern in table["trees"]]
    paths = [path for pattern in patterns
             for path in (sorted(glob.glob(pattern, recursive=True)) or [pattern])]
    plan = targets(paths, None, properties)
    gated = {os.path.normpath(os.path.join(root, tree)): tuple(names)
             for tree, names in gates.items()}
    jobs = tuple(replace(job, properties=job.properties
                         or gated.get(os.path.normpath(job.tree), ()))
                 for job in plan.jobs)
    return Plan(jobs, plan.skipped)


def _nearest_pyproject(start: str) -> str | None:
    directory = os.path.abspath(start)
    while True:
        candidate = os.path.join(directory, "pyproject.toml")
        if os.path.isfile(candidate):
            return os.path.relpath(candidate)
        parent = os.path.dirname(directory)
        if parent == directory:
            return None
        directory = parent


# -- the cache -------------------------------------------------------------------------

_DISPLAY_ONLY = ("progress", "search_progress")
"""Options that change what a terminal shows during the run, never its report."""


def _result_options(options: Options) -> dict:
    """The options a report depends on (a cache key's part)."""
    return {field.name: getattr(options, field.name)
            for field in dataclasses.fields(options) if field.name not in _DISPLAY_ONLY}



def _digest(path: str) -> str:
    return hashlib.sha256(read_bytes(path, "file")).hexdigest()


class ResultCache:
    """Reports by content, in `directory` (one JSON file per key)."""

    def __init__(self, directory: str):
        self.directory = directory

    def _key(self, job: Job, spec: str, options: Options) -> str:
        material = json.dumps({
            "btverify": __version__, "tree": os.path.abspath(job.tree),
            "tree_sha256": _digest(job.tree), "spec": os.path.abspath(spec),
            "spec_sha256": _digest(spec), "properties": list(job.properties),
            "options": {**_result_options(options), "trace_dir":
                        options.trace_dir and os.path.abspath(options.trace_dir)},
        }, sort_keys=True)
        return hashlib.sha256(material.encode("utf-8")).hexdigest()

    def _path(self, key: str) -> str:
        return os.path.join(self.directory, f"{key}.json")

    def get(self, job: Job, spec: str, options: Options) -> Report | None:
        path = self._path(self._key(job, spec, options))
        try:
            entry = json.loads(read_bytes(path, "cache entry"))
            if any(_digest(file) != digest for file, digest in entry["files"].items()):
                return None
            return tree_report(entry["report"])
        except (InputError, ValueError, KeyError, TypeError):
            return None

    def put(self, job: Job, spec: str, options: Options, report: Report,
            files: list[str]) -> None:
        os.makedirs(self.directory, exist_ok=True)
        ignore = os.path.join(self.directory, ".gitignore")
        if not os.path.exists(ignore):
            write_output(ignore, "*\n", lambda _: True, "cache file", "")
        entry = {"files": {file: _digest(file) for file in files},
                 "report": tree_json(report)}
        write_output(self._path(self._key(job, spec, options)), json.dumps(entry),
                     lambda _: True, "cache entry", "remove the cache directory")


# -- running ---------------------------------------------------------------------------


def _check_one(job: Job, options: Options, cache_dir: str | None, many: bool,
               budget: Budget | None = None) -> tuple[Report | TreeFailure, bool]:
    """(the report of `job` or its failure, whether it came from the cache); `budget`:
    the run's, when the job runs in the run's own process."""
    try:
        spec = find_spec(job.tree, job.spec)
        tree_options = replace(options, properties=job.properties or options.properties,
                               trace_dir=_trace_dir(options.trace_dir, job.tree, many))
        cache = ResultCache(cache_dir) if cache_dir else None
        cached = cache.get(job, spec, tree_options) if cache else None
        if cached is not None:
            _rewrite_traces(cached)
            _write_exports(cached)
            return cached, True
        report = verify(job.tree, spec, tree_options, budget)
        _write_exports(report)
        if cache:
            cache.put(job, spec, tree_options, report,
                      _read_files(job.tree, spec, tree_options))
        return report, False
    except InputError as error:
        return TreeFailure(job.tree, error.message, error.location, error.hint,
                           error.rule), False


def _read_files(tree: str, spec: str, options: Options) -> list[str]:
    """The files a report depends on: the tree's (includes, palettes, search path's),
    the spec's, and the `pyproject.toml` whose `[tool.btverify]` applies to the tree."""
    from btverify.loader import load
    from btverify.project import settings_for, sources_for
    from btverify.spec.load import load as load_spec
    sources = sources_for(tree, options.models, options.search_path)
    project = settings_for(tree).pyproject
    return (list(load(tree, sources=sources).files or (tree,))
            + list(load_spec(spec).files or (spec,)) + ([project] if project else []))


def _trace_dir(root: str | None, tree: str, many: bool) -> str | None:
    """Where a tree's counterexamples go: `root`, or with several trees in a run, a
    folder of `root` named after the tree's path."""
    if root is None or not many:
        return root
    name = os.path.splitext(os.path.normpath(os.path.relpath(tree)))[0]
    return os.path.join(root, name.replace(os.sep, "__").replace("..", "up"))


def _write_exports(report: Report) -> None:
    """Next to each trace file written, its Groot2 log (`<property>.btlog`) and its HTML
    timeline (`<property>.html`)."""
    for result in report.results:
        if result.trace is not None and result.trace_file:
            stem = os.path.splitext(result.trace_file)[0]
            write_btlog(result.trace, stem + ".btlog")
            write_html(result.trace, stem + ".html")


def _rewrite_traces(report: Report) -> None:
    for result in report.verdicts:
        if result.trace is not None and result.trace_file:
            write_trace(result.trace, result.trace_file)


def check_all(plan: Plan, options: Options, workers: int | None = None,
              cache_dir: str | None = None, progress: Progress | None = None,
              budget: Budget | None = None) -> RunReport:
    """Check every job of `plan`, in parallel processes when there are several.
    `progress` (serial runs: per property; parallel runs: per tree finished). `budget`
    (the run's limits) bounds a serial run's every stage; parallel workers each make
    their own from `options.timeout_s`."""
    started = time.perf_counter()
    jobs = list(plan.jobs)
    many = len(jobs) > 1
    progress = progress or Progress(None)
    workers = max(1, min(workers or os.cpu_count() or 1, len(jobs)))
    if workers == 1:
        outcomes = []
        for index, job in enumerate(jobs):
            progress.start_tree(index, len(jobs), job.tree)
            tree_options = replace(options, progress=progress.property,
                                   search_progress=progress.searching) \
                if progress.active else options
            outcomes.append(_check_one(job, tree_options, cache_dir, many, budget))
    else:
        with concurrent.futures.ProcessPoolExecutor(workers) as pool:
            futures = [pool.submit(_check_one, job, options, cache_dir, many)
                       for job in jobs]
            for done, _ in enumerate(concurrent.futures.as_completed(futures)):
                progress.trees_done(done + 1, len(jobs))
            outcomes = [future.result() for future in futures]
    progress.clear()
    reports = tuple(o for o, _ in outcomes if isinstance(o, Report))
    failures = tuple(o for o, _ in outcomes if isinstance(o, TreeFailure))
    cached = tuple(o.tree for o, hit in outcomes if hit)
    return RunReport(reports, failures, time.perf_counter() - started, cached)
