"""The command line as a user runs it (python -m robodyn, the robodyn and robodyn_bench console
scripts), and the arguments `robodyn bench` hands to the benchmark executable."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import robodyn as rd
from robodyn import cli

SCRIPTS = Path(sys.executable).parent


def run(*args, command=(sys.executable, "-m", "robodyn")):
    return subprocess.run([*command, *args], capture_output=True, text=True, timeout=300)


def num(x):
    """A number as the CLI prints it: 6 significant digits."""
    return f"{x + 0.0:.6g}"


def section(out, heading):
    """The lines after the one starting with `heading`, up to the next blank line."""
    lines = out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith(heading)) + 1
    end = next((k for k in range(start, len(lines)) if not lines[k].strip()), len(lines))
    return lines[start:end]


def printed_matrix(out, heading):
    rows = [line.strip()[1:-1].split() for line in section(out, heading) if line.strip().startswith("[")]
    return np.array(rows, dtype=float)


def eigenvalue_range(out):
    line = next(line for line in section(out, "M(q) at home") if "eigenvalues in" in line)
    low, high = line.split("[")[1].split("]")[0].split(", ")
    return float(low), float(high)


def joint_row(out, name):
    return next(line.split() for line in section(out, "joints") if line.split()[0] == name)


# a revolute joint about y with 0 outside its limits, a prismatic slider along the arm, a tool
ARM_URDF = """<?xml version="1.0"?>
<robot name="swing_arm">
  <link name="world"/>
  <link name="arm">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="swing" type="revolute">
    <parent link="world"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="0.5" upper="1.5" velocity="2.0" effort="40.0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="arm"/><child link="slider"/><origin xyz="1.0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.3" velocity="0.5" effort="100.0"/>
  </joint>
  <joint name="tool_mount" type="fixed"><parent link="slider"/><child link="tool"/></joint>
</robot>
"""
G0 = 9.81


@pytest.fixture
def arm_urdf(tmp_path):
    path = tmp_path / "swing_arm.urdf"
    path.write_text(ARM_URDF)
    return path


def test_inspect_puma560():
    result = run("inspect", "puma560")
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "puma560: 6 dof, total mass 23.45 kg" in out
    for name in (f"joint{i}" for i in range(1, 7)):
        assert name in out
    assert "q = 0 (within all joint limits)" in out
    # g(qz) of the Robotics Toolbox, Corke RVC §9.2: gravload(qz) = 0 37.4837 0.2489 0 0 0
    assert joint_row(out, "joint2")[-4:] == [num(-45 * math.pi / 180), num(225 * math.pi / 180), "inf", "inf"]
    puma = rd.models.puma560()
    M = puma.mass_matrix(np.zeros(6))
    np.testing.assert_allclose(printed_matrix(out, "M(q) at home"), M, rtol=1e-5, atol=1e-10)
    np.testing.assert_allclose(eigenvalue_range(out), np.linalg.eigvalsh(M)[[0, -1]], rtol=1e-5)
    np.testing.assert_allclose(printed_matrix(out, "g(q) at home"), [[0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0]], atol=1e-4)


def test_inspect_urdf_uses_the_mid_range_when_zero_is_outside_the_limits(arm_urdf):
    result = run("inspect", str(arm_urdf))
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert ": 2 dof, total mass 2.5 kg" in out
    assert "mid-range of the limits for swing" in out and "q = [1, 0]" in out
    # at q = (1, 0): the slider's point mass is 1 m from the axis, sliding along the arm
    M11 = 0.1 + 2.0 * 0.5**2 + 0.5 * 1.0**2
    g = [-(2.0 * 0.5 + 0.5 * 1.0) * G0 * math.cos(1.0), -0.5 * G0 * math.sin(1.0)]
    np.testing.assert_allclose(printed_matrix(out, "M(q) at home"), [[M11, 0.0], [0.0, 0.5]], rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(eigenvalue_range(out), [0.5, M11], rtol=1e-5)
    np.testing.assert_allclose(printed_matrix(out, "g(q) at home"), [g], rtol=1e-5)
    swing, slide = joint_row(out, "swing"), joint_row(out, "slide")
    assert swing[1] == "revolute" and swing[-4:] == ["0.5", "1.5", "2", "40"]
    assert slide[1] == "prismatic" and slide[-4:] == ["-0.2", "0.3", "0.5", "100"]
    assert " ".join(slide[2:5]) == f"({num(math.cos(1.0))}, 0, {num(-math.sin(1.0))})"
    assert section(out, "link masses")[-1].split() == ["total", "2.5"]


def test_inspect_urdf_with_a_locked_joint_and_a_tip(arm_urdf):
    locked = run("inspect", str(arm_urdf), "--lock", "slide")
    assert locked.returncode == 0, locked.stderr
    assert ": 1 dof, total mass 2.5 kg" in locked.stdout
    np.testing.assert_allclose(printed_matrix(locked.stdout, "M(q) at home"), [[0.1 + 0.5 + 0.5]], rtol=1e-5)
    np.testing.assert_allclose(printed_matrix(locked.stdout, "g(q) at home"),
                               [[-(1.0 + 0.5) * G0 * math.cos(1.0)]], rtol=1e-5)

    chain = run("inspect", str(arm_urdf), "--tip", "arm")
    assert chain.returncode == 0, chain.stderr
    assert ": 1 dof, total mass 2 kg" in chain.stdout
    np.testing.assert_allclose(printed_matrix(chain.stdout, "M(q) at home"), [[0.6]], rtol=1e-5)
    np.testing.assert_allclose(printed_matrix(chain.stdout, "g(q) at home"), [[-G0 * math.cos(1.0)]], rtol=1e-5)


def test_inspect_builtin_lecture_model():
    result = run("inspect", "planar_2r")
    assert result.returncode == 0 and result.stderr == "", result.stderr
    # MATH.md's 2R with the lecture rods: a1 = 0.5, a2 = 0.125, a3 = 1/12, a4 = 0.75 g0, a5 = 0.25 g0
    M = [[0.5 + 2 * 0.125, 1 / 12 + 0.125], [1 / 12 + 0.125, 1 / 12]]
    np.testing.assert_allclose(printed_matrix(result.stdout, "M(q) at home"), M, rtol=1e-5)
    np.testing.assert_allclose(printed_matrix(result.stdout, "g(q) at home"), [[1.25 * G0, 0.25 * G0]], rtol=1e-5)


@pytest.mark.parametrize("args, message", [
    (("inspect", "scara"), "'scara' is neither a built-in model"),
    (("inspect", "no/such/robot.urdf"), "neither a built-in model"),
    (("inspect", "puma560", "--lock", "joint1"), "apply to URDF files"),
    (("inspect", "planar"), "needs lengths, masses"),
])
def test_inspect_errors_exit_2_with_a_message(args, message):
    result = run(*args)
    assert result.returncode == 2
    assert message in result.stderr and "Traceback" not in result.stderr


def test_inspect_malformed_urdf_exits_2(tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='broken'><link name='a'/><joint name='j' type='revolute'>")
    result = run("inspect", str(path))
    assert result.returncode == 2
    assert str(path) in result.stderr and "Traceback" not in result.stderr


def test_inspect_unknown_locked_joint_exits_2(arm_urdf):
    result = run("inspect", str(arm_urdf), "--lock", "elbow")
    assert result.returncode == 2
    assert "elbow" in result.stderr and "Traceback" not in result.stderr


def test_robodyn_console_script():
    result = run("inspect", "cartesian", command=(str(SCRIPTS / "robodyn"),))
    assert result.returncode == 0, result.stderr
    assert "cartesian: 2 dof, total mass 3 kg" in result.stdout
    np.testing.assert_allclose(printed_matrix(result.stdout, "M(q) at home"), [[3.0, 0.0], [0.0, 1.0]])
    np.testing.assert_allclose(printed_matrix(result.stdout, "g(q) at home"), [[0.0, G0]])


def test_home_configuration_is_zero_or_the_mid_range():
    inf = np.inf
    lower = np.array([-inf, 0.5, -inf, -2.0, 1.0, -3.0])
    upper = np.array([inf, 1.5, -1.0, inf, inf, -1.0])
    q, moved = cli.home_configuration(lower, upper)
    np.testing.assert_array_equal(q, [0.0, 1.0, -1.0, 0.0, 1.0, -2.0])
    np.testing.assert_array_equal(moved, [False, True, True, False, True, True])


def test_no_command_exits_2_with_the_usage():
    result = run()
    assert result.returncode == 2 and "usage: robodyn" in result.stderr


# ---- bench ----
def fake_robots_dir(tmp_path):
    for part in ("panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf"):
        (tmp_path / part).parent.mkdir(parents=True)
        (tmp_path / part).write_text("<robot/>")
    return tmp_path


def test_bench_adds_panda_ur5_and_the_chains_when_no_robot_is_named(tmp_path):
    robots = fake_robots_dir(tmp_path)
    panda, ur5 = robots / "panda_description/urdf/panda.urdf", robots / "ur_description/urdf/ur5_robot.urdf"
    robots_args = ["--lock", "panda_finger_joint1,panda_finger_joint2", f"panda={panda}", f"ur5={ur5}"]
    expected = robots_args + ["--chains", "2,7,15,30,60"]
    assert cli.bench_arguments([], robots) == expected
    assert cli.bench_arguments(["--json", "--reps", "50"], robots) == expected + ["--json", "--reps", "50"]
    assert cli.bench_arguments(["--chains", "3"], robots) == robots_args + ["--chains", "3"]


def test_bench_passes_named_robots_through(tmp_path):
    robots = fake_robots_dir(tmp_path)
    assert cli.bench_arguments(["--json", "kuka=iiwa.urdf"], robots) == ["--json", "kuka=iiwa.urdf"]
    assert cli.bench_arguments(["--panda", "p.urdf"], robots) == ["--panda", "p.urdf"]
    assert cli.bench_arguments(["--chains", "3"], None) == ["--chains", "3"]


def test_bench_execs_the_installed_executable(tmp_path, monkeypatch):
    exe = tmp_path / "robodyn_bench"
    exe.write_text("")
    calls = []
    monkeypatch.setattr(cli, "bench_executable", lambda: exe)
    monkeypatch.setattr(cli, "example_robots_dir", lambda: None)
    monkeypatch.setattr(cli.os, "execv", lambda path, argv: calls.append((path, argv)))
    cli.main(["bench", "--json", "--chains", "2"])
    assert calls == [(exe, [str(exe), "--json", "--chains", "2"])]


def test_bench_without_executable_exits_2(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cli, "bench_executable", lambda: tmp_path / "missing")
    assert cli.bench_main([]) == 2
    assert "not installed" in capsys.readouterr().err


def test_bench_runs_panda_ur5_and_a_chain():
    assert cli.bench_executable().is_file(), f"robodyn_bench is not installed at {cli.bench_executable()}"
    result = run("bench", "--reps", "3", "--pool", "2", "--chains", "2")
    assert result.returncode == 0, result.stderr
    for robot in ("panda", "ur5", "chain2"):
        assert robot in result.stdout


def test_robodyn_bench_console_script_help():
    result = run("--help", command=(str(SCRIPTS / "robodyn_bench"),))
    assert result.returncode == 0, result.stderr
    assert "usage: robodyn_bench" in result.stdout + result.stderr
