"""ament_python package definition for sliding_force.

On a ROS 2 install, `colcon build` uses setup.cfg to put the node executables in
lib/sliding_force so that `ros2 run sliding_force plant_sim` finds them. In a venv,
`pip install -e .` puts the same entry points (and the `sliding-force` CLI) in .venv/bin.

`install` (what colcon's ament_python build runs) and `develop` (`colcon build
--symlink-install`) then compile the kernel into the installed tree's cache, as `make setup`
does for the venv, so the first run of an installed node loads it instead of compiling for
seconds while its plant waits (issue 26). SLIDING_FORCE_SKIP_WARMUP=1 skips it.
"""

import os
import subprocess
import sys
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup
from setuptools.command.develop import develop
from setuptools.command.install import install

PACKAGE = "sliding_force"
HERE = Path(__file__).resolve().parent
# core/warmup.py reads its scenarios beside the package, which an install tree does not have
WARM = ("import sys, pathlib, sliding_force.core.warmup as w; "
        "w.SCENARIOS = pathlib.Path(sys.argv[1]); w.main()")


def warm_kernel(lib: str) -> None:
    """Compile the kernel into the cache of the copy of the package under ``lib``."""
    if os.environ.get("SLIDING_FORCE_SKIP_WARMUP"):
        print("sliding_force: kernel warm-up skipped (SLIDING_FORCE_SKIP_WARMUP)")
        return
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (lib, os.environ.get("PYTHONPATH", "")) if p))
    subprocess.run([sys.executable, "-c", WARM, str(HERE / "config" / "scenarios")],
                   env=env, check=True, cwd=lib)


class Install(install):
    def run(self) -> None:
        super().run()
        if self.root is None:  # not a wheel's staging tree: the cache would not move with it
            warm_kernel(self.install_lib)


class Develop(develop):
    def run(self) -> None:
        super().run()
        if not self.uninstall:
            warm_kernel(str(HERE))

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
    cmdclass={"install": Install, "develop": Develop},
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
