"""Where a long lockstep run's per-sample cost goes, early against late: sampled stacks of each
node over a window at the start and one at the end, compared by share (not by seconds, which
the box's other load inflates). What grows with the run shows as a share that grows.

    python bench/soak_profile.py --py-spy PATH [--duration 300] [--window 20] [--top 12]

py-spy (a sampling profiler, not a dependency of this project: install it anywhere and pass
its path) records each node process for ``--window`` s of wall time after 30 s and again
ending ``--window`` s before the run's end (estimated from the lockstep rate of the first
window). Prints, per node, the functions with the largest share of samples (self time) in
either window, early and late, and the last lines ``<node>.top_growth=<function>:<late/early>``
for the function whose share grew most.
"""

from __future__ import annotations

import argparse
import collections
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "test"))

from ros_helpers import children  # noqa: E402


def _cmdline(pid: int) -> str:
    return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()


def record(py_spy: str, pid: int, seconds: float, out: Path) -> None:
    subprocess.run([py_spy, "record", "--pid", str(pid), "--duration", str(int(seconds)),
                    "--format", "raw", "--output", str(out), "--nonblocking", "--rate", "200"],
                   capture_output=True, check=False)


def shares(raw: Path) -> dict[str, float]:
    """Self-time share of each function (its frame at the top of a stack)."""
    count: collections.Counter[str] = collections.Counter()
    total = 0
    for line in raw.read_text().splitlines() if raw.exists() else ():
        stack, _, n = line.rpartition(" ")
        leaf = stack.split(";")[-1]
        count[leaf] += int(n)
        total += int(n)
    return {f: c / total for f, c in count.items()} if total else {}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--py-spy", required=True, help="path of the py-spy executable")
    ap.add_argument("--duration", type=float, default=300.0, help="model time (s)")
    ap.add_argument("--window", type=float, default=20.0, help="wall s per recording")
    ap.add_argument("--top", type=int, default=12)
    a = ap.parse_args()
    run = subprocess.Popen([sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario",
                            str(ROOT / "config" / "scenarios" / "example1.yaml"), "--mode",
                            "lockstep", "--duration", str(a.duration)], cwd=ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    progress: list[tuple[float, float]] = []

    def read() -> None:
        for line in run.stderr:
            if line.startswith("run: t ="):
                progress.append((time.monotonic(), float(line.split()[3])))

    threading.Thread(target=read, daemon=True).start()
    while not progress and run.poll() is None:
        time.sleep(0.2)
    kids = children(run.pid)
    nodes = {("plant" if " plant_sim " in _cmdline(p) else "controller"): p for p in kids}
    with tempfile.TemporaryDirectory() as tmp:
        out = {}
        time.sleep(30.0)
        for when in ("early", "late"):
            if when == "late":
                (t0, m0), (t1, m1) = progress[0], progress[-1]
                rate = (m1 - m0) / max(1e-9, t1 - t0)
                left = (a.duration - m1) / max(rate, 1e-9) - 2 * a.window
                time.sleep(max(0.0, left))
            threads = [threading.Thread(target=record, args=(
                a.py_spy, pid, a.window, Path(tmp) / f"{name}_{when}.txt"))
                for name, pid in nodes.items()]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            for name in nodes:
                out[(name, when)] = shares(Path(tmp) / f"{name}_{when}.txt")
        run.wait()
    growth = {}
    for name in nodes:
        early, late = out[(name, "early")], out[(name, "late")]
        top = sorted(set(early) | set(late), key=lambda f: -max(early.get(f, 0), late.get(f, 0)))
        print(f"{name}: share of samples, early -> late")
        for f in top[:a.top]:
            print(f"  {100 * early.get(f, 0):5.1f} % -> {100 * late.get(f, 0):5.1f} %  {f}")
        grown = max(top[:a.top], key=lambda f: late.get(f, 0) / max(early.get(f, 0), 1e-3))
        growth[name] = (grown, late.get(grown, 0) / max(early.get(grown, 0), 1e-3))
    for name, (f, r) in growth.items():
        print(f"{name}.top_growth={f}:{r:.2f}")


if __name__ == "__main__":
    main()
