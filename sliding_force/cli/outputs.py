"""Outputs that never destroy what the command did not create.

A target (file or bag folder) that does not exist is written. One that exists is replaced
only if it is recognisably this project's output (``is_ours``) and replacing was asked for
(``--force``, or the command's default location, which only this project writes); anything
else is refused with a :class:`UsageError` before the command runs. Files are written under a
temporary name in the same folder and renamed into place, so a reader never sees half a file.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path

from sliding_force.cli.exits import UsageError

MARK = b"sliding_force"  # in the MCAP header's library, a figure's metadata
OLD_MARK = b"panels: Desired and achieved force"  # paper_figure's PNGs before the MARK
FIGURE_FORMATS = (".png", ".pdf", ".svg")
_MCAP_MAGIC = b"\x89MCAP0\r\n"


def _head(path: Path, n: int) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read(n)
    except OSError:
        return b""


def _is_our_bag(folder: Path) -> bool:
    """A bag folder holding only metadata.yaml and MCAP files written by sliding_force (and
the figure.png an older `plot` put there)."""
    names = [p.name for p in folder.iterdir()]
    mcaps = [folder / n for n in names if n.endswith(".mcap")]
    extra = [n for n in names if n != "metadata.yaml" and not n.endswith((".mcap", ".damaged"))
             and not (n == "figure.png" and is_ours(folder / n))]
    return bool(mcaps) and not extra and all(
        (h := _head(m, 512)).startswith(_MCAP_MAGIC) and MARK + b"/" in h for m in mcaps)


def is_ours(path: Path) -> bool:
    """True if ``path`` is an output this project writes: a bag of our writer, a CSV whose
    header is ``simulation.COLUMNS``, or a figure whose metadata names sliding_force."""
    if path.is_dir():
        return _is_our_bag(path)
    if not path.is_file():
        return False
    if path.suffix == ".csv":
        from sliding_force.core.simulation import COLUMNS

        return _head(path, 4096).split(b"\n", 1)[0].strip() == ",".join(COLUMNS).encode()
    if path.suffix in (*FIGURE_FORMATS, ".gif"):  # a GIF of plot --animate: a comment
        data = path.read_bytes()
        return MARK in data or OLD_MARK in data
    return False


def _writable(folder: Path) -> None:
    anc = folder
    while not anc.exists():
        anc = anc.parent
    if not anc.is_dir():
        raise UsageError(f"{folder}: cannot create it, {anc} is not a folder")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise UsageError(f"{folder}: cannot write there (permission denied on {anc})")


def check_targets(targets: Iterable[Path], replace: bool, flag: str = "--out") -> None:
    """Raise UsageError unless every target can be written without destroying anything:
    absent, or ours and ``replace``; and its folder writable."""
    for target in targets:
        if target.exists() or target.is_symlink():
            if not is_ours(target):
                raise UsageError(f"{target} exists and is not a sliding_force output; "
                                 f"refusing to replace it (choose another {flag})")
            if not replace:
                raise UsageError(f"{target} exists (an earlier sliding_force output); pass "
                                 f"--force to replace it, or choose another {flag}")
        _writable(target.parent)


def check_figure_name(path: Path, flag: str = "-o") -> None:
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise UsageError(f"{flag} {path}: unsupported figure format "
                         f"{path.suffix or '(none)'!r}; use {', '.join(FIGURE_FORMATS)}")


@contextlib.contextmanager
def atomic_file(target: Path) -> Iterator[Path]:
    """A temporary path beside ``target`` (same suffix); renamed over it on success,
    removed on failure."""
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=target.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_dir(target: Path) -> Iterator[Path]:
    """A path ``<tmp>/<target.name>`` (not yet created) beside ``target``; on success it
    replaces ``target`` (which ``check_targets`` allowed), on failure it is removed."""
    target.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}."))
    try:
        yield work / target.name
        if target.exists():
            os.rename(target, work / ".replaced")
        os.rename(work / target.name, target)
    finally:
        shutil.rmtree(work, ignore_errors=True)
