"""Run independent simulations serially, on a local process pool, or on Ray.

Results come back in submission order, so the same seed gives the same results whichever
runner does the work. Workers are fresh processes (spawn): every Drake system is built inside
the task. ``on_result(i, result)`` is called in the parent as soon as task ``i`` finishes
(completion order), e.g. to commit it to the experiment store.

Ray (optional extra ``pip install 'robotplay[ray]'``): ``ray="auto"`` connects to a running
cluster (``ray start --head``) or, when there is none, starts a local instance with
``workers`` CPUs; ``ray="local"`` always starts a local instance; any other value is a
cluster address (``HOST:PORT`` or ``ray://HOST:PORT``).
"""

import atexit
import multiprocessing as mp
import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from tqdm import tqdm


def _exit_with_parent(parent: int) -> None:
    """Pool-worker initializer: exit as soon as the parent process is gone (e.g. killed
    with SIGKILL), instead of finishing a long simulation nobody will collect."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(0)

    threading.Thread(target=watch, daemon=True).start()


class RayUnavailable(RuntimeError):
    """Ray is not installed or the cluster cannot be reached."""


def run_tasks(fn: Callable, args: Sequence[tuple], workers: int = 1, desc: str = "",
              progress: bool | None = None, on_result: Callable[[int, object], None] | None = None,
              ray: str | None = None) -> list:
    """``[fn(*a) for a in args]``, with ``workers`` processes (1: in this process) or on Ray."""
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(total=len(args), desc=desc, disable=not show, file=sys.stderr)
    out: list = [None] * len(args)

    def done(i: int, result) -> None:
        out[i] = result
        if on_result is not None:
            on_result(i, result)
        bar.update()

    try:
        if ray is not None:
            _run_ray(fn, args, workers, ray, done)
        elif workers == 1 or len(args) <= 1:
            for i, a in enumerate(args):
                done(i, fn(*a))
        else:
            pool = _pool(workers)
            try:
                pending = {pool.submit(fn, *a): i for i, a in enumerate(args)}
                while pending:
                    finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for f in sorted(finished, key=pending.__getitem__):
                        done(pending.pop(f), f.result())
            except BrokenProcessPool:
                _POOLS.pop(workers, None)  # a worker died: the next call starts afresh
                raise
        return out
    finally:
        bar.close()


_POOLS: dict[int, ProcessPoolExecutor] = {}


def _pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` spawned processes, kept for the next call (a batched
    session submits one batch at a time: starting fresh workers, which import Drake, for
    every batch would cost seconds each time)."""
    if workers not in _POOLS:
        _POOLS[workers] = ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"),
                                              initializer=_exit_with_parent,
                                              initargs=(os.getpid(),))
    return _POOLS[workers]


@atexit.register
def shutdown_pools() -> None:
    """Stop the kept process pools (also at interpreter exit)."""
    while _POOLS:
        _POOLS.popitem()[1].shutdown(wait=True, cancel_futures=True)


def init_ray(address: str, workers: int = 1):
    """Connect to (or start) Ray; returns the ``ray`` module."""
    try:
        import ray
    except ImportError:
        raise RayUnavailable("ray not installed (pip install 'robotplay[ray]', or run "
                             "without --ray)") from None
    if ray.is_initialized():
        return ray
    opts = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
    if address == "local":
        _local_ray_on_loopback()
        ray.init(num_cpus=workers, **opts)
        return ray
    try:
        ray.init(address=address, **opts)
    except Exception as e:  # noqa: BLE001 - ray raises several kinds for a bad address
        if address != "auto" or not isinstance(e, ConnectionError):
            raise RayUnavailable(f"cannot reach the Ray cluster at {address!r}: {e}") from None
        print(f"ray: no running cluster found, starting a local instance with {workers} "
              f"CPU(s)", file=sys.stderr)
        _local_ray_on_loopback()
        ray.init(num_cpus=workers, **opts)
    return ray


def _local_ray_on_loopback() -> None:
    """A local Ray instance on 127.0.0.1 only. On Linux Ray otherwise replaces the loopback
    address by the machine's network address (so that other nodes could join); this
    setting, read by Ray and the processes it starts, keeps a single-node instance on
    loopback (it also refuses other nodes, which a local instance never has)."""
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"


def _run_ray(fn: Callable, args: Sequence[tuple], workers: int, address: str,
             done: Callable[[int, object], None]) -> None:
    ray = init_ray(address, workers)
    # A task is a pure function of its arguments (seeds included) and its result is
    # committed here, by the caller: a worker or node that dies mid-task is retried.
    remote = ray.remote(num_cpus=1, max_retries=3)(fn)
    pending = {remote.remote(*a): i for i, a in enumerate(args)}
    while pending:
        finished, _ = ray.wait(list(pending), num_returns=1)
        for ref in finished:
            done(pending.pop(ref), ray.get(ref))


def shutdown_ray() -> None:
    try:
        import ray
    except ImportError:
        return
    if ray.is_initialized():
        ray.shutdown()
