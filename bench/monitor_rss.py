"""Peak memory of `run`'s own process (the monitor), not of the nodes it starts.

    python bench/monitor_rss.py [--scenario config/scenarios/example1.yaml] [--seconds 12]
        [--duration 12] [--record] [--runs 3]

Starts ``sliding-force run --mode lockstep`` and reads VmHWM (the peak resident set) of that
process from /proc every 0.1 s until ``--seconds`` of wall time have passed or it ended. The
last lines are ``peak_rss_mb=`` (the median over the runs) and ``numba_loaded=`` (whether the
process had numba mapped: /proc/PID/maps names its shared objects).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _status_kb(pid: int, key: str) -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def _has_numba(pid: int) -> bool:
    try:
        return "numba" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


def one_run(scenario: Path, seconds: float, duration: float, record: bool) -> tuple[float, bool]:
    """(peak RSS in MB over the first ``seconds`` of the run, numba mapped)."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "sliding_force.cli.main", "run", "--scenario",
               str(scenario), "--mode", "lockstep", "--duration", str(duration), "--json"]
        if record:
            cmd += ["--record", str(Path(tmp) / "bag")]
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        peak, numba = 0, False
        end = time.monotonic() + seconds
        while time.monotonic() < end and proc.poll() is None:
            hwm = _status_kb(proc.pid, "VmHWM")
            if hwm is not None:
                peak = max(peak, hwm)
                numba = numba or _has_numba(proc.pid)
            time.sleep(0.1)
        proc.terminate()
        proc.wait(30)
    return peak / 1024.0, numba


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path,
                    default=ROOT / "config" / "scenarios" / "example1.yaml")
    ap.add_argument("--seconds", type=float, default=12.0, help="wall time watched (s)")
    ap.add_argument("--duration", type=float, default=12.0, help="model time run (s)")
    ap.add_argument("--record", action="store_true", help="run --record as well")
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    peaks, numba = [], False
    for i in range(a.runs):
        peak, n = one_run(a.scenario, a.seconds, a.duration, a.record)
        peaks.append(peak)
        numba = numba or n
        print(f"run {i + 1}: peak RSS {peak:.1f} MB, numba {'loaded' if n else 'not loaded'}")
    print(f"peak_rss_mb={statistics.median(peaks):.1f}")
    print(f"numba_loaded={numba}")


if __name__ == "__main__":
    main()
