"""A Dask worker plugin: each worker loads the sweep code and the compiled kernel when it
starts (or is restarted after a crash), before it takes a task, instead of in its first task.
"""

from __future__ import annotations

from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin


class WarmKernel(WorkerPlugin):
    """Import ``sweep.runner`` and run the compiled loop once (numba's cache is loaded)."""

    def setup(self, worker: Any) -> None:
        import sliding_force.sweep.runner  # noqa: F401  (what every task unpickles)
        from sliding_force.core.warmup import warm_simulate

        warm_simulate()
