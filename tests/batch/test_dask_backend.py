"""The Dask back-end on real schedulers: a LocalCluster, and a loopback cluster losing a worker."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import igpath
from igpath.batch import plan_many, plan_to_file, read_results
from igpath.batch.dask_backend import DaskBackend

from .helpers import direct_row, random_queries, write_queries_csv

pytest.importorskip("distributed")

SRC = str(Path(__file__).parents[2] / "src")


def _equal_to_direct(env, rows, queries):
    by_id = {r.id: r for r in rows}
    assert len(rows) == len(by_id) == len(queries)  # every id exactly once
    for qid, start, goal in queries:
        status, length, path, _ = direct_row(env, start, goal)
        assert by_id[qid].status == status and by_id[qid].length == length, qid
        if status == "success":
            np.testing.assert_array_equal(by_id[qid].path, path)


def test_local_cluster_rows_equal_direct_plans(dense_env, tmp_path):
    queries = random_queries(80, seed=21)
    out = tmp_path / "r.csv"
    summary = plan_to_file(dense_env, write_queries_csv(tmp_path / "q.csv", queries), out,
                           scheduler="local", workers=2)
    assert summary.written == 80
    _equal_to_direct(dense_env, read_results(out), queries)


def test_local_cluster_plans_3d_queries_like_environment3d():
    wall = igpath.Prism([(8, -20), (12, -20), (12, 20), (8, 20)], bottom=0, top=10)
    env = igpath.Environment3D([wall], band=(0, 60), clearance=0.5)
    queries = [("over", (0, 0, 5), (20, 0, 5)), ("cruise", (0, 3, 30), (20, -3, 30)),
               ("inside", (10, 0, 5), (20, 0, 5))]
    rows = {r.id: r for r in plan_many(env, queries, "layered", scheduler="local", workers=1)}
    for qid, start, goal in queries[:2]:
        direct = env.plan(start, goal, "layered")
        assert rows[qid].status == "success" and rows[qid].cost == direct.cost
        np.testing.assert_array_equal(rows[qid].path, direct.path)
    assert rows["inside"].status == "invalid"


def test_bad_scheduler_addresses_are_invalid_input(dense_env):
    with pytest.raises(igpath.InvalidInputError, match="scheduler"):
        DaskBackend("")
    with pytest.raises(igpath.InvalidInputError, match="tcp://HOST:PORT"):
        DaskBackend("nowhere")
    backend = DaskBackend("tcp://127.0.0.1:9", timeout=2)  # nothing listens on port 9
    with pytest.raises(igpath.InvalidInputError, match="cannot connect"):
        list(backend.run(None, iter(()), None))


class _Cluster:
    """A dask scheduler and workers as subprocesses on 127.0.0.1, cleaned up on exit."""

    def __init__(self, folder, workers=2):
        self.folder = Path(folder)
        self.env = dict(os.environ)
        self.env["PYTHONPATH"] = SRC + os.pathsep + self.env.get("PYTHONPATH", "")
        self.file = self.folder / "scheduler.json"
        self.procs = []
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port", "0",
                                      "--no-dashboard", "--scheduler-file", str(self.file)])
        self.address = self._address()
        self.workers = [self._start(["worker", self.address, "--nthreads", "1", "--no-nanny",
                                     "--no-dashboard", "--host", "127.0.0.1"])
                        for _ in range(workers)]

    def _start(self, args):
        log = (self.folder / f"dask-{len(self.procs)}.log").open("w")
        proc = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_" + args[0],
                                 *args[1:]], env=self.env, stdout=log, stderr=log,
                                cwd=self.folder)
        self.procs.append(proc)
        return proc

    def _address(self, timeout=60.0):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if self.file.exists():
                try:
                    return json.loads(self.file.read_text())["address"]
                except (ValueError, KeyError):
                    pass
            if self.scheduler.poll() is not None:
                raise RuntimeError("the dask scheduler did not start")
            time.sleep(0.1)
        raise RuntimeError("no scheduler address")

    def wait_for_workers(self, n, timeout=60.0):
        from distributed import Client

        with Client(self.address, timeout=timeout) as client:
            client.wait_for_workers(n, timeout=timeout)

    def close(self):
        for proc in reversed(self.procs):
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in self.procs:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


@pytest.fixture()
def loopback_cluster(tmp_path):
    cluster = _Cluster(tmp_path, workers=2)
    try:
        cluster.wait_for_workers(2)
        yield cluster
    finally:
        cluster.close()


def test_a_worker_killed_mid_batch_loses_no_row(dense_env, loopback_cluster):
    queries = random_queries(600, seed=22)
    rows = []
    killed = False
    for row in plan_many(dense_env, queries, scheduler=loopback_cluster.address):
        rows.append(row)
        if len(rows) == 60 and not killed:
            loopback_cluster.workers[0].kill()  # SIGKILL: no goodbye to the scheduler
            loopback_cluster.workers[0].wait(timeout=15)
            killed = True
    assert killed
    _equal_to_direct(dense_env, rows, queries)
