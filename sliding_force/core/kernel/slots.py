"""Declared layouts of the kernel's flat arrays: each slot is named once, with its size, in
order, and its offset follows from the slots declared before it.

    _p = Slots(start=SHARED)   # a block after the shared one
    P_HE = _p(4)               # H_e, row-major 2×2
    P_NSUB = _p()              # one value
    P_SIZE = _p.size

The offsets are plain module-level integers, which numba folds into constants of the
compiled code. A block repeated per axis (the observer's) is a layout of its own, and its
size is the stride: ``S_OBS = _s(2 * OBS_SIZE)``, axis i at ``S_OBS + i * OBS_SIZE``.
"""

from __future__ import annotations

from collections.abc import Sequence


class Slots:
    """Offsets of consecutive slots of a flat array, handed out in declaration order."""

    def __init__(self, start: int = 0) -> None:
        self.size = start

    def __call__(self, size: int = 1) -> int:
        """The offset of the next slot of ``size`` values."""
        if size < 1:
            raise ValueError(f"a slot holds at least one value, not {size}")
        offset = self.size
        self.size += size
        return offset

    def each(self, names: Sequence[str]) -> tuple[int, ...]:
        """One single-value slot per name, in order (e.g. the fault counters)."""
        return tuple(self() for _ in names)


class Columns(Slots):
    """A row's slots with the names of its columns: ``R_F = row("F", ("x", "y"))`` declares
    the columns F_x, F_y and returns the offset of F_x."""

    def __init__(self) -> None:
        super().__init__()
        self.names: list[str] = []

    def column(self, name: str, parts: Sequence[str] = ()) -> int:
        """The offset of column ``name`` (one value) or of its first part (one per part)."""
        if parts:
            self.names.extend(f"{name}_{p}" for p in parts)
        else:
            self.names.append(name)
        return self(max(1, len(parts)))


def codes(choices: Sequence[str]) -> range:
    """The integer codes of a choice list, in its order: ``SIGN, SATURATION =
    codes(SWITCHINGS)`` (the unpacking fails if a name is missing or added)."""
    return range(len(choices))
