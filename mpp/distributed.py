"""Independent work on local processes or a Dask cluster, sent as plain data.

::

    with Pool(scheduler="tcp://10.0.0.5:8786") as pool:     # or Pool(processes=2), Pool()
        for index, result in pool.map(job, payloads):       # in completion order
            ...
        front = exact_front(instance, objectives, executor=pool.executor)

A job is a module-level function of plain data: a mission travels as its JSON object
(`payload`) and is rebuilt once per worker process (`rebuild`); seeds, bounds and
parameters are numbers and dicts. DEAP individuals and CP-SAT models never travel (they
do not pickle). A task whose worker dies is run again: Dask reschedules it, and local
processes are restarted up to `RETRIES` times; results are keyed by their job's index,
so nothing depends on the order in which they finish.

Dask (``pip install 'mpp[dask]'``) is imported only when a scheduler is given.
"""

from __future__ import annotations

import json
import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from functools import lru_cache
from typing import Any

from mpp.errors import MppError
from mpp.model import Instance

RETRIES = 3
"""Times a task is run again after its worker died (or, on Dask, after it raised)."""
CONNECT_TIMEOUT = 10.0
"""Seconds to wait for a scheduler before giving up."""


def payload(instance: Instance) -> dict:
    """The mission as plain data: its JSON object, as it was read."""
    from mpp.io import instance_to_dict

    return instance_to_dict(instance)


def canonical(mission: dict) -> str:
    """The mission's JSON text with sorted keys: equal content, equal text."""
    return json.dumps(mission, sort_keys=True, separators=(",", ":"), allow_nan=False)


def rebuild(mission: dict) -> Instance:
    """The `Instance` of a `payload`, built once per process for each content."""
    return _rebuilt(canonical(mission))


@lru_cache(maxsize=8)
def _rebuilt(text: str) -> Instance:
    from mpp.io import instance_from_dict

    return instance_from_dict(json.loads(text))


def connect(address: str) -> Any:
    """A `distributed.Client` of the scheduler at ``address``; `MppError` when Dask is not
    installed or nothing answers there."""
    try:
        from distributed import Client
    except ImportError:
        raise MppError("--scheduler needs Dask: pip install 'mpp[dask]'") from None
    try:
        return Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        reason = " ".join(str(exc).split()) or exc.__class__.__name__
        raise MppError(f"--scheduler {address!r}: cannot connect within "
                       f"{CONNECT_TIMEOUT:g} s ({reason})") from None


class Pool:
    """Where independent jobs run: a Dask cluster (``scheduler``), ``processes`` local
    processes, or (neither, or one process) this process."""

    def __init__(self, scheduler: str | None = None, processes: int | None = None) -> None:
        if processes is not None and processes < 1:
            raise MppError(f"--processes must be 1 or more, not {processes}")
        self.scheduler = scheduler
        self.processes = processes or 1
        self._client: Any = None
        self._local: ProcessPoolExecutor | None = None

    def __enter__(self) -> Pool:
        if self.scheduler:
            self._client = connect(self.scheduler)
        elif self.processes > 1:
            self._local = self._new_local()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._client is not None:
            self._client.close()
        if self._local is not None:
            self._local.shutdown(cancel_futures=True)

    @property
    def workers(self) -> int:
        """How many jobs run at once."""
        if self._client is not None:
            return max(1, sum(self._client.nthreads().values()))
        return self.processes

    @property
    def executor(self) -> Executor | None:
        """A `concurrent.futures.Executor` on the same workers (None: in this process),
        e.g. for `mpp.mobb.exact_front`'s ``executor``."""
        if self._client is not None:
            return self._client.get_executor(retries=RETRIES, pure=False)
        return self._local

    def map(self, job: Callable[[Any], Any], payloads: Sequence[Any]
            ) -> Iterator[tuple[int, Any]]:
        """``(index, job(payloads[index]))`` for every payload, as each finishes."""
        if self._client is not None:
            yield from self._dask_map(job, payloads)
        elif self._local is not None:
            yield from self._local_map(job, payloads)
        else:
            for index, item in enumerate(payloads):
                yield index, job(item)

    def _dask_map(self, job: Callable, payloads: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        from distributed import as_completed as dask_completed

        futures = self._client.map(job, list(payloads), retries=RETRIES, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future, result in dask_completed(futures, loop=self._client.loop,
                                             with_results=True):
            yield index[future.key], result

    def _local_map(self, job: Callable, payloads: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        pending = dict(enumerate(payloads))
        for attempt in range(RETRIES + 1):
            assert self._local is not None
            futures = {self._local.submit(job, p): i for i, p in pending.items()}
            try:
                for future in as_completed(futures):
                    result = future.result()
                    index = futures[future]
                    del pending[index]
                    yield index, result
                return
            except BrokenProcessPool:  # a worker died: new processes, the rest again
                self._local.shutdown(cancel_futures=True)
                self._local = self._new_local()
                if attempt == RETRIES:
                    raise MppError(f"local worker processes died {RETRIES + 1} times; "
                                   f"{len(pending)} job(s) unfinished") from None

    def _new_local(self) -> ProcessPoolExecutor:
        # spawn, not fork: CP-SAT's threads in this process must not be forked mid-solve
        return ProcessPoolExecutor(self.processes,
                                   mp_context=multiprocessing.get_context("spawn"))
