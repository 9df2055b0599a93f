"""Progress of long work: a tqdm bar for people, a JSON-line event log for machines.

Every event (``start``, ``point``, ``generation``, ``done``, ...) goes to the log as one
line ``{"t": <unix s>, "event": <name>, ...}``; the bar shows points done, rate and ETA,
with the Dask dashboard address (when there is one) printed above it.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any, TextIO


class EventLog:
    """Append one JSON object per line to ``path`` (nothing when ``path`` is None)."""

    def __init__(self, path: str | Path | None) -> None:
        self._fh = Path(path).open("a") if path else None

    def __call__(self, event: str, **fields: Any) -> None:
        if self._fh is None:
            return
        self._fh.write(json.dumps({"t": round(time.time(), 3), "event": event, **fields},
                                  default=str) + "\n")
        self._fh.flush()

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None


class Progress:
    """A bar of ``total`` points starting at ``done``; silent when ``show`` is false."""

    def __init__(self, total: int, done: int = 0, show: bool = True, desc: str = "points",
                 stream: TextIO | None = None, dashboard: str | None = None) -> None:
        stream = stream if stream is not None else sys.stderr
        self._bar = None
        if show:
            from tqdm import tqdm

            # no monitor thread: the workers are forked from this process (backends.py)
            tqdm.monitor_interval = 0
            if dashboard:
                stream.write(f"Dask dashboard: {dashboard}\n")
            tty = hasattr(stream, "isatty") and stream.isatty()
            self._bar = tqdm(total=total, initial=done, desc=desc, unit="pt", file=stream,
                             mininterval=0.2 if tty else 5.0, smoothing=0.1,
                             dynamic_ncols=tty)

    def update(self, n: int = 1) -> None:
        if self._bar is not None:
            self._bar.update(n)

    def note(self, text: str) -> None:
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=False)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
