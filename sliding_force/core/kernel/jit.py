"""The project's one compilation switch: ``jit`` is numba's ``njit`` with the on-disk cache.

``NUMBA_DISABLE_JIT=1`` (numba's own switch) makes every kernel function plain Python.
"""

from __future__ import annotations

from numba import njit

jit = njit(cache=True, nogil=True)
