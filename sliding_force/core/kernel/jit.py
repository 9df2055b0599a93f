"""The project's one compilation switch: ``jit`` is numba's ``njit`` with the on-disk cache.

``NUMBA_DISABLE_JIT=1`` (numba's own switch) makes every kernel function plain Python.

numba keys a cached function on its own file's time stamp only: a compiled caller
(``loop.run_loop``) whose callee in another file changed (``law.py``) would load the old
machine code and silently run the old maths. So the cache lives in a folder named after a
hash of every kernel source and the numba version (:data:`CACHE_DIR`, under
``$NUMBA_CACHE_DIR`` if set, else this package's ``__pycache__``): an edited kernel, a
``git pull`` or a new numba compile afresh, never against a stale cache.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba
from numba import njit


def source_key(folder: Path = Path(__file__).parent) -> str:
    """Hash (12 hex digits) of the kernel's sources in ``folder`` and the numba version."""
    h = hashlib.sha256(numba.__version__.encode())
    for path in sorted(folder.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


_ROOT = os.environ.get("NUMBA_CACHE_DIR") or str(Path(__file__).parent / "__pycache__")
CACHE_DIR = str(Path(_ROOT) / f"kernel-{source_key()}")
numba.config.CACHE_DIR = CACHE_DIR  # read when each function below is decorated


def stale_caches() -> list[Path]:
    """The cache folders of other kernel sources beside :data:`CACHE_DIR`."""
    return [p for p in Path(_ROOT).glob("kernel-*") if str(p) != CACHE_DIR and p.is_dir()]

jit = njit(cache=True, nogil=True, error_model="numpy")
