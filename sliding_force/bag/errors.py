"""Exceptions shared by the bag modules (re-exported by ``sliding_force.bag.reader``)."""

from __future__ import annotations

from pathlib import Path


class BagError(Exception):
    """A bag (folder, .mcap or metadata.yaml) is missing, unreadable or malformed.

    The message always names the offending file and says what is wrong with it.
    """

    def __init__(self, path: str | Path, problem: str) -> None:
        self.path = Path(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")


class BagTruncatedWarning(UserWarning):
    """A bag file ends early (writer killed?); only its complete chunks were read."""
