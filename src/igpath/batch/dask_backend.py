"""The Dask back-end: chunks as tasks on a ``dask.distributed`` cluster.

``scheduler="tcp://HOST:PORT"`` uses a running cluster; ``scheduler="local"`` starts a
``LocalCluster`` (one single-threaded worker process per core, or ``workers``) for the
batch. The recipe is scattered once to every worker (``broadcast=True``); each worker builds
the environment from it on its first chunk and reuses it. Dask re-runs the chunks of a worker
that dies on the others; a chunk's rows are taken from the first result that arrives, so every
id is written exactly once.

Dask is an optional dependency (``pip install 'igpath[dask]'``), imported only here.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import Any

from ..errors import InvalidInputError
from .prepared import Recipe, plan_chunk
from .queries import QueryChunk

__all__ = ["DaskBackend"]


def _distributed() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise InvalidInputError("--scheduler needs Dask: pip install 'igpath[dask]' "
                                f"(cannot import dask.distributed: {exc})") from None
    return distributed


def _dask_chunk(recipe: Recipe, chunk: QueryChunk,
                encoding: str | None) -> tuple[list[str], list[str], Any]:
    return plan_chunk(recipe, chunk, encoding)


class DaskBackend:
    """Run chunks as tasks on a Dask cluster.

    Parameters
    ----------
    scheduler : str
        ``"local"`` (start a LocalCluster) or a scheduler address, e.g. ``tcp://10.0.0.5:8786``.
    workers : int, optional
        Workers of a local cluster (default: one per core). Ignored with an address.
    in_flight : int
        Chunks queued per worker thread.
    timeout : float
        Seconds to wait for the scheduler to answer.
    """

    name = "dask"

    def __init__(self, scheduler: str, workers: int | None = None, in_flight: int = 3,
                 timeout: float = 30.0) -> None:
        if not isinstance(scheduler, str) or not scheduler:
            raise InvalidInputError(f"scheduler: expected 'local' or an address like "
                                    f"tcp://HOST:PORT, got {scheduler!r}")
        if scheduler != "local" and "://" not in scheduler and ":" not in scheduler:
            raise InvalidInputError(f"scheduler: expected 'local' or an address like "
                                    f"tcp://HOST:PORT, got {scheduler!r}")
        self.scheduler = scheduler
        self.workers = workers
        self.in_flight = max(1, in_flight)
        self.timeout = timeout

    def _client(self) -> tuple[Any, Any]:
        distributed = _distributed()
        if self.scheduler == "local":
            from .local import default_workers

            n = self.workers or default_workers()
            cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1,
                                               processes=True, dashboard_address=None)
            return distributed.Client(cluster), cluster
        try:
            client = distributed.Client(self.scheduler, timeout=self.timeout)
        except (OSError, TimeoutError) as exc:
            raise InvalidInputError(f"scheduler {self.scheduler}: cannot connect ({exc})") \
                from None
        return client, None

    def run(self, recipe: Recipe, chunks: Iterator[QueryChunk],
            encoding: str | None) -> Iterator[tuple[list[str], list[str], Any]]:
        """Yield ``(ids, statuses, payload)`` per chunk, in the order chunks finish."""
        yield from self.map(_dask_chunk, ((chunk, encoding) for chunk in chunks),
                            shared=recipe)

    def map(self, fn: Callable[..., Any], items: Iterable[tuple], *, shared: Any = None
            ) -> Iterator[Any]:
        """Yield ``fn(shared, *item)`` (or ``fn(*item)``) per item, in the order they finish.

        Parameters
        ----------
        fn : callable
            A function importable on the workers.
        items : iterable of tuple
            Argument tuples, submitted a few per worker thread at a time.
        shared : object, optional
            Scattered once to every worker and passed first to every call.
        """
        distributed = _distributed()
        client, cluster = self._client()
        futures: set[Any] = set()
        try:
            threads = sum(client.nthreads().values())
            if threads == 0:
                client.wait_for_workers(1, timeout=self.timeout)
                threads = sum(client.nthreads().values())
            head = () if shared is None else (client.scatter(shared, broadcast=True,
                                                             hash=False),)
            limit = max(1, threads) * self.in_flight
            queue = distributed.as_completed()
            source = iter(items)
            exhausted = False
            while True:
                while not exhausted and len(futures) < limit:
                    item = next(source, None)
                    if item is None:
                        exhausted = True
                        break
                    # pure=False: every item is its own task, re-run elsewhere if its worker
                    # dies; retries cover a worker lost while sending the result back.
                    future = client.submit(fn, *head, *item, pure=False, retries=3)
                    futures.add(future)
                    queue.add(future)
                if not futures:
                    return
                future = next(queue)
                futures.discard(future)
                yield future.result()
                future.release()
        finally:
            for future in futures:
                future.cancel()
            client.close()
            if cluster is not None:
                cluster.close()
