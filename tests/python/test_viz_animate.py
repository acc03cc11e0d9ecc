"""rd.viz.animate and its methods: the refusals (nothing written), GIF and MP4 frames, the planar
view, the HTML page in headless Chromium (WebGL probed first; #t= seeks; the robot is drawn and
moves; nothing fetched but the file itself), the size of 10 s of the Panda with its meshes, and
`robodyn simulate --animate`."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import robodyn as rd
from browser import Browser, require_webgl, wait_for
from robodyn.viz import animation

FPS = 30


@pytest.fixture(scope="module")
def two_r():
    return rd.models.planar_2r()


@pytest.fixture(scope="module")
def swing(two_r):
    """1 s of the 2R swinging: t (31,), q (31, 2), tau (31, 2) of its inverse dynamics."""
    traj = rd.trajectory.cubic([-np.pi / 2, 0.0], [0.0, np.pi / 2], 1.0)
    t = np.linspace(0.0, 1.0, 31)
    q, qd, qdd = traj.sample(t)
    return t, q, two_r.inverse_dynamics(q, qd, qdd)


def gif_frames(path) -> list:
    with Image.open(path) as image:
        frames = []
        for k in range(image.n_frames):
            image.seek(k)
            frames.append(np.asarray(image.convert("RGB")).astype(int))
    return frames


# ---- refusals ----
@pytest.mark.parametrize("name", ["run.avi", "run", "run.HTM"])
def test_an_unknown_suffix_is_refused_with_the_supported_ones(tmp_path, two_r, swing, name):
    t, q, _ = swing
    with pytest.raises(ValueError, match=r"supported suffixes are \.html, \.gif, \.mp4"):
        rd.viz.animate(two_r, t, q, tmp_path / name)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("bad, message", [
    ({"q": np.zeros((30, 2))}, r"q has shape \(30, 2\), expected \(T, N\) = \(31, 2\)"),
    ({"q": np.zeros((31, 3))}, r"q has shape \(31, 3\), expected \(T, N\) = \(31, 2\)"),
    ({"tau": np.zeros((31, 1))}, r"tau has shape \(31, 1\), expected \(T, N\) = \(31, 2\)"),
    ({"t": np.linspace(1.0, 0.0, 31)}, "t must be increasing"),
    ({"t": np.zeros((31, 1))}, r"t has shape \(31, 1\), expected \(T,\)"),
    ({"q": np.full((31, 2), np.nan)}, r"q must be finite, got nan at q\[0, 0\]"),
    ({"fps": 0.0}, "fps must be a finite number > 0, got 0.0"),
    ({"tau_max": (20.0, -1.0)}, r"tau_max must be a scalar or \(2,\) of limits > 0"),
])
@pytest.mark.parametrize("suffix", [".html", ".gif"])
def test_bad_samples_are_refused_and_nothing_is_written(tmp_path, two_r, swing, bad, message, suffix):
    t, q, tau = swing
    arguments = {"t": t, "q": q, "tau": tau, "fps": FPS, "tau_max": None, **bad}
    with pytest.raises(ValueError, match=message):
        rd.viz.animate(two_r, arguments.pop("t"), arguments.pop("q"), tmp_path / f"run{suffix}", **arguments)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_a_failure_while_writing_leaves_the_old_file_and_no_partial_one(tmp_path, two_r, swing, monkeypatch, suffix):
    t, q, _ = swing
    path = tmp_path / f"run{suffix}"
    path.write_text("the previous animation")

    def broken(frames, partial, *args):
        next(frames)
        partial.write_bytes(b"half a video")
        raise RuntimeError("disk full")

    monkeypatch.setattr(animation, f"_write_{suffix[1:]}", broken)
    with pytest.raises(RuntimeError, match="disk full"):
        rd.viz.animate(two_r, t, q, path, progress=False)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
    assert path.read_text() == "the previous animation"


# ---- GIF, MP4, PNG ----
def test_gif_frames_follow_the_motion(tmp_path, two_r, swing):
    t, q, tau = swing
    path = rd.viz.animate(two_r, t, q, tmp_path / "swing.gif", fps=FPS, tau=tau, progress=False)
    frames = gif_frames(path)
    assert len(frames) == 31  # 1 s at 30 fps, both ends included
    changed = [np.abs(a - b).sum(axis=2) > 60 for a, b in zip(frames, frames[1:])]
    assert all(mask.sum() > 50 for mask in changed)
    # the motion ends at rest: the first and the last frame differ the most from each other
    assert (np.abs(frames[0] - frames[-1]).sum(axis=2) > 60).sum() > max(m.sum() for m in changed)
    with Image.open(path) as image:  # frame k ends at round(100 (k + 1) / 30) hundredths of a second
        durations = []
        for k in range(image.n_frames):
            image.seek(k)
            durations.append(image.info["duration"])
        assert image.info["loop"] == 0
    assert durations[:6] == [30, 40, 30, 30, 40, 30] and sum(durations) == 1030


def test_mp4_has_one_frame_per_instant(tmp_path, two_r, swing):
    import imageio_ffmpeg

    t, q, _ = swing
    path = rd.viz.animate(two_r, t, q, tmp_path / "swing.mp4", fps=FPS, progress=False)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = [np.frombuffer(frame, np.uint8).reshape(meta["size"][1], meta["size"][0], 3).astype(int)
              for frame in reader]
    assert meta["fps"] == FPS and len(frames) == 31
    assert np.abs(frames[0] - frames[-1]).max() > 100


def test_a_planar_robot_is_drawn_in_its_plane_and_a_spatial_one_in_3d():
    robot = rd.models.planar_2r()
    q = np.random.default_rng(1).uniform(-3, 3, (40, 2))
    points = animation._Skeleton(robot).points(q).reshape(-1, 3)
    basis = animation._view_plane(points, animation._up(robot))
    np.testing.assert_allclose(basis @ basis.T, np.eye(2), atol=1e-12)
    # the plane is the arm's x-y plane, up against gravity (+y), x to the right
    np.testing.assert_allclose(basis, [[1, 0, 0], [0, 1, 0]], atol=1e-12)
    np.testing.assert_allclose((points @ basis.T) @ basis, points, atol=1e-12)
    puma = rd.models.puma560()
    spatial = animation._Skeleton(puma).points(np.random.default_rng(2).uniform(-1, 1, (40, 6))).reshape(-1, 3)
    assert animation._view_plane(spatial, animation._up(puma)) is None


def test_motions_side_by_side_and_strobe(tmp_path, two_r, swing):
    t, q, tau = swing
    short = (t[:16] / 2, q[::2], tau[::2])  # the same path in half the time
    motions = {"1 s": (t, q, tau), "0.5 s": short}
    frames = gif_frames(rd.viz.animate_motions(two_r, motions, tmp_path / "both.gif", tau_max=(20, 10), progress=False))
    assert len(frames) == 31 and frames[0].shape[1] == 2 * animation.PANEL_PX
    half = animation.PANEL_PX
    # the faster motion ends at 0.5 s: from then its panel holds still while the other moves
    for a, b in zip(frames[16:26], frames[17:27]):
        changed = np.abs(a - b).sum(axis=2) > 60
        assert changed[:, half:].sum() < 200 < 1000 < changed[:, :half].sum()  # right: its clock's digits only
    png = rd.viz.strobe(two_r, motions, tmp_path / "strobe.png", poses=5)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="motion '1 s': expected"):
        rd.viz.strobe(two_r, {"1 s": t}, tmp_path / "x.png")
    with pytest.raises(ValueError, match="supported suffixes are .gif, .mp4"):
        rd.viz.animate_motions(two_r, motions, tmp_path / "both.html")


# ---- the methods and the command line ----
def test_simulation_trajectory_and_optimal_motion_animate(tmp_path, two_r):
    res = rd.simulate(two_r, [-1.0, 0.5, 0.0, 0.0], 0.5, dt=1e-3)
    assert res.system is two_r
    assert len(gif_frames(res.animate(tmp_path / "sim.gif", progress=False))) == 16
    cubic = rd.trajectory.cubic([-np.pi / 2, 0.0], [0.0, np.pi / 2], 0.5)
    assert len(gif_frames(cubic.animate(two_r, tmp_path / "cubic.gif", tau_max=(20, 10), progress=False))) == 16
    motion = rd.optimal.minimum_energy(two_r, [-np.pi / 2, 0.0], [0.0, np.pi / 2], 0.7, nodes=11)
    assert motion.robot is two_r
    assert len(gif_frames(motion.animate(tmp_path / "energy.gif", progress=False))) == 22
    bare = rd.simulation.SimulationResult(res.t, res.x, res.u, res.energy, res.stats)
    with pytest.raises(ValueError, match="pass robot="):
        bare.animate(tmp_path / "bare.gif")
    elastic = rd.ElasticJointRobot(two_r, stiffness=100.0, motor_inertia=0.1)
    run = rd.simulate(elastic, np.r_[-1.0, 0.5, -1.0, 0.5, np.zeros(4)], 0.2, dt=1e-3)
    assert len(gif_frames(run.animate(tmp_path / "elastic.gif", progress=False))) == 7


def test_simulate_command_animates(tmp_path):
    out = tmp_path / "run.html"
    proc = subprocess.run([sys.executable, "-m", "robodyn", "simulate", "planar_2r", "--t-final", "0.5",
                           "--animate", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert f"wrote {out}" in proc.stdout and "window.__VISER_EMBED_DATA__" in out.read_text()
    proc = subprocess.run([sys.executable, "-m", "robodyn", "simulate", "planar_2r", "--t-final", "0.5",
                           "--animate", str(tmp_path / "run.webm")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "supported suffixes are .html, .gif, .mp4" in proc.stderr
    assert not (tmp_path / "run.webm").exists()


# ---- the HTML page ----
def test_html_holds_the_meshes_once_and_10_s_of_the_panda_stay_small(tmp_path):
    """Poses per frame, meshes once: 10 s at 30 fps of the Panda with its meshes is a few MB
    (the speed is measured in docs/viz.md, not asserted here)."""
    panda = rd.models.get("panda")
    t = np.linspace(0.0, 10.0, 501)
    q = 0.8 * np.sin(np.outer(t, 0.3 + 0.2 * np.arange(panda.dof)))
    path = rd.viz.animate(panda, t, q, tmp_path / "panda.html", progress=False)
    size = path.stat().st_size
    assert size < 20e6
    one_second = rd.viz.animate(panda, t[:51], q[:51], tmp_path / "panda1.html", progress=False).stat().st_size
    assert size - one_second < 0.5 * one_second  # 9 s more of poses add less than half the meshes' size


def html_page(tmp_path, two_r, swing):
    t, q, _ = swing
    return rd.viz.animate(two_r, t, q, tmp_path / "swing.html", progress=False, title="swing <test>")


HIDE_NOTICES = ("(() => { const s = document.createElement('style');"
                " s.textContent = '.mantine-Notifications-root { display: none !important; }';"
                " document.head.appendChild(s); return true; })()")
FRAMES = ("new Promise(done => { let n = 0;"
          " (function f() { if (++n > 4) done(true); else requestAnimationFrame(f); })(); })")
VIEW = ("Array.from(document.querySelectorAll('canvas'))"  # the 3D view: the largest canvas
        ".reduce((a, c) => (a === null || c.width * c.height > a.width * a.height ? c : a), null)")
CANVAS = f"(() => {{ const r = {VIEW}.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; }})()"


def seek(browser: Browser, url: str) -> np.ndarray:
    """The canvas's pixels once the page has sought the instant of url's #t= and drawn it."""
    browser.call("Page.navigate", url=url)
    fragment = url[url.index("#"):]
    sought = f"document.documentElement?.getAttribute('data-robodyn-seek') === {fragment!r}"
    wait_for(lambda: browser.evaluate(sought), 60, f"seek to {fragment}")
    # viser fades the canvas in from opacity 0.05 once its environment map has loaded
    wait_for(lambda: browser.evaluate(f"{VIEW}?.style.opacity === '1'"), 60, "the 3D view faded in")
    browser.evaluate(HIDE_NOTICES)
    browser.evaluate(FRAMES)
    left, top, right, bottom = (int(round(v)) for v in browser.evaluate(CANVAS))
    return browser.screenshot()[top:bottom, left:right].astype(int)


@pytest.mark.browser
def test_the_html_page_draws_the_robot_and_seeks_by_its_fragment(tmp_path, two_r, swing):
    page = html_page(tmp_path, two_r, swing)
    text = page.read_text()
    assert "<title>swing &lt;test&gt;</title>" in text and text.count("window.__VISER_EMBED_DATA__=") == 1
    with Browser(480, 360) as browser:
        require_webgl(browser)
        browser.open("about:blank")
        start = seek(browser, page.as_uri() + "#t=0.1")
        end = seek(browser, page.as_uri() + "#t=0.9")
        again = seek(browser, page.as_uri() + "#t=0.1")  # backwards, in the same document
        resources = browser.evaluate("performance.getEntriesByType('resource').map(e => e.name)")
        title = browser.evaluate("document.title")
    background = np.array([255, 255, 255])
    for image in (start, end):
        drawn = np.abs(image - background).sum(axis=2) > 90
        assert drawn.sum() > 500, "the robot is not drawn"
    moved = np.abs(start - end).sum(axis=2) > 90
    assert moved.sum() > 500, "the robot does not move between t = 0.1 and t = 0.9"
    assert (np.abs(start - again).sum(axis=2) > 90).sum() < 0.02 * moved.sum()  # the same instant, the same picture
    assert all(name.split(":")[0] in ("file", "data", "blob") for name in resources), resources
    assert title == "swing <test>"


def test_a_closed_chain_is_drawn_as_its_tree(tmp_path):
    """A parallelogram cut open at its fourth joint: the frames move with the tree's q of the
    state, and no torque bars (u acts on the two actuated coordinates of four)."""
    l1, l2 = 0.5, 0.3
    tree = rd.Robot(gravity=(0.0, -9.81, 0.0))
    turned = np.diag([-1.0, -1.0, 1.0, 1.0])
    turned[0, 3] = l1
    shift = np.eye(4)
    shift[0, 3] = l2
    for name, parent, origin in (("link1", "base", None), ("link2", "base", None), ("link3", "link2", shift),
                                 ("link4", "link1", turned)):
        tree.add_body(name, parent=parent, origin=origin, mass=1.0, com=(0.2, 0, 0), inertia=np.diag([0.0, 0.05, 0.05]),
                      joint_name=f"{name}_joint")
    for name, parent, x in (("link3_tip", "link3", l1), ("link4_tip", "link4", -l2)):
        origin = np.eye(4)
        origin[0, 3] = x
        tree.add_frame(name, parent, origin)
    arm = rd.ClosedChainRobot(tree, loops=[("link3_tip", "link4_tip", "xy")])
    arm.q_guess = [0.3, 1.2, -0.9, 0.9]
    run = rd.simulate(arm, arm.state([0.3, 1.2]), 0.3, dt=1e-3)
    frames = gif_frames(run.animate(tmp_path / "chain.gif", progress=False))
    assert len(frames) == 10
    assert any(not np.array_equal(frames[0], f) for f in frames[1:])


def test_a_floating_robot_animates_with_its_quaternions_normalized(tmp_path):
    """q has nq entries: frames between samples interpolate them and normalize the quaternion
    (equal to the samples at their times); the simulation's inputs u become torques S^T u."""
    robot = rd.Robot()
    robot.add_body("trunk", "base", "floating", mass=5.0, com=(0, 0, 0.05), inertia=0.1 * np.eye(3))
    robot.add_body("arm", "trunk", "revolute", axis=(0, 1, 0), mass=1.0, com=(0, 0, 0.2), inertia=0.01 * np.eye(3))
    x0 = np.concatenate([robot.neutral(), [0.0, 0.0, 1.0, 2.0, -1.0, 0.5, 0.0]])
    res = rd.simulate(robot, x0, 0.5, 1e-3, control=np.array([[1.0]]))
    motion = animation._samples(robot, res.t, res.x[:, :robot.nq])
    times = np.linspace(0.0, 0.5, 37)
    q = animation._configurations_at(robot, motion, times)
    np.testing.assert_allclose(np.linalg.norm(q[:, 3:7], axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(animation._configurations_at(robot, motion, res.t[::50]), res.x[::50, :robot.nq],
                               atol=1e-15)
    assert len(gif_frames(res.animate(tmp_path / "tumble.gif", progress=False))) == 16
    assert res.animate(tmp_path / "tumble.html", progress=False).stat().st_size > 0
    with pytest.raises(ValueError, match=r"q has shape \(501, 7\), expected \(T, nq\) = \(501, 8\)"):
        rd.viz.animate(robot, res.t, res.x[:, :robot.nv], tmp_path / "bad.html")
