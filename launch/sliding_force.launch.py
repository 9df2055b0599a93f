"""Both nodes with one parameter file: what `sliding-force run` starts (full ROS installs).

    ros2 launch sliding_force sliding_force.launch.py params_file:=<file> mode:=lockstep
    ros2 launch sliding_force sliding_force.launch.py composed:=true

``params_file`` defaults to the installed config/example1.yaml. ``composed:=true`` holds both
nodes in one process on one executor (``sliding_force_composed``; same node names, topics and
parameters). Unlike `run`, nothing records metrics and the plant starts as soon as the
controller is connected (`paused` stays as in the file, false in the generated ones).
"""

import os  # noqa: I001  (ruff sees launch/ as first-party here)

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    share = get_package_share_directory("sliding_force")
    params = LaunchConfiguration("params_file")
    mode = LaunchConfiguration("mode")
    composed = LaunchConfiguration("composed")
    overrides = {"mode": mode}
    apart = UnlessCondition(composed)
    return LaunchDescription([
        DeclareLaunchArgument("params_file",
                              default_value=os.path.join(share, "config", "example1.yaml")),
        DeclareLaunchArgument("mode", default_value="lockstep",
                              description="realtime or lockstep"),
        DeclareLaunchArgument("composed", default_value="false",
                              description="true: both nodes in one process on one executor"),
        Node(package="sliding_force", executable="plant_sim", name="plant_sim",
             parameters=[params, overrides], output="screen", condition=apart),
        Node(package="sliding_force", executable="sliding_force_controller",
             name="sliding_force_controller", parameters=[params, overrides],
             output="screen", condition=apart),
        # no name=: it would rename both nodes; the overrides go to every node (/**)
        Node(package="sliding_force", executable="sliding_force_composed",
             parameters=[params, overrides], output="screen",
             condition=IfCondition(composed)),
    ])
