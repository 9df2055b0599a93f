"""Both nodes with one parameter file: what `sliding-force run` starts (full ROS installs).

    ros2 launch sliding_force sliding_force.launch.py [params_file:=<file>]
        [mode:=realtime|lockstep] [namespace:=arm1] [composed:=true]

``params_file`` defaults to the installed config/example1_real_sensor.yaml: example 1's
design for a real sensor and a real clock (a declared one-period actuation delay, so an
effort has two periods to arrive across processes; docs/benchmarks.md). ``mode`` defaults
to the file's own (realtime for the real-sensor files, lockstep for the ideal-sensor
config/example1.yaml and example2.yaml, whose designs declare no actuation delay).
``composed:=true``
holds both nodes in one process on one executor (``sliding_force_composed``; same node
names, topics and parameters). Unlike `run`, nothing records metrics and the plant starts
as soon as the controller is connected (`paused` stays as in the file, false in the
generated ones). The launch ends when the plant's process exits (end of
`simulation.duration`, or divergence): the controller goes idle and exits by itself
(`exit_when_plant_done`), and everything left is shut down.
"""

import os  # noqa: I001  (ruff sees launch/ as first-party here)

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import (
    DeclareLaunchArgument,
    EmitEvent,
    OpaqueFunction,
    RegisterEventHandler,
)
from launch.conditions import IfCondition, UnlessCondition
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _shutdown_when_done(action):
    return RegisterEventHandler(OnProcessExit(target_action=action, on_exit=[
        EmitEvent(event=Shutdown(reason="plant_sim finished"))]))


def _nodes(context):
    params = LaunchConfiguration("params_file")
    namespace = LaunchConfiguration("namespace")
    composed = LaunchConfiguration("composed")
    mode = LaunchConfiguration("mode").perform(context)
    overrides = [{"mode": mode}] if mode else []  # "": the file's own mode
    apart = UnlessCondition(composed)
    # /clock is global by ROS convention; remapped to the relative `clock` it stays /clock in
    # the root namespace and becomes /<ns>/clock in a namespace, so lockstep suites run side
    # by side in one domain
    remap = [("/clock", "clock")]
    plant = Node(package="sliding_force", executable="plant_sim", name="plant_sim",
                 namespace=namespace, parameters=[params, *overrides], remappings=remap,
                 output="screen", condition=apart)
    controller = Node(package="sliding_force", executable="sliding_force_controller",
                      name="sliding_force_controller", namespace=namespace,
                      parameters=[params, *overrides, {"exit_when_plant_done": True}],
                      remappings=remap, output="screen", condition=apart)
    # no name=: it would rename both nodes; the overrides go to every node (/**)
    both = Node(package="sliding_force", executable="sliding_force_composed",
                namespace=namespace, parameters=[params, *overrides], remappings=remap,
                output="screen", condition=IfCondition(composed))
    return [plant, controller, both, _shutdown_when_done(plant), _shutdown_when_done(both)]


def generate_launch_description():
    share = get_package_share_directory("sliding_force")
    return LaunchDescription([
        DeclareLaunchArgument(
            "params_file",
            default_value=os.path.join(share, "config", "example1_real_sensor.yaml"),
            description="node parameter file for both nodes (`/**/plant_sim:` and "
                        "`/**/sliding_force_controller:` sections, e.g. from `sliding-force "
                        "param export`)"),
        DeclareLaunchArgument(
            "mode", default_value="", choices=["", "realtime", "lockstep"],
            description="timing: realtime (1 kHz wall clock) or lockstep (the plant waits "
                        "for each effort, publishes /clock); default '': the file's mode "
                        "(realtime in config/example*_real_sensor*.yaml, lockstep in "
                        "config/example1.yaml and example2.yaml)"),
        DeclareLaunchArgument(
            "namespace", default_value="",
            description="ROS namespace of both nodes and their topics (e.g. arm1)"),
        DeclareLaunchArgument(
            "composed", default_value="false",
            description="true: both nodes in one process on one executor"),
        OpaqueFunction(function=_nodes),
    ])
