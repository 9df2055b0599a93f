"""A node that dies mid-run: `run` stops the other, names the dead one, exits non-zero."""

from __future__ import annotations

import math
import os
import signal
import time
from pathlib import Path

from ros_helpers import (
    DDS_TIMING,
    EXAMPLE1,
    children,
    kill_all,
    next_domain,
    none_alive,
    start_cli,
    wait_for_line,
)

pytestmark = DDS_TIMING


def _cmdline(pid: int) -> str:
    return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()


def test_killed_controller_stops_the_run():
    d = next_domain()
    run = start_cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "120",
                    "--mode", "lockstep")
    kids: list[int] = []
    try:
        wait_for_line(run.stderr, "loop closed", 30)
        kids = children(run.pid)
        ctrl = [p for p in kids if "sliding_force_controller" in _cmdline(p)]
        assert len(ctrl) == 1 and len(kids) == 2
        time.sleep(0.5)
        os.kill(ctrl[0], signal.SIGKILL)
        out, err = run.communicate(timeout=30)
        assert run.returncode == 1
        assert "run: sliding_force_controller died (killed by SIGKILL)" in err, err
        assert "its last output" in err
        assert "Traceback" not in err
        assert out == ""  # no metrics for a failed run
        assert none_alive(kids), "orphan node processes"
    finally:
        if run.poll() is None:
            run.kill()
        kill_all(kids)


def test_killed_plant_sends_the_controller_safe_and_leaves_a_readable_bag(tmp_path: Path):
    from sliding_force.bag import read_messages

    d = next_domain()
    bag = tmp_path / "plant_killed"
    # The PI baseline tolerates the deadline misses of a loaded machine; the point here is
    # the controller's watchdog, not the law.
    scenario = tmp_path / "pi.yaml"
    scenario.write_text(EXAMPLE1.read_text().replace("controller:\n",
                                                     "controller:\n  type: pi\n", 1))
    run = start_cli(d, "run", "--scenario", str(scenario), "--duration", "60",
                    "--mode", "realtime", "--record", str(bag))
    kids: list[int] = []
    try:
        wait_for_line(run.stderr, "loop closed", 30)
        kids = children(run.pid)
        plant = [p for p in kids if "plant_sim" in _cmdline(p)]
        assert len(plant) == 1
        wait_for_line(run.stderr, "run: t =", 30)  # t = 0 at the start
        wait_for_line(run.stderr, "run: t =", 30)  # the next report, ~2 s of wall later
        os.kill(plant[0], signal.SIGKILL)
        out, err = run.communicate(timeout=30)
        assert run.returncode == 1
        assert "run: plant_sim died (killed by SIGKILL)" in err, err
        assert "going safe" in err  # the controller's watchdog, echoed by run
        assert "Traceback" not in err
        assert none_alive(kids), "orphan node processes"
        efforts = [m.message.data for m in read_messages(bag, ["/effort_controller/commands"])]
        assert len(efforts) > 300
        assert all(math.isfinite(v) for e in efforts for v in e)
        # run waits 0.3 s before stopping the controller: its watchdog (20 ms), hold (10 ms)
        # and decay (20 ms time constant) bring the effort to ~0 by then
        assert max(abs(v) for v in efforts[-1]) < 1e-3 * max(abs(v) for e in efforts for v in e)
    finally:
        if run.poll() is None:
            run.kill()
        kill_all(kids)
