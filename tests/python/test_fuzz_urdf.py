"""Fuzzing the URDF loader: every input ends in a Robot that matches the text, or in a ValueError
naming the element at fault; never a crash, a hang or a silently altered model.

Three generators (hypothesis, derandomized: the same examples in every run; set
ROBODYN_FUZZ_EXAMPLES=<n> for a longer random campaign):
- well-formed robots (random trees of revolute, continuous, prismatic, fixed, floating and planar
  joints, massless links, rods, point masses; fixed or floating bases) with one defect each from
  DEFECTS: the loader refuses them, naming the link or joint; without a defect it accepts them and
  the model has the text's joints, limits and total mass;
- byte-level mutations of valid texts (truncations, deletions, insertions, duplications): a
  Robot with finite, physical values, or a ValueError;
- numbers written every way a number can be written (and many ways it cannot): accepted exactly
  when the text is a finite number in range, and then read as that number.
The corpus in tests/data/fuzz/*.urdf replays interesting inputs; each starts with a comment
`<!-- expect: accept -->` or `<!-- expect: refuse WORD ... -->` (words the message must contain).
What is refused and what is accepted is listed in docs/robustness.md.
"""

from __future__ import annotations

import math
import os
import re
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Optional

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import robodyn as rd

CORPUS = Path(__file__).resolve().parents[1] / "data" / "fuzz"
CAMPAIGN = int(os.environ.get("ROBODYN_FUZZ_EXAMPLES", "0"))


def fuzz(examples: int):
    """Settings of a fuzz test: `examples` derandomized examples, or a random campaign."""
    return settings(max_examples=CAMPAIGN or examples, deadline=None, derandomize=not CAMPAIGN,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# ---- a robot description and its URDF text ----
@dataclass
class Link:
    name: str
    mass: Optional[str] = None          # None: no <inertial>
    com: str = "0 0 0"
    rpy: str = "0 0 0"
    inertia: dict = field(default_factory=dict)  # ixx .. iyz as text; missing keys are left out
    has_mass_element: bool = True

    def xml(self) -> str:
        if self.mass is None:
            return f'<link name="{self.name}"/>'
        mass = f'<mass value="{self.mass}"/>' if self.has_mass_element else ""
        inertia = " ".join(f'{k}="{v}"' for k, v in self.inertia.items())
        return (f'<link name="{self.name}"><inertial><origin xyz="{self.com}" rpy="{self.rpy}"/>{mass}'
                f'<inertia {inertia}/></inertial></link>')


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    xyz: str = "0 0 0"
    rpy: str = "0 0 0"
    axis: str = "0 0 1"
    limit: Optional[dict] = None        # lower, upper, velocity, effort as text
    dynamics: Optional[dict] = None     # damping, friction as text
    mimic: Optional[dict] = None        # joint, multiplier, offset as text

    def xml(self) -> str:
        parts = [f'<joint name="{self.name}" type="{self.type}"><parent link="{self.parent}"/>',
                 f'<child link="{self.child}"/><origin xyz="{self.xyz}" rpy="{self.rpy}"/>']
        if self.type != "fixed":
            parts.append(f'<axis xyz="{self.axis}"/>')
        if self.limit is not None:
            parts.append("<limit " + " ".join(f'{k}="{v}"' for k, v in self.limit.items()) + "/>")
        if self.dynamics is not None:
            parts.append("<dynamics " + " ".join(f'{k}="{v}"' for k, v in self.dynamics.items()) + "/>")
        if self.mimic is not None:
            parts.append("<mimic " + " ".join(f'{k}="{v}"' for k, v in self.mimic.items()) + "/>")
        return "".join(parts) + "</joint>"


@dataclass
class Description:
    links: list
    joints: list

    def xml(self) -> str:
        body = "".join(x.xml() for x in self.links + self.joints)
        return f'<?xml version="1.0"?><robot name="fuzz">{body}</robot>'

    def moving(self) -> list:
        return [j for j in self.joints if j.type != "fixed"]


# the coordinates of a moving joint: one, or those of a free-flyer and a planar joint
MULTI_DOF = {"floating": ("tx", "ty", "tz", "rx", "ry", "rz"), "planar": ("tx", "ty", "rz")}


def coordinates(joint: Joint) -> list:
    return [f"{joint.name}_{s}" for s in MULTI_DOF[joint.type]] if joint.type in MULTI_DOF else [joint.name]


def text(x: float) -> str:
    return repr(float(x))


def vec(v) -> str:
    return " ".join(text(x) for x in v)


# ---- well-formed robots ----
finite = st.floats(-2.0, 2.0, allow_nan=False)


@st.composite
def physical_inertia(draw) -> dict:
    """Principal moments y + z, x + z, x + y of second moments x, y, z >= 0 (triangle inequalities
    hold; x = y = 0 gives a rod, all zero a point mass), turned by a random rotation."""
    s = np.array(draw(st.lists(st.sampled_from([0.0, 0.001, 0.01, 0.3]) | st.floats(0.0, 1.0), min_size=3,
                               max_size=3)))
    a = np.array(draw(st.lists(finite, min_size=3, max_size=3)))
    angle = np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]) / (angle if angle else 1.0)
    R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    I = R @ np.diag([s[1] + s[2], s[0] + s[2], s[0] + s[1]]) @ R.T
    return {"ixx": text(I[0, 0]), "iyy": text(I[1, 1]), "izz": text(I[2, 2]),
            "ixy": text(I[0, 1]), "ixz": text(I[0, 2]), "iyz": text(I[1, 2])}


@st.composite
def link_strategy(draw, name: str) -> Link:
    if draw(st.booleans()) and draw(st.booleans()):
        return Link(name)  # massless, no <inertial>
    mass = draw(st.sampled_from([0.0, 1.0]) | st.floats(0.0, 50.0))
    return Link(name, text(mass), vec(draw(st.lists(finite, min_size=3, max_size=3))),
                vec(draw(st.lists(finite, min_size=3, max_size=3))), draw(physical_inertia()))


@st.composite
def joint_strategy(draw, name: str, parent: str, child: str, multi_dof: bool = True) -> Joint:
    kinds = ["revolute", "continuous", "prismatic", "fixed"] + (["floating", "planar"] if multi_dof else [])
    kind = draw(st.sampled_from(kinds))
    axis = draw(st.lists(finite, min_size=3, max_size=3).filter(lambda a: np.linalg.norm(a) > 1e-3))
    lower = draw(st.floats(-3.0, 0.0))
    limit = {"lower": text(lower), "upper": text(lower + draw(st.floats(0.0, 3.0))),
             "velocity": text(draw(st.floats(0.0, 10.0))), "effort": text(draw(st.floats(0.0, 100.0)))}
    if kind in ("continuous", "fixed", "floating", "planar") and draw(st.booleans()):
        limit = None
    dynamics = None
    if kind != "fixed" and draw(st.booleans()):
        dynamics = {"damping": text(draw(st.floats(0.0, 5.0))), "friction": text(draw(st.floats(0.0, 5.0)))}
    return Joint(name, kind, parent, child, vec(draw(st.lists(finite, min_size=3, max_size=3))),
                 vec(draw(st.lists(finite, min_size=3, max_size=3))), vec(axis), limit, dynamics)


RICH_INERTIA = {"ixx": "0.1", "iyy": "0.2", "izz": "0.25", "ixy": "0", "ixz": "0", "iyz": "0"}
RICH_LIMIT = {"lower": "-1", "upper": "1", "velocity": "1", "effort": "1"}


@st.composite
def descriptions(draw, max_links: int = 7, rich: bool = False) -> Description:
    """A tree: link k > 0 hangs from a link before it through joint j{k}. `rich`: at least three
    links, link1 and link2 with mass, j1 revolute and j2 prismatic and no floating or planar joint
    (every defect applies, the mimic ones too)."""
    n = draw(st.integers(3 if rich else 1, max_links))
    links = [draw(link_strategy(f"link{k}")) for k in range(n)]
    joints = [draw(joint_strategy(f"j{k}", f"link{draw(st.integers(0, k - 1))}", f"link{k}", not rich))
              for k in range(1, n)]
    if rich:
        for k in (1, 2):
            if links[k].mass is None:
                links[k] = Link(links[k].name, "1", inertia=dict(RICH_INERTIA))
        joints[0] = replace(joints[0], type="revolute", limit=dict(RICH_LIMIT))
        joints[1] = replace(joints[1], type="prismatic", limit=dict(RICH_LIMIT))
    return Description(links, joints)


def moved_links(d: Description, floating_base: bool = False) -> set:
    """The links that some moving joint carries (the others are welded to the fixed base; a
    floating base carries them all)."""
    if floating_base:
        return {link.name for link in d.links}
    parent_joint = {j.child: j for j in d.joints}
    moved = set()
    for link in d.links:
        name = link.name
        while name in parent_joint:
            if parent_joint[name].type != "fixed":
                moved.add(link.name)
                break
            name = parent_joint[name].parent
    return moved


def check_matches(robot: rd.Robot, d: Description, floating_base: bool = False) -> None:
    """The model has the text's moving joints (a floating base's root_joint first), limits and
    mass (links welded to a fixed base are part of it and do not enter the dynamics)."""
    moving = d.moving() + ([Joint("root_joint", "floating", "", "")] if floating_base else [])
    names = [c for j in moving for c in coordinates(j)]
    assert robot.dof == len(names) and robot.nq == robot.dof + sum(j.type in MULTI_DOF for j in moving)
    assert sorted(robot.joint_names) == sorted(names)
    moved = moved_links(d, floating_base)
    mass = sum(float(link.mass) for link in d.links if link.mass is not None and link.name in moved)
    assert robot.total_mass == pytest.approx(mass, rel=1e-12, abs=1e-12)
    by_name = {c: j for j in moving for c in coordinates(j)}
    limits = robot.limits
    for i, name in enumerate(robot.joint_names):
        j = by_name[name]
        if j.type in ("revolute", "prismatic"):
            assert limits.lower[i] == float(j.limit["lower"]) and limits.upper[i] == float(j.limit["upper"])
        else:
            assert limits.lower[i] == -np.inf and limits.upper[i] == np.inf
    M = robot.mass_matrix(rd._core.neutral(robot.model))
    assert np.all(np.isfinite(M)) and np.array_equal(M, M.T)


@given(descriptions(), st.booleans())
@fuzz(150)
def test_well_formed_robots_load_as_written(d, floating_base):
    check_matches(rd.Robot.from_urdf(d.xml(), floating_base=floating_base), d, floating_base)


# ---- one defect each: refused, naming the element ----
BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e400", "-1e999", "abc", "", " ", "1 2", "1,5", "0x10", "--1", "1e",
               "1.2.3", "\u0661"]


def first(d: Description, kinds=None) -> Optional[Joint]:
    joints = [j for j in d.joints if kinds is None or j.type in kinds]
    return joints[0] if joints else None


def massive(d: Description) -> Optional[Link]:
    links = [link for link in d.links[1:] if link.mass is not None]
    return links[0] if links else None


def _set_link(d, link, **changes):
    d.links[d.links.index(link)] = replace(link, **changes)


def _set_joint(d, joint, **changes):
    d.joints[d.joints.index(joint)] = replace(joint, **changes)


def defect_bad_mass(d, draw):
    link = massive(d)
    if link is None:
        return None
    _set_link(d, link, mass=draw(st.sampled_from(BAD_NUMBERS)))
    return link.name


def defect_negative_mass(d, draw):
    link = massive(d)
    if link is None:
        return None
    _set_link(d, link, mass=text(-draw(st.floats(1e-9, 1e3))))
    return link.name


def defect_no_mass_element(d, draw):
    link = massive(d)
    if link is None:
        return None
    _set_link(d, link, has_mass_element=False)
    return link.name


def defect_bad_inertia_number(d, draw):
    link = massive(d)
    if link is None:
        return None
    inertia = dict(link.inertia)
    inertia[draw(st.sampled_from(sorted(inertia)))] = draw(st.sampled_from(BAD_NUMBERS))
    _set_link(d, link, inertia=inertia)
    return link.name


def defect_missing_inertia_component(d, draw):
    link = massive(d)
    if link is None:
        return None
    inertia = dict(link.inertia)
    del inertia[draw(st.sampled_from(sorted(inertia)))]
    _set_link(d, link, inertia=inertia)
    return link.name


def defect_indefinite_inertia(d, draw):
    link = massive(d)
    if link is None:
        return None
    m = draw(st.floats(0.01, 1.0))
    kind = draw(st.sampled_from(["negative", "off-diagonal", "triangle"]))
    if kind == "negative":
        I = {"ixx": text(-m), "iyy": "1", "izz": "1", "ixy": "0", "ixz": "0", "iyz": "0"}
    elif kind == "off-diagonal":
        I = {"ixx": text(m), "iyy": text(m), "izz": text(m), "ixy": text(2 * m), "ixz": "0", "iyz": "0"}
    else:
        I = {"ixx": text(m), "iyy": text(m), "izz": text(2.5 * m), "ixy": "0", "ixz": "0", "iyz": "0"}
    _set_link(d, link, inertia=I)
    return link.name


def defect_bad_com(d, draw):
    link = massive(d)
    if link is None:
        return None
    _set_link(d, link, com=f"0 {draw(st.sampled_from(BAD_NUMBERS[:7]))} 0")
    return link.name


def defect_joint_type(d, draw):
    joint = first(d)
    if joint is None:
        return None
    _set_joint(d, joint, type=draw(st.sampled_from(["screw", "ball", "spherical", "Revolute", "", "Floating"])))
    return joint.name


def defect_zero_axis(d, draw):
    joint = first(d, ("revolute", "continuous", "prismatic"))
    if joint is None:
        return None
    _set_joint(d, joint, axis=draw(st.sampled_from(["0 0 0", "0.0 -0.0 0", "1e-300 0 0"])))
    return joint.name


def defect_planar_zero_axis(d, draw):
    joint = first(d, ("revolute", "prismatic"))
    _set_joint(d, joint, type="planar", limit=None, axis=draw(st.sampled_from(["0 0 0", "0.0 -0.0 0", "1e-300 0 0"])))
    return joint.name


def defect_bad_axis(d, draw):
    joint = first(d, ("revolute", "continuous", "prismatic"))
    if joint is None:
        return None
    _set_joint(d, joint, axis=draw(st.sampled_from(["1 0", "1 0 0 0", "nan 0 1", "0 inf 1", "x y z"])))
    return joint.name


def defect_bad_origin(d, draw):
    joint = first(d)
    if joint is None:
        return None
    bad = f"0 0 {draw(st.sampled_from(BAD_NUMBERS[:7]))}"
    _set_joint(d, joint, **{draw(st.sampled_from(["xyz", "rpy"])): bad})
    return joint.name


def defect_reversed_limits(d, draw):
    joint = first(d, ("revolute", "prismatic"))
    if joint is None:
        return None
    lower = draw(st.floats(-3.0, 3.0))
    limit = dict(joint.limit, lower=text(lower), upper=text(lower - draw(st.floats(1e-6, 3.0))))
    _set_joint(d, joint, limit=limit)
    return joint.name


def defect_negative_effort(d, draw):
    joint = first(d, ("revolute", "prismatic"))
    if joint is None:
        return None
    key = draw(st.sampled_from(["velocity", "effort"]))
    _set_joint(d, joint, limit=dict(joint.limit, **{key: text(-draw(st.floats(1e-6, 100.0)))}))
    return joint.name


def defect_bad_limit_number(d, draw):
    joint = first(d, ("revolute", "prismatic"))
    if joint is None:
        return None
    key = draw(st.sampled_from(["lower", "upper", "velocity", "effort"]))
    _set_joint(d, joint, limit=dict(joint.limit, **{key: draw(st.sampled_from(BAD_NUMBERS[:8]))}))
    return joint.name


def defect_missing_limit(d, draw):
    joint = first(d, ("revolute", "prismatic"))
    if joint is None:
        return None
    _set_joint(d, joint, limit=None)
    return joint.name


def defect_bad_dynamics(d, draw):
    joint = first(d, ("revolute", "continuous", "prismatic"))
    if joint is None:
        return None
    value = draw(st.sampled_from(["-1", "-1e-9", "nan", "inf", "abc"]))
    _set_joint(d, joint, dynamics={"damping": "0.1", "friction": "0.1", draw(st.sampled_from(["damping", "friction"])): value})
    return joint.name


def defect_duplicate_link(d, draw):
    if len(d.links) < 2:
        return None
    k = draw(st.integers(1, len(d.links) - 1))
    d.links.append(Link(d.links[k].name))
    return d.links[k].name


def defect_duplicate_joint(d, draw):
    if len(d.joints) < 2:
        return None
    name = d.joints[0].name
    _set_joint(d, d.joints[-1], name=name)
    return name


def defect_second_parent(d, draw):
    """A loop: a link already in the tree gets a second parent joint."""
    if len(d.links) < 3:
        return None
    child = d.links[draw(st.integers(2, len(d.links) - 1))].name
    parent = d.links[draw(st.integers(1, len(d.links) - 1))].name
    d.joints.append(Joint("loop", "revolute", parent, child, limit={"lower": "-1", "upper": "1", "velocity": "1",
                                                                   "effort": "1"}))
    return child


def defect_mimic_cycle(d, draw):
    """Two moving joints that mimic each other."""
    a, b = d.joints[0], d.joints[1]
    _set_joint(d, a, mimic={"joint": b.name})
    _set_joint(d, b, mimic={"joint": a.name, "multiplier": text(draw(finite))})
    return a.name


def defect_mimic_unknown_joint(d, draw):
    """A mimic of a joint the file does not have (a ModelWarning; strict=True refuses it)."""
    joint = first(d, ("revolute", "prismatic"))
    _set_joint(d, joint, mimic={"joint": "no_such_joint"})
    return "no_such_joint"


def defect_mimic_before_a_floating_joint(d, draw):
    """A floating or planar joint below a mimic joint: the coordinate map would move its
    coordinates, which it keeps only before the first mimic joint (mimic=False loads it)."""
    master = first(d, ("revolute", "prismatic"))
    d.links.append(Link("follower_link"))
    d.joints.append(Joint("follower", "revolute", master.child, "follower_link", limit=dict(RICH_LIMIT),
                          mimic={"joint": master.name}))
    d.links.append(Link("late_link", "1", inertia=dict(RICH_INERTIA)))
    d.joints.append(Joint("late", draw(st.sampled_from(["floating", "planar"])), "follower_link", "late_link"))
    return "follower"


def defect_cycle_through_root(d, draw):
    """Every link has a parent: no root."""
    if len(d.links) < 2:
        return None
    d.joints.append(Joint("cycle", "fixed", d.links[-1].name, d.links[0].name))
    return "root"


def defect_disconnected_link(d, draw):
    d.links.append(Link("island", "1", inertia={"ixx": "1", "iyy": "1", "izz": "1", "ixy": "0", "ixz": "0",
                                               "iyz": "0"}))
    return "island"


def defect_missing_link(d, draw):
    if not d.joints:
        return None
    _set_joint(d, d.joints[-1], **{draw(st.sampled_from(["parent", "child"])): "nowhere"})
    return "nowhere"


DEFECTS = {f.__name__[len("defect_"):]: f for f in [
    defect_bad_mass, defect_negative_mass, defect_no_mass_element, defect_bad_inertia_number,
    defect_missing_inertia_component, defect_indefinite_inertia, defect_bad_com, defect_joint_type,
    defect_zero_axis, defect_planar_zero_axis, defect_bad_axis, defect_bad_origin, defect_reversed_limits, defect_negative_effort,
    defect_bad_limit_number, defect_missing_limit, defect_bad_dynamics, defect_duplicate_link,
    defect_duplicate_joint, defect_second_parent, defect_mimic_cycle, defect_mimic_unknown_joint,
    defect_mimic_before_a_floating_joint, defect_cycle_through_root, defect_disconnected_link,
    defect_missing_link]}


# an unphysical inertia and a mimic of an unknown joint load with a ModelWarning naming the element;
# strict=True refuses them
LOADED_WITH_A_WARNING = {"indefinite_inertia", "mimic_unknown_joint"}


@pytest.mark.parametrize("defect", sorted(DEFECTS))
@given(data=st.data())
@fuzz(20)
def test_a_defect_is_refused_naming_the_element(defect, data):
    d = data.draw(descriptions(max_links=5, rich=True))
    culprit = DEFECTS[defect](d, data.draw)
    assert culprit is not None
    named = rf"(?<![\w]){re.escape(culprit)}(?![\w])"
    strict = defect in LOADED_WITH_A_WARNING
    if strict:
        with pytest.warns(rd.ModelWarning, match=named):
            rd.Robot.from_urdf(d.xml())
    with pytest.raises(ValueError) as error:
        rd.Robot.from_urdf(d.xml(), strict=strict)
    assert re.search(named, str(error.value)), (culprit, str(error.value))


def test_the_root_link_inertia_is_checked_too():
    """The root link is the fixed base (its inertia does not enter the dynamics), but a
    negative mass there is still a malformed file."""
    d = Description([Link("base", "-1", inertia=dict(RICH_INERTIA)), Link("arm", "1", inertia=dict(RICH_INERTIA))],
                    [Joint("j", "continuous", "base", "arm")])
    with pytest.raises(ValueError, match=r"'base'.*mass"):
        rd.Robot.from_urdf(d.xml())


# ---- byte-level mutations ----
XML_BITS = ["<", ">", "/>", "</", '"', "'", "=", "&", "&amp;", "<link", "<joint", "<inertial>", "<!--", "-->",
            "<![CDATA[", "]]>", "\x00", "\ufffd", "nan", "-", "e9999", " ", "\n"]


@st.composite
def mutated(draw) -> str:
    xml = draw(descriptions(max_links=4)).xml()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(xml)))
        j = draw(st.integers(i, min(len(xml), i + 40)))
        op = draw(st.sampled_from(["truncate", "delete", "insert", "duplicate", "replace"]))
        if op == "truncate":
            xml = xml[:i]
        elif op == "delete":
            xml = xml[:i] + xml[j:]
        elif op == "insert":
            xml = xml[:i] + draw(st.sampled_from(XML_BITS) | st.text(max_size=5)) + xml[i:]
        elif op == "duplicate":
            xml = xml[:j] + xml[i:j] + xml[j:]
        else:
            xml = xml[:i] + draw(st.sampled_from(XML_BITS)) + xml[j:]
    return xml


def check_physical(robot: rd.Robot) -> None:
    """Finite, non-negative masses; M(q) finite and symmetric; forward dynamics finite or refused."""
    assert np.all(np.isfinite(robot.masses)) and np.all(robot.masses >= 0.0)
    v = np.full(robot.nv, 0.3)
    q = rd._core.integrate(robot.model, rd._core.neutral(robot.model)[None], v[None])[0]  # 0.3 on 1-dof joints
    M = robot.mass_matrix(q)
    assert np.all(np.isfinite(M)) and np.array_equal(M, M.T)
    assert np.all(np.isfinite(robot.inverse_dynamics(q, v, v)))
    try:
        qdd = robot.forward_dynamics(q, v, v, method="cholesky")
    except ValueError as error:
        assert "positive definite" in str(error)
    else:
        assert np.all(np.isfinite(qdd))


@given(mutated())
@fuzz(400)
def test_mutated_text_loads_or_raises_value_error(xml):
    try:
        robot = rd.Robot.from_urdf(xml) if xml.lstrip().startswith("<") else rd.Robot.from_urdf("<" + xml)
    except ValueError as error:
        assert str(error)
    else:
        check_physical(robot)


# ---- numbers ----
NUMBER_TEXTS = ["1", "0.5", ".5", "5.", "+2", "1e-3", "1E+2", "-0", "0.0", "1e-320", "1e308", "2e308", " 1", "1 ",
                "0x1p3", "1_0", "١", "1e", "e1", "1.5f", "∞", "Infinity", "nan(1)"] + BAD_NUMBERS


DECIMAL = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")


def spelled_number(s: str) -> tuple:
    """(value, certain): the float that `s` spells as a C-locale decimal (no hex, no underscores,
    no Unicode digits) or None; `certain` is False where a parser may go either way (surrounding
    spaces, subnormal numbers that underflow)."""
    if not DECIMAL.fullmatch(s.strip()):
        return None, True
    x = float(s)
    if not math.isfinite(x):
        return None, True
    return x, s == s.strip() and (x == 0.0 or abs(x) >= 2.3e-308)


@given(st.sampled_from(NUMBER_TEXTS) | st.text(alphabet="0123456789.eE+- xna", max_size=8))
@fuzz(300)
def test_a_mass_is_read_as_the_number_written_or_refused(mass):
    d = Description([Link("base"), Link("arm", mass, inertia={"ixx": "0", "iyy": "0", "izz": "0", "ixy": "0",
                                                              "ixz": "0", "iyz": "0"})],
                    [Joint("j", "continuous", "base", "arm")])
    expected, certain = spelled_number(mass)
    try:
        robot = rd.Robot.from_urdf(d.xml())
    except ValueError as error:
        assert re.search(r"\barm\b", str(error)), str(error)
        assert expected is None or expected < 0.0 or not certain, (mass, str(error))
    else:
        assert expected is not None and expected >= 0.0 and robot.total_mass == expected, mass


# ---- sizes ----
def chain_xml(n: int, kind: str = "revolute") -> str:
    inertial = '<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>'
    joints = "".join(f'<link name="l{i}">{inertial}</link><joint name="j{i}" type="{kind}"><parent link="l{i - 1}"/>'
                     f'<child link="l{i}"/><origin xyz="0 0 0.01"/><axis xyz="0 1 0"/>'
                     f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>' for i in range(1, n + 1))
    return f'<robot name="chain"><link name="l0"/>{joints}</robot>'


def test_a_deep_chain_at_the_size_limit_loads():
    start = time.monotonic()
    robot = rd.Robot.from_urdf(chain_xml(999))  # 1000 links
    assert robot.dof == 999 and robot.total_mass == 999.0
    assert np.all(np.isfinite(robot.inverse_dynamics(*np.zeros((3, 999)))))
    assert time.monotonic() - start < 20.0


def test_more_links_than_the_limit_are_refused_before_parsing():
    start = time.monotonic()
    with pytest.raises(ValueError, match=r"100001 <link> elements, more than robodyn reads \(1000\)"):
        rd.Robot.from_urdf(chain_xml(100_000, "fixed"))  # urdfdom would overflow the stack
    assert time.monotonic() - start < 2.0


def test_deeply_nested_xml_is_refused():
    xml = "<robot name='r'><link name='a'>" + "<x>" * 100_000 + "</x>" * 100_000 + "</link></robot>"
    with pytest.raises(ValueError, match=r"malformed URDF.*(DEPTH|deep)"):
        rd.Robot.from_urdf(xml)


def test_a_huge_file_of_padding_loads(tmp_path):
    path = tmp_path / "padded.urdf"
    path.write_text(chain_xml(3).replace("</robot>", " " * 20_000_000 + "<!-- " + "x" * 5_000_000 + " --></robot>"))
    assert rd.Robot.from_urdf(path).dof == 3


def test_entities_are_not_expanded():
    """tinyxml2 does not read DTDs: internal entities stay literal (no 'billion laughs'), external
    ones are never fetched."""
    laughs = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;">'
              '<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;">]><robot name="&c;"><link name="l"/></robot>')
    assert rd.Robot.from_urdf(laughs).name == "&c;"
    external = ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/hostname">]>'
                '<robot name="&x;"><link name="l"/></robot>')
    assert rd.Robot.from_urdf(external).name == "&x;"


def test_meshes_are_never_opened(tmp_path):
    d = Description([Link("base"), Link("arm", "1", inertia={"ixx": "1", "iyy": "1", "izz": "1", "ixy": "0",
                                                             "ixz": "0", "iyz": "0"})],
                    [Joint("j", "continuous", "base", "arm")])
    mesh = ('<visual><geometry><mesh filename="package://nowhere/arm.stl"/></geometry></visual>'
            f'<collision><geometry><mesh filename="{tmp_path}/missing.dae"/></geometry></collision>')
    assert rd.Robot.from_urdf(d.xml().replace("</inertial>", "</inertial>" + mesh)).dof == 1


def test_paths_that_are_not_urdf_files(tmp_path):
    (tmp_path / "binary.urdf").write_bytes(bytes(range(256)) * 10)
    for path, message in [(tmp_path, r"malformed URDF|cannot read"), (tmp_path / "binary.urdf", "malformed URDF"),
                          (tmp_path / "missing.urdf", "cannot read URDF file")]:
        with pytest.raises(ValueError, match=message):
            rd.Robot.from_urdf(path)


# ---- the corpus ----
CORPUS_FILES = sorted(CORPUS.glob("*.urdf"))


def test_the_corpus_is_there():
    assert len(CORPUS_FILES) >= 10


@pytest.mark.parametrize("path", CORPUS_FILES, ids=[p.stem for p in CORPUS_FILES])
def test_corpus(path):
    xml = path.read_text(encoding="utf-8")
    expect = re.match(r"\s*<!-- expect: (accept|warn|refuse)(.*?)-->", xml)
    assert expect, f"{path.name} has no '<!-- expect: ... -->' comment"
    if expect.group(1) == "accept":
        check_physical(rd.Robot.from_urdf(path))
        return
    if expect.group(1) == "warn":  # loads as written with a ModelWarning; strict=True refuses it
        with pytest.warns(rd.ModelWarning) as caught:
            check_physical(rd.Robot.from_urdf(path))
        for word in expect.group(2).split():
            assert any(word in str(w.message) for w in caught), (word, [str(w.message) for w in caught])
    with pytest.raises(ValueError) as error:
        rd.Robot.from_urdf(path, strict=expect.group(1) == "warn")
    for word in expect.group(2).split():
        assert word in str(error.value), (word, str(error.value))
