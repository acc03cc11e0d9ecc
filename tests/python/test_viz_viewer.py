"""rd.viz.Viewer, Robot.view and `robodyn view`: serving on 127.0.0.1 (the next free port when
busy), the scene nodes at the poses of show(q), playback in the background, torque bars, toggles,
refusals, a clean stop; headless Chromium sees show(q) change the picture; the cost of a 60 Hz
show loop of the Panda."""

import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from types import SimpleNamespace

import numpy as np
import pytest

import robodyn as rd
from browser import Browser, require_webgl, wait_for
from robodyn.viz import Viewer
from robodyn.viz.viewer import _from_browser


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def nothing_serves_on(port: int) -> bool:
    try:
        socket.create_connection(("127.0.0.1", port), timeout=5).close()
    except ConnectionRefusedError:
        return True
    return False


def page(url: str) -> str:
    return urllib.request.urlopen(url, timeout=10).read().decode("utf-8", "replace")


@pytest.fixture
def viewer():
    with Viewer(rd.models.planar_2r(), port=free_port(), verbose=False) as v:
        yield v


def placed(viewer, q):
    """The viewer's body nodes agree with scene.poses(q): positions, and rotations up to the quaternion sign."""
    poses = viewer.scene.poses(q)
    for node, pose in zip(viewer._bodies, poses):
        np.testing.assert_allclose(node.position, pose[:3, 3], atol=1e-12)
        w, x, y, z = node.wxyz
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        np.testing.assert_allclose(R, pose[:3, :3], atol=1e-12)


def test_serves_on_localhost_takes_the_next_free_port_and_stops_cleanly(capsys):
    port = free_port()
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", port))
        busy.listen()
        viewer = Viewer(rd.models.planar_2r(), port=port)
    assert viewer.port > port and viewer.url == f"http://127.0.0.1:{viewer.port}"
    assert capsys.readouterr().out == f"robodyn viewer of planar_2r: {viewer.url} (port {port} is in use)\n"
    assert "<html" in page(viewer.url).lower()
    viewer.close()
    viewer.close()  # twice is fine
    assert nothing_serves_on(viewer.port)
    with pytest.raises(urllib.error.URLError):
        page(viewer.url)
    assert repr(viewer) == f"Viewer('planar_2r', url='{viewer.url}', closed)"


def test_show_places_every_body_and_moves_the_sliders(viewer):
    q = np.array([0.7, -1.1])
    viewer.show(q)
    placed(viewer, q)
    assert [s.value for s in viewer._sliders] == pytest.approx(q)
    # a slider moved in a browser moves the robot; the viewer's own assignments do not call back
    viewer._sliders[0].value = 0.2
    placed(viewer, q)
    _from_browser(viewer._from_sliders)(SimpleNamespace(client=object()))
    placed(viewer, [0.2, -1.1])


def test_bad_input_is_refused_with_the_shapes(viewer):
    with pytest.raises(ValueError, match=r"Viewer.show: q must have shape \(2,\) for \['joint1', 'joint2'\], got \(3,\)"):
        viewer.show([0, 0, 0])
    with pytest.raises(ValueError, match="must be finite"):
        viewer.show([0, np.nan])
    with pytest.raises(ValueError, match=r"t must be \(T,\) and q \(T, 2\); got t \(3,\) and q \(4, 2\)"):
        viewer.play(np.arange(3.0), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="non-decreasing"):
        viewer.play([0.0, 1.0, 0.5], np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"tau must have shape \(T, N\) = \(3, 2\), got \(3, 1\)"):
        viewer.play(np.arange(3.0), np.zeros((3, 2)), tau=np.zeros((3, 1)))
    with pytest.raises(ValueError, match="speed must be positive, got 0"):
        viewer.play(np.arange(3.0), np.zeros((3, 2)), speed=0)


def test_play_returns_at_once_and_ends_at_the_last_sample(viewer):
    t = np.linspace(0.0, 0.3, 31)
    q = np.stack([np.sin(5 * t), t], axis=1)
    viewer.play(t, q, speed=1.0, loop=False)
    assert viewer.playing  # returned while the motion plays
    wait_for(lambda: not viewer.playing, 10.0, "the motion's end")
    placed(viewer, q[-1])
    assert viewer._time.value == pytest.approx(0.3)
    # seeking on the timeline shows the sample at or before that time
    viewer._playback.seek(0.105)
    placed(viewer, q[10])
    viewer.show([0.0, 0.0])
    placed(viewer, [0.0, 0.0])


def test_a_simulation_plays_with_torque_bars_against_the_effort_limits():
    robot = rd.models.get("panda")
    with Viewer(robot, port=free_port(), verbose=False) as viewer:
        result = rd.simulate(robot, np.zeros(2 * robot.dof), t_final=0.2, dt=1e-3)
        viewer.play(result, loop=False)
        assert viewer._torque_panel.visible
        effort = robot.limits.effort
        tau = effort * np.array([1.0, -0.5, 0.0, 0.95, 0.1, -1.2, 0.3])
        bars = viewer._torque_bars(tau)
        assert "panda_joint1: 87 N·m / 87" in bars and "panda_joint6: -14.4 N·m / 12" in bars
        # full half at the limit (red), half of a half at -0.5, capped at the limit beyond it
        assert "left:50.0%;width:50.0%;height:8px;background:#d33" in bars
        assert "left:25.0%;width:25.0%;height:8px;background:#3a7" in bars
        assert "left:0.0%;width:50.0%;height:8px;background:#d33" in bars
        viewer.toggles["Torques"].value = False
        assert not viewer._torque_panel.visible


def floating_robot():
    """A trunk on a free-flyer with a two-joint arm."""
    robot = rd.Robot()
    robot.add_body("trunk", "base", "floating", mass=5.0, com=(0, 0, 0.05), inertia=0.1 * np.eye(3))
    robot.add_body("upper", "trunk", "revolute", axis=(0, 1, 0), mass=1.0, com=(0, 0, 0.2), inertia=0.01 * np.eye(3))
    robot.add_body("lower", "upper", "revolute", axis=(0, 1, 0), origin=np.array(
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.4], [0, 0, 0, 1.0]]), mass=1.0, com=(0, 0, 0.2),
        inertia=0.01 * np.eye(3))
    return robot


def test_a_floating_robot_has_sliders_for_its_joints_and_moves_with_q():
    """Sliders for the 1-dof joints only; the free-flyer's pose comes from q (nq entries), kept
    when a slider moves; a simulation plays with its inputs u as torques S^T u."""
    robot = floating_robot()
    with Viewer(robot, port=free_port(), verbose=False) as viewer:
        assert [s.label for s in viewer._sliders] == ["upper_joint", "lower_joint"]
        placed(viewer, robot.neutral())
        q = robot.random_configuration(3)
        viewer.show(q)
        placed(viewer, q)
        assert [s.value for s in viewer._sliders] == pytest.approx(np.clip(q[7:], -np.pi, np.pi))
        viewer._sliders[1].value = 0.25
        _from_browser(viewer._from_sliders)(SimpleNamespace(client=object()))
        placed(viewer, np.concatenate([q[:8], [0.25]]))
        with pytest.raises(ValueError, match=r"Viewer.show: q must have shape \(9,\) for nq entries"):
            viewer.show(np.zeros(robot.nv))
        x0 = np.concatenate([robot.neutral(), np.zeros(robot.nv)])
        result = rd.simulate(robot, x0, 0.05, 1e-3, control=np.array([[1.0, -2.0]]))
        viewer.play(result, loop=False)
        wait_for(lambda: not viewer.playing, 10.0, "the motion's end")
        placed(viewer, result.x[-1, :robot.nq])
        assert "upper_joint: 1 N·m" in viewer._torque_bars(result.u[-1] @ robot.selection_matrix)


def test_toggles_show_frames_centres_of_mass_ellipsoids_and_gravity():
    with pytest.warns(rd.ModelWarning):  # the export: URDF holds no gravity; the load: link1's inertia
        text = rd.models.planar_2r().to_urdf().replace('izz="0.04166666666666666"', 'izz="0.5"', 1)
        robot = rd.Robot.from_urdf(text, gravity=(0, -9.81, 0))  # link1 violates the triangle inequality
    with Viewer(robot, port=free_port(), verbose=False) as viewer:
        groups = {"Frames": viewer._frames, "Centres of mass": viewer._coms, "Inertia ellipsoids": viewer._ellipsoids,
                  "Gravity": viewer._gravity}
        assert [len(groups[k]) for k in groups] == [len(viewer.scene.bodies), 2, 1, 2]
        for label, nodes in groups.items():
            assert not any(node.visible for node in nodes)
            viewer.toggles[label].value = True
            assert all(node.visible for node in nodes), label
        legend = viewer._legend()
        assert "Non-physical inertia (no ellipsoid): `link1`" in legend and "link2" not in legend
        # the heavier body has the larger sphere, its volume in proportion to the mass (2 kg : 1 kg)
        radii = [viewer.scene.length * 0.06, viewer.scene.length * 0.06 * 0.5 ** (1 / 3)]
        assert [node.radius for node in viewer._coms] == pytest.approx(radii)


def test_robot_view_and_the_notebook_display():
    robot = rd.models.planar_2r()
    with robot.view([0.3, 0.4], port=free_port(), verbose=False) as viewer:
        assert isinstance(viewer, Viewer)
        placed(viewer, [0.3, 0.4])
        assert f'<iframe src="{viewer.url}"' in viewer._repr_html_() and f'href="{viewer.url}"' in viewer._repr_html_()


def test_the_cli_serves_until_ctrl_c():
    port = free_port()
    # started with SIGINT ignored, as a job in the background (CI's, for one) starts: Ctrl-C still stops it
    process = subprocess.Popen([sys.executable, "-m", "robodyn", "view", "planar_2r", "--q", "0.5,-0.5",
                                "--port", str(port)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        assert process.stdout.readline() == f"robodyn viewer of planar_2r: http://127.0.0.1:{port}\n"
        assert process.stdout.readline() == "Ctrl-C stops the viewer\n"
        assert "<html" in page(f"http://127.0.0.1:{port}").lower()
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0, process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()
    assert nothing_serves_on(port)
    bad = subprocess.run([sys.executable, "-m", "robodyn", "view", "planar_2r", "--q", "1,2,3"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "robodyn view: --q has 3 values, the robot has 2 joints" in bad.stderr


def test_a_60_hz_show_loop_of_the_panda_keeps_up():
    """show() returns without waiting for a browser, and a frame costs the process (all its threads,
    the server's included) less CPU time than a 60 Hz frame lasts: the loop keeps up. Measured as
    CPU time, not wall time, so that other jobs on the machine do not make it flake; the number is
    printed (pytest -s)."""
    robot = rd.models.get("panda")
    with Viewer(robot, port=free_port(), verbose=False) as viewer:
        Q = np.linspace(0.0, 1.0, 120)[:, None] * np.ones(robot.dof)
        start = time.process_time()
        for q in Q:
            viewer.show(q)
        per_frame = (time.process_time() - start) / len(Q)
        print(f"\nPanda show(q): {per_frame * 1e3:.2f} ms CPU per frame, {1 / per_frame:.0f} frames/s")
        placed(viewer, Q[-1])
        assert per_frame < 1.0 / 60.0


@pytest.mark.browser
def test_headless_chromium_sees_show_change_the_picture():
    robot = rd.models.planar_2r()
    with Viewer(robot, port=free_port(), verbose=False) as viewer, Browser(width=900, height=600) as browser:
        require_webgl(browser)
        browser.open(viewer.url)
        wait_for(lambda: bool(viewer.server.get_clients()), 60.0, "the browser connects to the viewer")
        # the 3D view left of the GUI panel and below viser's notices
        view = (slice(160, 600), slice(0, 540))

        def settled():
            first = browser.screenshot()[view]
            time.sleep(0.5)
            second = browser.screenshot()[view]
            return first if np.array_equal(first, second) and first.std() > 0 else None

        def changed():
            """The pixels that differ from `before` by more than noise, once there are many."""
            differ = np.abs(browser.screenshot()[view].astype(int) - before).sum(-1) > 60
            return differ if differ.sum() > 500 else None  # the arm moved, not a few pixels of noise

        before = wait_for(settled, 60.0, "the robot drawn and the picture still")
        viewer.show([1.2, -0.8])
        wait_for(changed, 30.0, "show(q) changes the rendered pixels")
    assert nothing_serves_on(viewer.port)
