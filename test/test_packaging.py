"""Installed layout (colcon build from the venv's colcon) and generated files up to date."""

from __future__ import annotations

import os
import py_compile
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from sliding_force.nodes.export import export_scenario, parameters_markdown

ROOT = Path(__file__).resolve().parents[1]
COLCON = Path(sys.prefix) / "bin" / "colcon"
PACKAGE_FILES = ("setup.py", "setup.cfg", "package.xml", "resource", "sliding_force", "config",
                 "launch", "README.md")


@pytest.mark.parametrize("name", ["example1", "example2", "example1_real_sensor",
                                  "example2_real_sensor", "example1_real_sensor_dds",
                                  "example1_real_sensor_robust", "approach_real_sensor",
                                  "press_release_real_sensor"])
def test_node_parameter_files_match_the_generator(name):
    committed = (ROOT / "config" / f"{name}.yaml").read_text()
    generated = export_scenario(ROOT / "config" / "scenarios" / f"{name}.yaml")
    assert committed == generated, (f"config/{name}.yaml is stale: run `sliding-force param "
                                    f"export config/scenarios/{name}.yaml -o config/{name}.yaml`")


def test_parameters_doc_is_up_to_date():
    assert (ROOT / "docs" / "parameters.md").read_text() == parameters_markdown(), (
        "docs/parameters.md is stale: run `sliding-force param docs -o docs/parameters.md`")


def test_launch_file_compiles(tmp_path):
    py_compile.compile(str(ROOT / "launch" / "sliding_force.launch.py"),
                       cfile=str(tmp_path / "launch.pyc"), doraise=True)


def test_launch_file_defaults_match_example1_real_sensor():
    """The launch file's default file is config/example1_real_sensor.yaml (the design that
    holds across processes in realtime), its default mode the file's own ('': no override),
    and it
    ends with the plant (OnProcessExit → Shutdown); launch_ros is not installable here, so the
    file is read, not run."""
    import ast

    import yaml

    tree = ast.parse((ROOT / "launch" / "sliding_force.launch.py").read_text())
    args = {}
    for call in ast.walk(tree):
        if isinstance(call, ast.Call) and getattr(call.func, "id", "") == "DeclareLaunchArgument":
            kw = {k.arg: k.value for k in call.keywords}
            args[call.args[0].value] = kw
    assert set(args) >= {"mode", "params_file", "namespace"}
    assert all("description" in kw for kw in args.values())
    default = args["params_file"]["default_value"]
    assert [getattr(a, "value", None) for a in default.args][-2:] == [
        "config", "example1_real_sensor.yaml"]
    doc = yaml.safe_load((ROOT / "config" / "example1_real_sensor.yaml").read_text())
    assert doc["/**/plant_sim"]["ros__parameters"]["mode"] == "realtime"
    assert args["mode"]["default_value"].value == ""
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    assert {"OnProcessExit", "Shutdown", "EmitEvent"} <= names


def _colcon_build(tmp_path: Path, warm: bool) -> tuple[subprocess.CompletedProcess, Path]:
    """colcon build of a copy of the package in a workspace under ``tmp_path``: (the build,
    the install tree of the package); ``warm``: with the install-time kernel compilation."""
    src = tmp_path / "ws" / "src" / "sliding_force"
    src.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    for name in PACKAGE_FILES:
        p = ROOT / name
        if p.is_dir():
            shutil.copytree(p, src / name, ignore=ignore)
        elif p.exists():
            shutil.copy2(p, src / name)
    from colcon_core.package_identification import (
        get_package_identification_extensions,
        identify,
    )

    desc = identify(get_package_identification_extensions(), str(src))
    assert (desc.type, desc.name) == ("ros.ament_python", "sliding_force")
    ws = tmp_path / "ws"
    env = dict(os.environ)
    if not warm:
        env["SLIDING_FORCE_SKIP_WARMUP"] = "1"
    r = subprocess.run([str(COLCON), "build", "--event-handlers", "console_direct+"], cwd=ws,
                       capture_output=True, text=True, timeout=900, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    return r, ws / "install" / "sliding_force"


def test_colcon_build_installs_an_ament_python_package(tmp_path):
    """The install tree (without the kernel's compilation, which the slow test below
    checks: the hook that runs it says it was skipped)."""
    if not COLCON.exists():
        pytest.skip("colcon not installed in this environment")
    r, inst = _colcon_build(tmp_path, warm=False)
    assert "kernel warm-up skipped" in r.stdout + r.stderr
    for rel in ("lib/sliding_force/plant_sim", "lib/sliding_force/sliding_force_controller",
                "lib/sliding_force/sliding_force_composed",
                "share/ament_index/resource_index/packages/sliding_force",
                "share/sliding_force/package.xml", "share/sliding_force/config/example1.yaml",
                "share/sliding_force/config/example2.yaml",
                "share/sliding_force/config/scenarios/example1.yaml",
                *(f"share/sliding_force/config/sweeps/{f.name}"
                  for f in sorted((ROOT / "config" / "sweeps").glob("*.yaml"))),
                "share/sliding_force/config/foxglove/sliding_force.json",
                "share/sliding_force/launch/sliding_force.launch.py"):
        assert (inst / rel).exists(), rel


@pytest.mark.slow
def test_colcon_build_compiles_the_kernel_into_the_install_tree(tmp_path):
    """The first run of an installed node loads the kernel instead of compiling it while its
    plant waits (issue 26): the build leaves the cache of the installed copy filled."""
    if not COLCON.exists():
        pytest.skip("colcon not installed in this environment")
    r, inst = _colcon_build(tmp_path, warm=True)
    assert "kernel compiled and cached in" in r.stdout + r.stderr
    caches = list(inst.glob("lib/python*/site-packages/sliding_force/core/kernel/__pycache__/"
                            "kernel-*"))
    assert len(caches) == 1 and any(caches[0].rglob("*.nbi")), caches
