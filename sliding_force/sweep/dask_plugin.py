"""A Dask worker plugin: each worker loads the sweep code and the compiled kernel when it
starts (or is restarted after a crash), before it takes a task, instead of in its first task.
"""

from __future__ import annotations

from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from .warm import warm


class WarmKernel(WorkerPlugin):
    """Run the compiled loop once (numba's cache is loaded) before the first task."""

    def setup(self, worker: Any) -> None:
        warm()
