"""The local back-end: a process pool on this machine's cores.

The recipe goes to each worker once, through the pool's initializer; each worker builds the
environment from it once and keeps it for every chunk. Only chunks (ids and a float64 array)
travel to the workers, and encoded rows travel back. At most a few chunks per worker are in
flight, so memory stays flat however long the batch.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

from .prepared import Recipe, plan_chunk, prepared_for
from .queries import QueryChunk

__all__ = ["LocalBackend", "default_workers"]

_RECIPE: Recipe | None = None


def default_workers() -> int:
    """Return the number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _start_method() -> str:
    """Fork where it is safe (no other threads to copy half-held locks from), else spawn.

    Fork starts workers in milliseconds and works from any ``__main__`` (a notebook, stdin);
    spawn needs an importable main module but is safe whatever threads the parent runs.
    Either way the recipe reaches each worker once, through the pool's initializer.
    """
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return "fork"
    return "spawn"


def _ignore_sigint() -> None:
    # Ctrl-C goes to the whole process group; the parent decides what to do, workers carry
    # on with their chunk until the parent shuts them down.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _init_worker(recipe: Recipe) -> None:
    _ignore_sigint()
    global _RECIPE
    _RECIPE = recipe
    prepared_for(recipe)  # build the environment now, once


def _run_chunk(chunk: QueryChunk, encoding: str | None) -> tuple[list[str], list[str], Any]:
    assert _RECIPE is not None, "worker not initialised"
    return plan_chunk(_RECIPE, chunk, encoding)


class LocalBackend:
    """Run chunks on a pool of worker processes.

    Parameters
    ----------
    workers : int, optional
        Worker processes (default: every core this process may use).
    in_flight : int
        Chunks queued per worker.
    """

    name = "local"

    def __init__(self, workers: int | None = None, in_flight: int = 3) -> None:
        self.workers = default_workers() if workers is None else int(workers)
        self.in_flight = max(1, in_flight)

    def run(self, recipe: Recipe, chunks: Iterator[QueryChunk],
            encoding: str | None) -> Iterator[tuple[list[str], list[str], Any]]:
        """Yield ``(ids, statuses, payload)`` per chunk, in the order chunks finish.

        Parameters
        ----------
        recipe : PlaneRecipe or GeoRecipe
            Sent once to each worker.
        chunks : iterator of QueryChunk
            Read as workers free up.
        encoding : str or None
            Results suffix to encode rows for, or None for rows.
        """
        items = ((chunk, encoding) for chunk in chunks)
        yield from self.map(_run_chunk, items, initializer=_init_worker, initargs=(recipe,))

    def map(self, fn: Callable[..., Any], items: Iterable[tuple], *,
            initializer: Callable[..., None] | None = None, initargs: tuple = ()
            ) -> Iterator[Any]:
        """Yield ``fn(*item)`` for every item, computed in the pool, in the order they finish.

        Parameters
        ----------
        fn : callable
            A picklable (module-level) function.
        items : iterable of tuple
            Argument tuples, read as workers free up (a few per worker in flight).
        initializer, initargs
            Run once in each worker before its first item.
        """
        context = multiprocessing.get_context(_start_method())
        pool = ProcessPoolExecutor(self.workers, mp_context=context,
                                   initializer=initializer or _ignore_sigint,
                                   initargs=initargs)
        pending: set[Future] = set()
        try:
            limit = self.workers * self.in_flight
            source = iter(items)
            exhausted = False
            while True:
                while not exhausted and len(pending) < limit:
                    item = next(source, None)
                    if item is None:
                        exhausted = True
                        break
                    pending.add(pool.submit(fn, *item))
                if not pending:
                    return
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        finally:
            for future in pending:
                future.cancel()
            pool.shutdown(wait=True, cancel_futures=True)
