"""Helpers for the tests that start real node processes over DDS.

Every test gets its own ROS_DOMAIN_ID (120–230, or the range ``lo-hi`` in
``SLIDING_FORCE_TEST_DOMAINS`` so that two suites on one machine stay apart) and discovery
stays on localhost.
"""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE1 = ROOT / "config" / "scenarios" / "example1.yaml"
CLI = [sys.executable, "-m", "sliding_force.cli.main"]
_ids = itertools.count()

# Real processes timed over DDS on a shared 2-core machine: a scheduling hiccup
# is retried (twice) rather than failing the suite; a real failure fails all three.
DDS_TIMING = pytest.mark.flaky(reruns=2, reruns_delay=2)


def ros_env(domain: int) -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["ROS_DOMAIN_ID"] = str(domain)
    env["PYTHONUNBUFFERED"] = "1"
    return env


def _domain_range() -> tuple[int, int]:
    lo, _, hi = os.environ.get("SLIDING_FORCE_TEST_DOMAINS", "120-230").partition("-")
    return int(lo), int(hi)


def next_domain() -> int:
    """A domain id in the test range (default 120–230), distinct per test (offset by the
    pytest process id)."""
    lo, hi = _domain_range()
    return lo + (os.getpid() * 7 + next(_ids)) % (hi - lo + 1)


def use_domain(monkeypatch, domain: int) -> None:
    for k, v in ros_env(domain).items():
        monkeypatch.setenv(k, v)


def cli(domain: int, *args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([*CLI, *args], env=ros_env(domain), capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def start_cli(domain: int, *args: str) -> subprocess.Popen:
    return subprocess.Popen([*CLI, *args], env=ros_env(domain), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT,
                            start_new_session=True)


def wait_for_line(stream, needle: str, timeout: float) -> list[str]:
    """Read lines until one contains ``needle``; returns the lines read (raises on EOF)."""
    lines: list[str] = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = stream.readline()
        if not line:
            raise AssertionError(f"stream ended before {needle!r}: {''.join(lines)}")
        lines.append(line)
        if needle in line:
            return lines
    raise AssertionError(f"no {needle!r} within {timeout} s: {''.join(lines)}")


def children(pid: int) -> list[int]:
    """Process ids whose parent is ``pid``."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def none_alive(pids: list[int], timeout: float = 0.5) -> bool:
    """True once none of ``pids`` is alive (polled every 20 ms), False after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while any(alive(p) for p in pids):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


NODE_MODULES = {"plant_sim": "sliding_force.nodes.plant_node",
                "sliding_force_controller": "sliding_force.nodes.controller_node"}


def start_node(name: str, params_file: Path, domain: int) -> subprocess.Popen:
    """One node process (``NODE_MODULES``) on a parameter file, its log on stdout (text)."""
    return subprocess.Popen([sys.executable, "-m", NODE_MODULES[name], "--ros-args",
                             "--params-file", str(params_file)], env=ros_env(domain),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            cwd=ROOT, start_new_session=True)


def interrupt_all(procs: list[subprocess.Popen], timeout: float = 10.0) -> None:
    """SIGINT each process still running and wait up to ``timeout`` s for it, else kill it."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def kill_all(pids: list[int]) -> None:
    for pid in pids:
        if alive(pid):
            os.kill(pid, signal.SIGKILL)
