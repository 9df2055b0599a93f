"""Where sweep and tune tasks run: local worker processes, or a Dask cluster.

A backend maps a top-level function over task arguments and yields the results as they
finish (any order). Each task carries a batch of points, so the per-task cost of the
engine (pickling, scheduling, a round trip) is paid once per batch.

- ``LocalBackend(n)``: n worker processes (no Dask) that start with the compiled kernel
  loaded: forked from this process once it has loaded it, or, if this process has other
  threads (rclpy, DDS: a fork could inherit a held lock), from a fork server, each loading
  it as it starts (sweep/warm.py); n = 1 runs in this process.
- ``DaskBackend("local[:N]")``: a ``dask.distributed.LocalCluster`` of N single-threaded
  worker processes, every port (scheduler, workers, their HTTP servers) on 127.0.0.1;
  ``DaskBackend("tcp://HOST:PORT")``: a running scheduler (``dask scheduler`` /
  ``dask worker``, or dask-jobqueue; docs/sweeps.md). A worker that dies loses its running
  tasks; the scheduler resubmits them to the others, and the caller records each result
  once (by point key), so every point ends up once.

Every Dask worker, at start and whenever one (re)joins, imports the sweep code and loads the
compiled kernel from numba's cache (dask_plugin.py), so no task pays for it; a LocalCluster
also runs Dask's periodic housekeeping less often (``QUIET_HOUSEKEEPING``:
docs/benchmarks_earlier.md, "Sweeps on Dask", for what each costs on two cores).
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import threading
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from .warm import warm

# A LocalCluster's Dask configuration (docs/benchmarks_earlier.md, "Sweeps on Dask", measures each):
# - the periodic work of every scheduler, nanny and worker, by default an event-loop
#   watchdog every 20 ms, a memory monitor every 100 ms and a system monitor every 500 ms:
#   idle, 8.8 % of a core on a LocalCluster of 2, 1.9 % at these periods; the statistical
#   profiler (10 ms samples of every thread) off altogether;
# - the nanny's MALLOC_TRIM_THRESHOLD_=65536 unset: glibc then keeps the freed result arrays
#   instead of returning them to the OS after every point (0.5-1 ms of system time a point);
# - worker processes forked from a fork server that has imported Dask, not spawned afresh
#   (the plain pool's method too): a third less start-up CPU, no 0.3-0.5 s shut-down.
QUIET_HOUSEKEEPING = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    "distributed.worker.multiprocessing-method": "forkserver",
}


def warm_pool(workers: int) -> Any:
    """A pool of ``workers`` processes that start with the kernel loaded (module docstring).
    A plain fork only from a process with no other thread: a thread's held lock (rclpy,
    DDS, logging) would stay held in the child, which then hangs."""
    methods = mp.get_all_start_methods()
    if threading.active_count() == 1 and "fork" in methods:
        warm()
        return mp.get_context("fork").Pool(workers)
    ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
    if ctx.get_start_method() == "forkserver":
        ctx.set_forkserver_preload(["sliding_force.sweep.runner"])  # imports, once
    return ctx.Pool(workers, initializer=warm)


class LocalBackend:
    """Worker processes on this machine (the default)."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = max(1, workers or os.cpu_count() or 1)
        self.dashboard: str | None = None
        self._pool: Any = None

    @property
    def description(self) -> str:
        return f"{self.workers} local worker process{'es' if self.workers > 1 else ''}"

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        items = list(items)
        if self.workers == 1 or len(items) <= 1:
            yield from (fn(x) for x in items)
            return
        if self._pool is None:
            self._pool = warm_pool(self.workers)
        yield from self._pool.imap_unordered(fn, items)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None

    def __enter__(self) -> LocalBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def parse_dask(address: str) -> tuple[str, int | None]:
    """``local``, ``local:N`` or ``tcp://HOST:PORT`` -> (kind or address, N)."""
    if address == "local" or address.startswith("local:"):
        n_text = address[6:]
        if n_text and not (n_text.isdigit() and int(n_text) >= 1):
            raise ValueError(f"--dask {address}: expected local or local:N with N >= 1")
        return "local", int(n_text) if n_text else None
    if address.startswith(("tcp://", "tls://")) and ":" in address.split("://", 1)[1]:
        return address, None
    raise ValueError(f"--dask {address}: expected local, local:N or tcp://HOST:PORT")


class DaskBackend:
    """A Dask cluster: a LocalCluster this object starts, or a running scheduler.

    housekeeping: the LocalCluster's Dask configuration (default ``QUIET_HOUSEKEEPING``).
    """

    def __init__(self, address: str, connect_timeout: float = 30.0,
                 housekeeping: dict[str, Any] | None = None) -> None:
        import dask
        from dask.distributed import Client, LocalCluster

        from .dask_plugin import WarmKernel

        kind, n = parse_dask(address)
        self.cluster: Any = None
        self._bokeh = True   # a remote scheduler says itself whether it serves a dashboard
        if kind == "local":
            n = n or os.cpu_count() or 1
            try:
                import bokeh  # noqa: F401  (the dashboard needs it; optional)
                self._bokeh = True
            except ImportError:
                self._bokeh = False
            # the nannies pass this configuration on to the worker processes
            with dask.config.set(QUIET_HOUSEKEEPING if housekeeping is None else housekeeping):
                self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                            host="127.0.0.1", scheduler_port=0,
                                            dashboard_address="127.0.0.1:0",
                                            worker_dashboard_address="127.0.0.1:0",
                                            silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        else:
            self.client = Client(address, timeout=connect_timeout)
        self.client.register_plugin(WarmKernel(), name="sliding-force-warm-kernel")   # waits
        self.address = self.client.scheduler.address
        self.dashboard = self.client.dashboard_link if self._has_dashboard() else None

    def _has_dashboard(self) -> bool:
        info = self.client.scheduler_info()
        return self._bokeh and bool(info.get("services", {}).get("dashboard"))

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info()["workers"])

    @property
    def description(self) -> str:
        where = "LocalCluster" if self.cluster is not None else "scheduler"
        return f"Dask {where} {self.address}, {self.workers} workers"

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        from dask.distributed import as_completed

        futures = self.client.map(fn, list(items), pure=False)
        try:
            for fut in as_completed(futures):
                yield fut.result()
        finally:
            self.client.cancel(futures)

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self) -> DaskBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


Backend = LocalBackend | DaskBackend


def make_backend(workers: int | None = None, dask: str | None = None) -> Backend:
    """The backend the command line asks for (Dask only when ``dask`` is given)."""
    return DaskBackend(dask) if dask else LocalBackend(workers)
