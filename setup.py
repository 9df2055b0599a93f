"""ament_python package definition for sliding_force.

On a ROS 2 install, `colcon build` uses setup.cfg to put the node executables in
lib/sliding_force so that `ros2 run sliding_force plant_sim` finds them. In a venv,
`pip install -e .` puts the same entry points (and the `sliding-force` CLI) in .venv/bin.
"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "sliding_force"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/config/scenarios", glob("config/scenarios/*.yaml")),
        (f"share/{PACKAGE}/config/sweeps", glob("config/sweeps/*.yaml")),
        (f"share/{PACKAGE}/config/foxglove", glob("config/foxglove/*.json")),
        (f"share/{PACKAGE}/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="sliding_force maintainers",
    maintainer_email="maintainers@sliding-force.dev",
    description="Sliding-mode force control with adaptive stiffness estimation (ROS 2 Jazzy).",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            # sliding_force.nodes.entry: Ctrl-C is quiet even while the node imports
            "plant_sim = sliding_force.nodes.entry:plant_sim",
            "sliding_force_controller = sliding_force.nodes.entry:sliding_force_controller",
            "sliding_force_composed = sliding_force.nodes.entry:sliding_force_composed",
            "sliding-force = sliding_force.cli.main:main",
        ],
    },
)
