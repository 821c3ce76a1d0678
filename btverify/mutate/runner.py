"""Running mutation jobs: in this process, on local worker processes, or on a Dask
cluster.

`run(jobs, workers, scheduler)` returns the outcomes in the order of `jobs`. With a
`scheduler` address (`tcp://host:port`) the jobs go to that Dask cluster
(`distributed.Client`, the optional extra `btverify[dask]`); its workers must have
btverify installed and see the tree and spec files at the same paths. Otherwise
`workers` local processes (default: the machine's cores) run them, or this process
when `workers` is 1.
"""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Sequence

from btverify.errors import InputError
from btverify.mutate.job import Job, Outcome, check_mutant


def run(jobs: Sequence[Job], workers: int | None = None,
        scheduler: str | None = None) -> list[Outcome]:
    if not jobs:
        return []
    if scheduler:
        return _on_dask(jobs, scheduler)
    count = min(workers or os.cpu_count() or 1, len(jobs))
    if count == 1:
        return [check_mutant(job) for job in jobs]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=count, mp_context=context) as pool:
        return list(pool.map(check_mutant, jobs))


def _on_dask(jobs: Sequence[Job], scheduler: str) -> list[Outcome]:
    try:
        from distributed import Client
    except ImportError:
        raise InputError("--scheduler needs Dask's distributed scheduler",
                         hint="pip install 'btverify[dask]'") from None
    try:
        client = Client(scheduler, timeout=30)
    except (OSError, TimeoutError) as error:
        raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {error}",
                         hint="give the address the scheduler prints, tcp://host:port") from None
    try:
        futures = client.map(check_mutant, list(jobs), pure=False)
        return client.gather(futures)
    finally:
        client.close()
