"""Parameters: declared from the schema, live sets through `sliding-force param` (valid,
invalid, non-passive, read-only), and a gain change that keeps the controller's state."""

from __future__ import annotations

import signal
from concurrent.futures import ThreadPoolExecutor

from ros_helpers import (
    DDS_TIMING,
    EXAMPLE1,
    children,
    cli,
    kill_all,
    next_domain,
    none_alive,
    start_cli,
    wait_for_line,
)

pytestmark = DDS_TIMING


def test_live_sets_through_the_param_command():
    d = next_domain()
    # lockstep: deterministic, so the run lasts while we tune (realtime could diverge on a
    # loaded machine); the parameter services are the same in both modes
    run = start_cli(d, "run", "--scenario", str(EXAMPLE1), "--duration", "120",
                    "--mode", "lockstep")
    kids: list[int] = []
    try:
        wait_for_line(run.stderr, "loop closed", 30)
        kids = children(run.pid)
        assert len(kids) == 2
        c = "sliding_force_controller"

        def controller_gain() -> None:  # ordered: a valid set, an invalid one, the value
            r = cli(d, "param", "set", c, "controller.Lambda", "[2.0, 2.0]")
            assert (r.returncode, r.stdout.strip()) == (0, "Set parameter successful"), (
                r.stderr)
            r = cli(d, "param", "set", c, "controller.Lambda", "[-1.0, 2.0]")
            assert r.returncode == 1
            assert r.stderr.startswith("Setting parameter failed: controller.Lambda: -1 is "
                                       "out of range"), r.stderr
            r = cli(d, "param", "get", c, "controller.Lambda")
            assert r.stdout.strip() == "Double values are: array('d', [2.0, 2.0])"

        def plant_stiffness() -> None:  # a non-passive environment is refused, unchanged
            r = cli(d, "param", "set", "plant_sim", "environment.stiffness",
                    "[[-5, 0], [0, 100]]")
            assert r.returncode == 1 and "Setting parameter failed: " in r.stderr
            assert "environment" in r.stderr, r.stderr
            r = cli(d, "param", "get", "plant_sim", "environment.stiffness")
            assert "[1000.0, 0.0, 0.0, 1000.0]" in r.stdout

        def read_only() -> None:
            r = cli(d, "param", "set", "plant_sim", "arm.lengths", "[2.0, 2.0]")
            assert r.stderr.strip() == ("Setting parameter failed: Trying to set a read-only "
                                        "parameter: arm.lengths.")

        def dump_and_list() -> None:
            r = cli(d, "param", "dump", "plant_sim")
            assert r.stdout.startswith("/plant_sim:\n  ros__parameters:\n")
            assert "stiffness" in r.stdout
            r = cli(d, "param", "list", c)
            assert "  controller.Lambda" in r.stdout.splitlines()

        def dump_then_load() -> None:
            """`ros2 param dump` then `ros2 param load` (the same YAML, the same rclpy call):
            only the read-only parameters are refused; the doubles written without a point
            (1e-05) and the empty integer list load as what they are (issue 26)."""
            import json
            import subprocess
            import sys
            import tempfile

            from ros_helpers import ROOT, ros_env

            r = cli(d, "param", "dump", c)
            assert r.returncode == 0, r.stderr
            assert "cpu_affinity: []" in r.stdout and "e-0" in r.stdout  # the cases at stake
            with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
                f.write(r.stdout)
                f.flush()
                load = subprocess.run([sys.executable, str(ROOT / "test" / "tools" /
                                                           "param_load.py"), f"/{c}", f.name],
                                      env=ros_env(d), capture_output=True, text=True,
                                      timeout=60, cwd=ROOT)
            assert load.returncode == 0, load.stderr
            results = json.loads(load.stdout)
            refused = {n: why for n, (ok, why) in results.items() if not ok}
            assert len(results) > 50 and all("read-only" in why for why in refused.values()), (
                refused)
            assert "estimator.mu" not in refused and "cpu_affinity" in refused

        # independent clients at once (each is a process that discovers the graph)
        with ThreadPoolExecutor(4) as pool:
            for job in [pool.submit(f) for f in (controller_gain, plant_stiffness, read_only,
                                                 dump_and_list)]:
                job.result()
        dump_then_load()  # after the sets: what it dumps is what it loads back
        assert run.poll() is None, "run ended while being tuned"
        run.send_signal(signal.SIGINT)  # Ctrl-C
        _, err = run.communicate(timeout=20)
        assert run.returncode == 130, err
        assert "Traceback" not in err, err
        assert none_alive(kids), "orphan node processes"
    finally:
        if run.poll() is None:
            run.kill()
        kill_all(kids)


def test_in_process_checks():
    """Lockstep determinism, gain change, reference override, effort rejection: run in a
    fresh interpreter (see nodes_inproc_checks.py)."""
    import subprocess
    import sys

    from ros_helpers import ROOT

    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        "test/nodes_inproc_checks.py"], cwd=ROOT, capture_output=True,
                       text=True, timeout=240)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
