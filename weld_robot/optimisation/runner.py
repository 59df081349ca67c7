"""Scoring rows x of a problem in batches: a local process pool (default 2 workers, each building
its plan once), a Dask cluster (``scheduler``), or this process (``workers=1``).  A
candidate's result does not depend on the batch it ran in, so a front does not depend on the
worker count or the batch size."""
from __future__ import annotations

import contextlib
import itertools
import math
import os
import signal
from functools import partial
from typing import Callable

import numpy as np

from weld_robot.optimisation.config import ProblemConfig
from weld_robot.optimisation.problem import evaluate_rows, worker_plan

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _ignore_interrupt() -> None:
    """A worker leaves Ctrl-C (SIGINT, sent to the terminal's whole process group) to the main
    process, which ends the pool: no worker prints a traceback or is started again."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _warm(warm: Callable[..., object] | None, args: tuple) -> None:
    _ignore_interrupt()
    if warm is not None:
        warm(*args)


_SHARED: dict[int, object] = {}      # workers -> the pool of an open shared_pool context


@contextlib.contextmanager
def shared_pool(workers: int = 2):
    """Within this context, every local :class:`BatchRunner` of ``workers`` processes runs on one
    pool (started here, each worker keeping its plans between runs), instead of starting a
    pool per run: a driver of many runs (compare_laws: 11 in a regime) saves each worker's start
    and its plan's path tables per run.  A runner on a Dask scheduler or in this process
    is not affected."""
    if workers <= 1 or workers in _SHARED:
        yield
        return
    _SHARED[workers] = start_pool(workers)
    try:
        yield
    except BaseException:
        _SHARED.pop(workers).terminate()        # Ctrl-C or an error: the workers go at once
        raise
    else:
        pool = _SHARED.pop(workers)
        pool.close()
        pool.join()


def start_pool(workers: int, warm: Callable[..., object] | None = None, args: tuple = ()):
    """A spawned process pool of ``workers``, each calling ``warm(*args)`` once (its plans built
    before the first row) and leaving Ctrl-C to the main process, with one BLAS thread each."""
    import multiprocessing as mp
    # one BLAS thread per worker: the workers' small matrix products would otherwise
    # oversubscribe the cores (the variables are read when a spawned worker imports numpy)
    saved = {k: os.environ.get(k) for k in _THREAD_VARS}
    os.environ.update({k: "1" for k in _THREAD_VARS})
    try:
        return mp.get_context("spawn").Pool(workers, initializer=_warm, initargs=(warm, args))
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class BatchRunner:
    """Scores rows x in batches: a process pool, a Dask cluster, or this process.

    Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, problem: ProblemConfig, workers: int = 2, scheduler: str | None = None,
                 batch: int | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers = {workers} must be >= 1")
        if batch is not None and batch < 1:
            raise ValueError(f"batch = {batch} must be >= 1")
        self.problem, self.batch = problem, batch
        self._pool = self._client = None
        self._owned = True                 # the pool is this runner's (not a shared_pool's)
        if scheduler:
            from dask.distributed import Client
            self._client = Client(scheduler)
            self.workers = max(1, len(self._client.scheduler_info()["workers"]))
        else:
            self.workers = workers
            if workers in _SHARED:
                self._pool, self._owned = _SHARED[workers], False
            elif workers > 1:
                self._pool = start_pool(workers, worker_plan, (problem,))

    def batches(self, X: np.ndarray) -> list[np.ndarray]:
        size = self.batch or max(1, math.ceil(len(X) / self.workers))
        return [X[i:i + size] for i in range(0, len(X), size)]

    def __call__(self, X: np.ndarray) -> list[dict]:
        """One result dict (F, G, status) per row of X, in order."""
        parts = self.batches(np.atleast_2d(np.asarray(X, float)))
        fn = partial(evaluate_rows, self.problem)
        if self._client is not None:
            done = self._client.gather(self._client.map(fn, parts, pure=False))
        elif self._pool is not None:
            pending = self._pool.map_async(fn, parts, chunksize=1)
            while not pending.ready():           # waits that a Ctrl-C can interrupt
                pending.wait(0.2)
            done = pending.get()
        else:
            done = [fn(p) for p in parts]
        return list(itertools.chain.from_iterable(done))

    def close(self, interrupted: bool = False) -> None:
        """Close the pool (``interrupted``: terminate its workers at once) and any Dask client."""
        if self._pool is not None and self._owned:
            if interrupted:
                self._pool.terminate()
            else:
                self._pool.close()
            self._pool.join()
        self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    def __enter__(self) -> "BatchRunner":
        return self

    def __exit__(self, kind, *exc) -> None:
        self.close(interrupted=kind is not None)
