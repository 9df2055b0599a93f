"""``plot BAG --animate OUT.gif``: the arm and the force over time, as a GIF (matplotlib
animation, Pillow writer).

Left: the arm as the plant's markers draw it (core/scene.py, the one forward kinematics):
links, the sensor spring, the environment block at its deformation and at rest, the
measured (red) and desired (green) force arrows. Right: measured and desired force per axis
with a cursor at the frame's time. Frames are taken at ``fps`` per second of model time
(at most ``max_frames``: a longer run plays faster), so the GIF plays in model time.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402

from sliding_force.analysis.figures import CREATOR  # noqa: E402
from sliding_force.core.arm import Arm  # noqa: E402
from sliding_force.core.scene import arrow, block, scene, spring  # noqa: E402

BLOCK = 0.25  # m, as the markers draw it (sliding_force/markers.py)


class MarkedPillowWriter(PillowWriter):
    """PillowWriter whose GIF carries the project's mark as a comment (outputs.is_ours)."""

    def finish(self) -> None:
        self._frames[0].save(self.outfile, save_all=True, append_images=self._frames[1:],
                             duration=int(1000 / self.fps), loop=0,
                             comment=CREATOR.encode())


def frame_indices(t: np.ndarray, fps: float, max_frames: int) -> np.ndarray:
    """Row indices of the frames: one per 1/fps s of model time, at most ``max_frames``."""
    if len(t) == 0:
        return np.zeros(0, dtype=int)
    n = int(min(max_frames, max(2, np.floor((t[-1] - t[0]) * fps) + 1)))
    return np.unique(np.searchsorted(t, np.linspace(t[0], t[-1], n)).clip(0, len(t) - 1))


def animate_run(series: Mapping[str, np.ndarray], arm: Arm, out: str | Path, title: str,
                force_scale: float = 0.02, fps: float = 20.0, max_frames: int = 300,
                surface: tuple[float, float] | None = None) -> int:
    """Write the GIF of a run's time series (simulation.COLUMNS) to ``out``; the number of
    frames. ``surface``: a unilateral surface (core.scene.drawn_surface)."""
    t = series["t"]
    rows = frame_indices(t, fps, max_frames)
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(9.0, 4.0), gridspec_kw={"width_ratios": [1, 1.3]})
    fig.suptitle(title, fontsize=9)
    reach = arm.l1 + arm.l2
    ax.set_xlim(-0.3 * reach, 1.2 * reach)
    ax.set_ylim(-0.3 * reach, 1.2 * reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    links, = ax.plot([], [], "o-", color="0.45", lw=4, ms=6)
    sensor, = ax.plot([], [], color="y", lw=1)
    env, = ax.plot([], [], color="tab:blue", lw=2)
    rest, = ax.plot([], [], color="0.7", lw=1, ls=":")
    f_arrow, = ax.plot([], [], color="tab:red", lw=2, label="F_s")
    d_arrow, = ax.plot([], [], color="tab:green", lw=2, ls="--", label="F_d")
    ax.legend(loc="lower right", fontsize=7)
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes, fontsize=8, va="top")
    for axis, c in (("x", "tab:red"), ("y", "tab:purple")):
        axf.plot(t, series[f"Fm_{axis}"], color=c, lw=1, label=f"F_{axis}")
        axf.plot(t, series[f"Fd_{axis}"], color=c, lw=1, ls="--", label=f"F_d,{axis}")
    axf.set_xlabel("t (s)")
    axf.set_ylabel("force (N)")
    axf.legend(fontsize=7, loc="lower right")
    cursor = axf.axvline(t[0] if len(t) else 0.0, color="k", lw=0.8)
    fig.tight_layout()

    def col(name: str, i: int) -> float:
        return float(series[name][i])

    def draw(i: int) -> tuple:
        F, Fd = (col("Fm_x", i), col("Fm_y", i)), (col("Fd_x", i), col("Fd_y", i))
        sc = scene(arm, (col("q_1", i), col("q_2", i)), (col("xe_x", i), col("xe_y", i)), F, Fd,
                   surface=surface)
        links.set_data(*zip(sc.base, sc.elbow, sc.end, strict=True))
        sensor.set_data(*zip(*spring(sc.end, sc.tool, 0.03), strict=True))
        env.set_data(*zip(*block(sc, BLOCK), strict=True))
        rest.set_data(*zip(*block(sc, BLOCK, at_rest=True), strict=True))
        f_arrow.set_data(*zip(*arrow(sc.end, F, force_scale), strict=True))
        d_arrow.set_data(*zip(*arrow(sc.end, Fd, force_scale), strict=True))
        cursor.set_xdata([t[i], t[i]])
        label.set_text(f"t = {t[i]:.2f} s   |F_s| = {np.hypot(*F):.2f} N")
        return links, sensor, env, rest, f_arrow, d_arrow, cursor, label

    anim = FuncAnimation(fig, draw, frames=[int(i) for i in rows], blit=False)
    anim.save(str(out), writer=MarkedPillowWriter(fps=fps), dpi=72)
    plt.close(fig)
    return len(rows)
