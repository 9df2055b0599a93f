"""Start the nodes as child processes (what a launch file does) and stop them cleanly.

Each child runs in its own session, so a Ctrl-C in the terminal reaches only ``run``, which
then stops the children in order: SIGINT, then SIGTERM, then SIGKILL after timeouts.
The last lines of each child's output are kept to say why it died.
"""

from __future__ import annotations

import collections
import ctypes
import json
import os
import re
import signal
import subprocess
import sys
import threading
from collections.abc import Callable

LOG_FORMAT = "[{severity}] [{time}] [{name}]: {message}"  # rcutils' default
# the INFO line each node logs at shutdown: "[INFO] [<time>] [<node>]: summary: {json}"
SUMMARY = re.compile(r"\[([\w.]+)\]: summary: (\{.*\})\s*$")
DIVERGED = re.compile(r"model diverged at t=([-+0-9.eE]+) s: (.*?); state")
ENTRY = "sliding_force.nodes.entry"  # quiet on Ctrl-C from the first instruction


def ros_env(base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment for a child node: AMENT_PREFIX_PATH defaults to this Python's prefix
    (a venv without a ROS install); DDS discovery settings are inherited, never forced."""
    env = dict(os.environ if base is None else base)
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    env["PYTHONUNBUFFERED"] = "1"
    env["RCUTILS_CONSOLE_OUTPUT_FORMAT"] = LOG_FORMAT  # what SUMMARY and the echo read
    return env


def _die_with_parent() -> None:
    """In the child, before exec: SIGTERM when `run` dies, even by SIGKILL (Linux
    prctl PR_SET_PDEATHSIG), so a killed `run` leaves no node behind."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        pass


class NodeProcess:
    """One node (or the composed pair) in a child process; output lines are collected by a
    reader thread, and each node's summary line by node name in ``summaries``."""

    def __init__(self, name: str, ros_args: list[str],
                 echo: Callable[[str, str], None] | None = None) -> None:
        self.name = name
        cmd = [sys.executable, "-m", ENTRY, name, "--ros-args", *ros_args]
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, env=ros_env(),
                                     start_new_session=True, text=True, bufsize=1,
                                     preexec_fn=_die_with_parent)
        self.pid = self.proc.pid
        self.tail: collections.deque[str] = collections.deque(maxlen=12)
        self.summaries: dict[str, dict] = {}
        self.diverged: tuple[float, str] | None = None
        self._echo = echo
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            line = line.rstrip("\n")
            m = SUMMARY.search(line)
            if m:
                try:
                    self.summaries[m.group(1).rsplit(".", 1)[-1]] = json.loads(m.group(2))
                except json.JSONDecodeError:
                    pass
                continue
            d = DIVERGED.search(line)
            if d:
                self.diverged = (float(d.group(1)), d.group(2))
            self.tail.append(line)
            if self._echo and ("[WARN]" in line or "[ERROR]" in line or "[FATAL]" in line
                               or "Traceback" in line):
                self._echo(self.name, line)

    @property
    def summary(self) -> dict | None:
        """The summary line of the node this process is named after (None: none yet)."""
        return self.summaries.get(self.name)

    def poll(self) -> int | None:
        return self.proc.poll()

    def describe_exit(self) -> str:
        rc = self.proc.returncode
        if rc is None:
            return "still running"
        if rc < 0:
            try:
                return f"killed by {signal.Signals(-rc).name}"
            except ValueError:
                return f"killed by signal {-rc}"
        return f"exit code {rc}"

    def stop(self, timeout: float = 5.0) -> int:
        """SIGINT, then SIGTERM, then SIGKILL; returns the exit code."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 2.0),
                          (signal.SIGKILL, 2.0)):
            if self.proc.poll() is not None:
                break
            try:
                self.proc.send_signal(sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(wait)
            except subprocess.TimeoutExpired:
                continue
        self.proc.wait()
        self._reader.join(1.0)
        return self.proc.returncode

    def wait_output(self, timeout: float = 1.0) -> None:
        """After the process exited: let the reader thread consume the rest."""
        self._reader.join(timeout)
