"""robodyn.viz.scene: URDF visuals, package:// resolution and its refusals, stand-ins, capsule
drawings of built-in models, poses and inertia ellipsoids against closed forms."""

import pickle
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest
import trimesh

import robodyn as rd
from robodyn.viz.scene import Scene
from hand_models import four_bar

INERTIA = '<inertial><mass value="{m}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>'


def two_link_urdf(visual1: str, visual2: str = "", inertia2=(0.01, 0.02, 0.02), head: str = "") -> str:
    """base -> link1 (revolute z) -> link2 (revolute y, 0.4 m up), with the given visual elements."""
    ixx, iyy, izz = inertia2
    return textwrap.dedent(f"""\
        <robot name="two">{head}
          <link name="base"/>
          <link name="link1">{INERTIA.format(m=1, ixx=0.01, iyy=0.01, izz=0.01)}{visual1}</link>
          <link name="link2">{INERTIA.format(m=2, ixx=ixx, iyy=iyy, izz=izz)}{visual2}</link>
          <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
          <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
            <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="2"/></joint>
        </robot>""")


def mesh_visual(filename: str, origin: str = "", scale: str = "") -> str:
    return f'<visual>{origin}<geometry><mesh filename="{filename}" {scale}/></geometry></visual>'


def write_package(root, name="pkg"):
    """A ROS-style package with package.xml, urdf/ and a tetrahedron meshes/tet.stl, and the tetrahedron."""
    package = root / name
    (package / "urdf").mkdir(parents=True)
    (package / "meshes").mkdir()
    (package / "package.xml").write_text("<package/>")
    tet = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    tet.export(package / "meshes" / "tet.stl")
    return package, trimesh.load(package / "meshes" / "tet.stl")  # as read back: STL orders vertices its way


def load(path_or_text):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        return Scene.from_robot(rd.Robot.from_urdf(path_or_text))


def test_primitives_origins_and_named_and_inline_colours():
    head = '<material name="red"><color rgba="1 0 0 1"/></material>'
    box = ('<visual><origin xyz="0.1 0 0.2" rpy="0 0 1.5707963267948966"/><geometry><box size="0.2 0.4 0.6"/></geometry>'
           '<material name="red"/></visual>')
    cylinder = ('<visual><geometry><cylinder radius="0.05" length="0.3"/></geometry>'
                '<material name="x"><color rgba="0 0.5 1 0.5"/></material></visual>')
    sphere = '<visual><origin xyz="0 0 0.1"/><geometry><sphere radius="0.07"/></geometry></visual>'
    scene = load(two_link_urdf(box + cylinder, sphere, head=head))
    kinds = [(v.body, v.kind, v.color, v.stand_in) for v in scene.visuals]
    assert kinds == [("link1", "box", (1.0, 0.0, 0.0, 1.0), False), ("link1", "cylinder", (0.0, 0.5, 1.0, 0.5), False),
                     ("link2", "sphere", (0.7, 0.7, 0.72, 1.0), False)]
    # the box turned a quarter about z: its x extent is the size's y, its centre the origin
    bounds = scene.visuals[0].mesh.bounds
    np.testing.assert_allclose(bounds, [[0.1 - 0.2, -0.1, 0.2 - 0.3], [0.1 + 0.2, 0.1, 0.2 + 0.3]], atol=1e-12)
    np.testing.assert_allclose(scene.visuals[1].mesh.bounds[:, 2], [-0.15, 0.15], atol=1e-12)
    np.testing.assert_allclose(scene.visuals[2].mesh.bounding_sphere.primitive.center, [0, 0, 0.1], atol=1e-2)


def test_package_paths_resolve_through_ros_package_path_and_the_urdf_folders(tmp_path, monkeypatch):
    package, tet = write_package(tmp_path / "src")
    origin = '<origin xyz="0 0 0.5" rpy="0 0 0"/>'
    text = two_link_urdf(mesh_visual("package://pkg/meshes/tet.stl", origin, 'scale="2 3 4"'),
                         mesh_visual("../meshes/tet.stl"))
    path = package / "urdf" / "two.urdf"
    path.write_text(text)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    scene = load(path)  # the URDF's parents hold pkg
    first, second = scene.visuals
    np.testing.assert_allclose(first.mesh.vertices, tet.vertices * [2, 3, 4] + [0, 0, 0.5], atol=1e-12)
    np.testing.assert_allclose(second.mesh.vertices, tet.vertices, atol=1e-12)
    assert (first.kind, first.body, second.body) == ("mesh", "link1", "link2")
    # URDF text has no folder: package:// goes through ROS_PACKAGE_PATH, a relative path has nothing to resolve against
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "src"))
    with pytest.warns(RuntimeWarning, match=r"'\.\./meshes/tet\.stl' of link 'link2' was not found"):
        scene = Scene.from_robot(rd.Robot.from_urdf(text))
    np.testing.assert_allclose(scene.visuals[0].mesh.vertices, tet.vertices * [2, 3, 4] + [0, 0, 0.5], atol=1e-12)
    assert [v.stand_in for v in scene.visuals] == [False, True]


@pytest.mark.parametrize("filename", ["package://pkg/../../secret.stl", "package://pkg/meshes/../../x.stl",
                                      "../../outside.stl", "../urdf/../../outside.stl"])
def test_names_leaving_their_package_are_refused(tmp_path, filename):
    package, _ = write_package(tmp_path)
    path = package / "urdf" / "two.urdf"
    path.write_text(two_link_urdf(mesh_visual(filename)))
    robot = rd.Robot.from_urdf(path)  # the dynamics never read visuals
    with pytest.raises(ValueError, match=r"leaves its package"):
        Scene.from_robot(robot)


def test_missing_and_unreadable_meshes_warn_and_get_a_capsule_along_the_link(tmp_path):
    package, _ = write_package(tmp_path)
    (package / "meshes" / "broken.stl").write_bytes(b"solid nothing\nthis is not an STL\x00\x01")
    path = package / "urdf" / "two.urdf"
    path.write_text(two_link_urdf(mesh_visual("package://pkg/meshes/none.stl"),
                                  mesh_visual("package://pkg/meshes/broken.stl")))
    with pytest.warns(RuntimeWarning) as record:
        scene = Scene.from_robot(rd.Robot.from_urdf(path))
    messages = [str(w.message) for w in record]
    assert any("'package://pkg/meshes/none.stl' of link 'link1' was not found" in m for m in messages)
    assert any("'package://pkg/meshes/broken.stl' of link 'link2' could not be read" in m for m in messages)
    assert [(v.body, v.kind, v.stand_in) for v in scene.visuals] == [("link1", "capsule", True), ("link2", "capsule", True)]
    # link1's capsule runs from its origin to joint j2, 0.4 m up; the leaf link2's to its CoM (at its origin: a stub)
    np.testing.assert_allclose(scene.visuals[0].mesh.bounds[:, 2], [-scene.length * 0.03, 0.4 + scene.length * 0.03])


def test_built_in_models_are_capsules_between_joint_origins_with_joint_cylinders():
    robot = rd.models.planar_2r()
    scene = Scene.from_robot(robot)
    r = 0.03 * scene.length
    assert scene.bodies == ["link1", "link2", "tool"]
    capsules = [v for v in scene.visuals if v.kind == "capsule"]
    cylinders = [v for v in scene.visuals if v.kind == "cylinder"]
    assert [v.body for v in capsules] == ["link1", "link2"] and [v.body for v in cylinders] == ["link1", "link2"]
    for capsule in capsules:  # from the joint to the next joint (or the tool), 0.5 m along x
        np.testing.assert_allclose(capsule.mesh.bounds, [[-r, -r, -r], [0.5 + r, r, r]], atol=1e-3 * r)
    for cylinder in cylinders:  # on the z axis of each joint
        np.testing.assert_allclose(cylinder.mesh.bounds[:, 2], [-1.75 * r, 1.75 * r], atol=1e-12)
    # DH frames sit off their joint axes: the PUMA's capsules still join consecutive frame origins
    puma = Scene.from_robot(rd.models.puma560())
    assert not any(v.stand_in for v in puma.visuals)
    assert sum(v.kind == "cylinder" for v in puma.visuals) == 6


def test_poses_are_the_frame_placements_one_sample_and_a_batch():
    robot = rd.models.puma560()
    scene = Scene.from_robot(robot)
    Q = np.random.default_rng(1).uniform(-1, 1, (4, robot.dof))
    P = scene.poses(Q)
    assert P.shape == (4, len(scene.bodies), 4, 4)
    for t, q in enumerate(Q):
        np.testing.assert_array_equal(scene.poses(q), P[t])
        for body in scene.bodies:
            np.testing.assert_array_equal(P[t, scene.index(body)], robot.frame_placement(q, body))


def solid_ellipsoid_inertia(m, radii):
    a, b, c = radii
    return m / 5 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def test_inertia_ellipsoids_are_the_uniform_solids_of_the_principal_moments():
    rng = np.random.default_rng(7)
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    radii, m, com = np.array([0.3, 0.2, 0.05]), 2.5, np.array([0.1, -0.2, 0.3])
    robot = rd.Robot()
    robot.add_body("b", mass=m, com=com, inertia=R @ solid_ellipsoid_inertia(m, radii) @ R.T)
    robot.add_body("massless", parent="b", mass=0.0)
    ellipsoid, massless = Scene.from_robot(robot).inertia_ellipsoids()
    order = np.argsort(ellipsoid.radii)
    np.testing.assert_allclose(ellipsoid.radii[order], np.sort(radii), rtol=1e-12)
    np.testing.assert_allclose(ellipsoid.com, com, rtol=1e-14)
    # each principal axis is R's column of the same semi-axis, up to sign
    axes = ellipsoid.axes[:, order]
    np.testing.assert_allclose(np.abs(np.sum(axes * R[:, np.argsort(radii)], axis=0)), 1.0, rtol=1e-12)
    assert (ellipsoid.body, ellipsoid.mass, ellipsoid.physical) == ("b", m, True)
    assert (massless.mass, massless.physical) == (0.0, True) and not massless.radii.any()


def test_a_non_physical_inertia_has_no_ellipsoid_and_is_flagged():
    text = two_link_urdf("", "", inertia2=(0.01, 0.01, 0.05))  # 0.01 + 0.01 < 0.05: the triangle inequality fails
    with pytest.warns(rd.ModelWarning, match="triangle"):
        robot = rd.Robot.from_urdf(text)
    first, second = Scene.from_robot(robot).inertia_ellipsoids()
    assert first.physical and first.radii.all()
    assert not second.physical and not second.radii.any()


def test_robots_remember_their_urdf_through_pickling(tmp_path):
    text = two_link_urdf("")
    path = tmp_path / "two.urdf"
    path.write_text(text)
    assert rd.Robot.from_urdf(text).urdf_source == text
    loaded = rd.Robot.from_urdf(path)
    assert loaded.urdf_source == path.resolve()
    assert pickle.loads(pickle.dumps(loaded)).urdf_source == path.resolve()
    assert rd.models.planar_2r().urdf_source is None


def test_a_robot_built_otherwise_is_drawn_with_the_urdf_it_is_given(tmp_path):
    text = two_link_urdf('<visual><geometry><sphere radius="0.1"/></geometry></visual>')
    (tmp_path / "two.urdf").write_text(text)
    robot = rd.Robot.from_model(rd.Robot.from_urdf(text).model)
    assert robot.urdf_source is None and {v.kind for v in Scene.from_robot(robot).visuals} == {"capsule", "cylinder"}
    robot.urdf_source = text
    assert [v.kind for v in Scene.from_robot(robot).visuals] == ["sphere"]
    robot.urdf_source = str(tmp_path / "two.urdf")
    assert robot.urdf_source == (tmp_path / "two.urdf").resolve()
    with pytest.raises(ValueError, match="urdf_source: no such URDF file '.*none.urdf'"):
        robot.urdf_source = tmp_path / "none.urdf"
    with pytest.raises(TypeError, match="urdf_source: expected a URDF file name, its XML text or None, got int"):
        robot.urdf_source = 3
    robot.urdf_source = None
    assert robot.urdf_source is None


def test_the_panda_is_drawn_with_its_meshes(panda_urdf):
    robot = rd.models.get("panda")
    scene = load(robot.urdf_source)
    assert robot.urdf_source == panda_urdf.resolve()
    assert {v.kind for v in scene.visuals} == {"mesh"} and len(scene.visuals) == 11
    assert all(len(v.mesh.faces) > 100 and v.body in scene.bodies for v in scene.visuals)
    assert set(robot.body_names) <= set(scene.bodies) and robot.end_effector in scene.bodies


def test_import_robodyn_imports_no_viewer_and_viz_names_the_extra():
    code = "import sys, robodyn; robodyn.Robot(); print(sorted(m for m in sys.modules if m in ('viser', 'trimesh')))"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "[]\n"
    code = "import sys; sys.modules['viser'] = None; import robodyn.viz"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 1 and 'robodyn.viz needs viser: pip install "robodyn[viz]"' in result.stderr


def test_only_robots_are_drawn():
    elastic = rd.ElasticJointRobot(rd.models.planar_2r(), stiffness=[500.0, 300.0], motor_inertia=[2.0, 0.64])
    with pytest.raises(TypeError, match="robodyn.viz draws a robodyn.Robot, got ElasticJointRobot"):
        Scene.from_robot(elastic)
    assert Scene.from_robot(elastic.rigid).bodies == ["link1", "link2", "tool"]
    chain = four_bar()
    with pytest.raises(TypeError, match="got ClosedChainRobot .* a ClosedChainRobot: its .tree with tree coordinates"):
        Scene.from_robot(chain)
    assert Scene.from_robot(chain.tree).bodies[:3] == ["crank", "coupler", "rocker"]
