"""The nodes' executables: Ctrl-C is quiet from their first instruction on.

Importing a node module loads rclpy, numpy and the compiled kernel (0.4 s from a warm cache,
seconds from a cold one); a SIGINT meanwhile raised ``KeyboardInterrupt`` inside an import and
printed its traceback (rc 254 through ``ros2 run``). These entry points (setup.py's console
scripts, and ``python -m sliding_force.nodes.entry NAME`` for `run`'s children) install a
handler before anything else is imported: until the node's own handlers take over
(``runtime.run_nodes``), SIGINT or SIGTERM ends the process at once with exit code 0, as a
Ctrl-C of a running node does (``ros2 launch`` reports a non-zero exit as a death).
"""

from __future__ import annotations

import importlib
import signal
import sys

MODULES = {"plant_sim": "sliding_force.nodes.plant_node",
           "sliding_force_controller": "sliding_force.nodes.controller_node",
           "sliding_force_composed": "sliding_force.nodes.composed"}


def _quiet(signum: int, _frame: object) -> None:
    raise SystemExit(0)


def _run(name: str) -> int:
    previous = {sig: signal.signal(sig, _quiet) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        main = importlib.import_module(MODULES[name]).main
    except SystemExit:
        return 0
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return main()


def plant_sim() -> int:
    return _run("plant_sim")


def sliding_force_controller() -> int:
    return _run("sliding_force_controller")


def sliding_force_composed() -> int:
    return _run("sliding_force_composed")


if __name__ == "__main__":
    sys.exit(_run(sys.argv.pop(1)))
