"""Fault injection (fake robot): a batched session killed with SIGKILL at random points
(database, training, roll-outs while a batch runs, the summary write),
resumed each time, ends with the very store rows and summary of an uninterrupted run, on the
process pool and on Ray; a Ray worker killed mid-batch is retried with the same result."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from robotplay.cli import main
from robotplay.store import FILENAME, ExperimentStore

N_BOOKS, N_ROLLOUTS = 5, 24
SIZES = ["--samples-per-state", str(N_BOOKS), "--rollouts", str(N_ROLLOUTS), "--batch", "2",
         "--seed", "5", "--no-record", "--quiet"]
DELAY = '{"delay": 0.01}'


def _argv(out: Path, *extra: str) -> list[str]:
    return ["play", "--robot", "fake", *SIZES, "--workers", "2", *extra, "--out", str(out)]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "ref"
    assert main(_argv(out, "--fake-options", DELAY)) == 0
    return out


def _counts(out: Path) -> tuple[int, int, int]:
    """(books, classifiers, roll-outs) committed so far (0s before the store exists)."""
    path = out / FILENAME
    if not path.is_file():
        return 0, 0, 0
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=1.0) as c:
            return tuple(c.execute(f"SELECT count(*) FROM {t}").fetchone()[0]
                         for t in ("books", "classifiers", "rollouts"))
    except sqlite3.Error:  # the schema is being made
        return 0, 0, 0


def _phase(out: Path) -> str:
    books, trained, rolls = _counts(out)
    if books < N_BOOKS:
        return "database"
    if not trained:
        return "training"
    if rolls < N_ROLLOUTS:  # a batch's two roll-outs run together, then commit one by one
        return "between a batch's commits" if rolls % 2 else "roll-outs"
    return "summary" if not (out / "summary.json").is_file() else "done"


def _triggers(rng: np.random.Generator, n: int) -> list[tuple[str, int]]:
    """``n`` kill points in the order a session reaches them: (what, count)."""
    rolls = sorted(rng.choice(np.arange(1, N_ROLLOUTS), size=n - 4, replace=False))
    points = [("books", 1), ("books", 3), ("trained", 1)]
    points += [("rollouts", int(r)) for r in rolls]
    return [*points, ("rollouts", N_ROLLOUTS)]  # the last: during the summary write


def _kill_chain(out: Path, extra: list[str], n: int, seed: int) -> list[str]:
    """Start (or resume) the session and kill it at each of ``n`` random points; the phase
    each kill hit."""
    rng = np.random.default_rng(seed)
    hit = []
    for what, count in _triggers(rng, n):
        resume = ["--resume"] if (out / FILENAME).is_file() else ["--fake-options", DELAY]
        p = subprocess.Popen([sys.executable, "-m", "robotplay.cli", *_argv(out, *extra,
                                                                          *resume)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        index = {"books": 0, "trained": 1, "rollouts": 2}[what]
        deadline = time.monotonic() + 120
        while p.poll() is None and _counts(out)[index] < count:
            assert time.monotonic() < deadline, "the session made no progress"
            time.sleep(0.01)
        time.sleep(float(rng.uniform(0.0, 0.08)))
        if p.poll() is None:
            os.kill(p.pid, signal.SIGKILL)
        rc = p.wait()
        assert rc in (0, -signal.SIGKILL), p.stderr.read()
        p.stderr.close()
        hit.append(_phase(out) if rc else "done")
    if not (out / "summary.json").is_file():
        assert main(_argv(out, *extra, "--resume")) == 0
    return hit


def _same_as(reference: Path, out: Path) -> None:
    with ExperimentStore.open(reference) as a, ExperimentStore.open(out) as b:
        assert a.counts() == b.counts()
        assert a.sample_keys() == b.sample_keys()  # every sample exactly once
        for x, y in zip(a.samples(), b.samples(), strict=True):
            np.testing.assert_array_equal(x.log["right"]["F"], y.log["right"]["F"])
        strip = [{**r.meta(), "wall_seconds": 0} for r in a.rollouts()]
        assert strip == [{**r.meta(), "wall_seconds": 0} for r in b.rollouts()]
        assert a.ecm_json() == b.ecm_json()
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (reference, out))
    for s in (sa, sb):
        s.pop("wall_seconds")
    assert sa == sb


def test_twenty_kills_on_the_process_pool_change_nothing(reference, tmp_path):
    out = tmp_path / "cut"
    hit = _kill_chain(out, [], 20, seed=1)
    assert len(hit) == 20
    assert {"database", "roll-outs"} <= set(hit), hit
    assert hit.count("summary") + hit.count("done") >= 1, hit
    _same_as(reference, out)


def test_kills_on_ray_change_nothing(reference, tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "cut"
    hit = _kill_chain(out, ["--ray", "local"], 5, seed=2)
    assert {"database", "roll-outs"} <= set(hit), hit
    _same_as(reference, out)


def test_a_ray_worker_killed_mid_batch_is_retried(reference, tmp_path):
    pytest.importorskip("ray")
    from robotplay.parallel import shutdown_ray

    out, marker = tmp_path / "crash", tmp_path / "crashed"
    options = json.dumps({"delay": 0.01, "crash_rollout": 7, "crash_once": str(marker)})
    try:
        assert main(_argv(out, "--ray", "local", "--fake-options", options)) == 0
    finally:
        shutdown_ray()
    assert marker.is_file()  # a worker did die in roll-out 7 ...
    assert int(marker.read_text()) != os.getpid()
    _same_as(reference, out)  # ... and the retried task gave the same roll-out


@pytest.fixture
def two_node_cluster():
    """A Ray cluster of two nodes (a head and a worker node, each its own raylet with one
    CPU) on 127.0.0.1, as Ray's own cluster_utils makes it for testing."""
    pytest.importorskip("ray")
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={
        "num_cpus": 1, "node_ip_address": "127.0.0.1", "include_dashboard": False})
    worker = cluster.add_node(num_cpus=1, node_ip_address="127.0.0.1")
    yield cluster, worker
    from robotplay.parallel import shutdown_ray

    shutdown_ray()
    cluster.shutdown()


def test_a_two_node_cluster_losing_its_worker_node_mid_batch_loses_no_rollout(
        reference, tmp_path, two_node_cluster):
    import threading

    cluster, worker = two_node_cluster
    out = tmp_path / "cluster"
    killed = threading.Event()

    def kill_the_worker_node():  # once roll-outs are under way: both nodes run a batch
        while _counts(out)[2] < 8:
            time.sleep(0.01)
        cluster.remove_node(worker, allow_graceful=False)
        killed.set()

    threading.Thread(target=kill_the_worker_node, daemon=True).start()
    slow = '{"delay": 0.05}'  # a roll-out takes ~0.2 s, so the kill lands inside a batch
    assert main(_argv(out, "--ray", cluster.address, "--fake-options", slow)) == 0
    assert killed.is_set()
    assert not worker.any_processes_alive()  # the worker node (its raylet, workers) is gone
    _same_as(reference, out)  # ... and no roll-out was lost or changed
