"""What a sweep or tune worker needs loaded before its first point: the compiled kernel
(numba's cached machine code, loaded by running the loop once).

``LocalBackend`` forks its workers from this process once it has called :func:`warm` (when
it has no other threads; else each worker calls it as it starts), and the Dask workers
call it at start (dask_plugin.py), so no point pays for it.
"""

from __future__ import annotations

from sliding_force.core.warmup import warm_simulate

_done = False


def warm() -> None:
    """Load the kernel into this process once (≈ 1 s from numba's cache)."""
    global _done
    if not _done:
        warm_simulate()
        _done = True

