"""``sliding_force_composed``: ``plant_sim`` and ``sliding_force_controller`` in one process.

The composed layout, as a ROS component container holds nodes: still two nodes with their own
names, topics, parameters and services (every ROS tool sees them as in the two-process
layout), on one executor in one thread. Their messages stay inside the process, so a sample
costs one thread's wake-ups instead of two processes' on a shared 2-core machine. Timing is
unchanged: in realtime the plant's ticks never wait for the controller (a missed deadline is
a held effort); lockstep gives the same samples as the two processes. Both nodes read the same
``--ros-args`` (a parameter file keyed by node name); ``thread_priority`` and
``cpu_affinity`` apply to the whole process (the highest priority, the union of the CPUs).
The process ends when the plant finishes; its exit code is the plant's.
"""

from __future__ import annotations

import sys

from sliding_force.nodes import runtime


def main(args: list[str] | None = None) -> int:
    from sliding_force.nodes.controller_node import ControllerNode
    from sliding_force.nodes.plant_node import PlantNode

    return runtime.run_nodes([PlantNode, ControllerNode], args)


if __name__ == "__main__":
    sys.exit(main())
