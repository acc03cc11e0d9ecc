"""Closed kinematic chains (issue 8): the lecture's parallelogram arm as a tree with a linear
coordinate map, and general loop-closure constraints (five-bar, four-bar) against hand-derived
Lagrangians, the coordinate-map parallelogram and energy conservation in simulation."""

import math

import numpy as np
import pytest

import robodyn as rd
from robodyn import analysis


# ---- the parallelogram arm: the lecture's closed forms ----
def parallelogram_closed_form(p, q, qd):
    """M, c, g of the lecture's parallelogram arm (slides "Robot with parallelogram structure"):
    absolute angles q1 (links 1, 3) and q2 (links 2, 4), l3 = l1, l4 = l2."""
    (m1, m2, m3, m4), (lc1, lc2, lc3, lc4), (I1, I2, I3, I4) = p["m"], p["lc"], p["I"]
    l1, l2, g0 = p["l1"], p["l2"], p["g0"]
    m11 = I1 + m1 * lc1**2 + I3 + m3 * lc3**2 + m4 * l1**2
    m22 = I2 + m2 * lc2**2 + I4 + m4 * lc4**2 + m3 * l2**2
    k = m3 * l2 * lc3 - m4 * l1 * lc4
    c21, s21 = math.cos(q[1] - q[0]), math.sin(q[1] - q[0])
    M = np.array([[m11, k * c21], [k * c21, m22]])
    # Christoffel symbols of M: only m12 = k cos(q2 - q1) depends on q
    c = np.array([-k * s21 * qd[1] ** 2, k * s21 * qd[0] ** 2])
    g = np.array([g0 * (m1 * lc1 + m3 * lc3 + m4 * l1) * math.cos(q[0]),
                  g0 * (m2 * lc2 + m3 * l2 - m4 * lc4) * math.cos(q[1])])
    return M, c, g


def random_parallelogram_parameters(rng):
    return dict(l1=rng.uniform(0.3, 1.0), l2=rng.uniform(0.2, 0.8), l5=rng.uniform(0.2, 1.0),
                m=rng.uniform(0.5, 3.0, 4), lc=rng.uniform(-0.3, 0.6, 4), I=rng.uniform(0.01, 0.2, 4),
                g0=rng.uniform(5.0, 12.0))


def test_parallelogram_matches_the_lecture_closed_form():
    rng = np.random.default_rng(8)
    for _ in range(5):
        p = random_parallelogram_parameters(rng)
        arm = rd.models.parallelogram(**p)
        for _ in range(4):
            q, qd, qdd = rng.uniform(-math.pi, math.pi, 2), rng.normal(size=2), rng.normal(size=2)
            M, c, g = parallelogram_closed_form(p, q, qd)
            np.testing.assert_allclose(arm.mass_matrix(q), M, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(arm.coriolis(q, qd), c, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(arm.gravity_torque(q), g, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(arm.inverse_dynamics(q, qd, qdd), M @ qdd + c + g, rtol=1e-12, atol=1e-11)


def test_parallelogram_loop_stays_closed_and_tool_follows_the_lecture():
    """link3_tip and link4_tip coincide for every q; p_EE = l1 (c1, s1) - l5 (c2, s2)."""
    p = dict(l1=0.7, l2=0.4, l5=0.9)
    arm = rd.models.parallelogram(**p)
    Q = np.random.default_rng(1).uniform(-math.pi, math.pi, (20, 2))
    a = arm.frame_placement(Q, "link3_tip")[:, :3, 3]
    b = arm.frame_placement(Q, "link4_tip")[:, :3, 3]
    np.testing.assert_allclose(a, b, atol=1e-14)
    tool = arm.frame_placement(Q, "tool")[:, :2, 3]
    expected = p["l1"] * np.column_stack([np.cos(Q[:, 0]), np.sin(Q[:, 0])]) - p["l5"] * np.column_stack(
        [np.cos(Q[:, 1]), np.sin(Q[:, 1])])
    np.testing.assert_allclose(tool, expected, atol=1e-14)


def structural_parameters(rng):
    """Random parameters with m3 l2 lc3 = m4 l1 lc4 (solved for lc4)."""
    p = random_parallelogram_parameters(rng)
    (_, _, m3, m4), lc = p["m"], p["lc"].copy()
    lc[3] = m3 * p["l2"] * lc[2] / (m4 * p["l1"])
    p["lc"] = lc
    return p


def test_structural_condition_decouples_the_arm():
    """m3 l2 lc3 = m4 l1 lc4: M diagonal and constant, c = 0, g1(q1) and g2(q2) (lecture)."""
    rng = np.random.default_rng(3)
    p = structural_parameters(rng)
    arm = rd.models.parallelogram(**p)
    cs = analysis.coupling_structure(arm)
    assert cs.is_diagonal and cs.is_constant_matrix
    assert str(cs).split() == ["m11", "0", ".", "m22"]
    assert analysis.gravity_structure(arm).depends_on == [{0}, {1}]
    Q, QD = rng.uniform(-math.pi, math.pi, (10, 2)), rng.normal(size=(10, 2))
    np.testing.assert_allclose(arm.coriolis(Q, QD), 0.0, atol=1e-13)
    decoupling = analysis.parallelogram_decoupled(arm)
    assert decoupling and decoupling.decoupled and not decoupling.balanced
    M, _, g = parallelogram_closed_form(p, np.zeros(2), np.zeros(2))
    np.testing.assert_allclose([decoupling.m11, decoupling.m22], np.diag(M), rtol=1e-13)
    np.testing.assert_allclose(decoupling.gravity, g, rtol=1e-13)
    assert abs(decoupling.coupling) < 1e-12


def test_without_the_structural_condition_m12_couples():
    rng = np.random.default_rng(4)
    p = random_parallelogram_parameters(rng)
    arm = rd.models.parallelogram(**p)
    decoupling = analysis.parallelogram_decoupled(arm)
    (_, _, m3, m4), lc = p["m"], p["lc"]
    assert not decoupling
    assert decoupling.coupling == pytest.approx(m3 * p["l2"] * lc[2] - m4 * p["l1"] * lc[3], rel=1e-12)
    assert analysis.coupling_structure(arm).depends_on[0][1] == {0, 1}


def balanced_parameters(m, l1, l2, lc2):
    """The g = 0 conditions with the structural one: m3 l2 lc3 = m4 l1 lc4, m1 lc1 + m3 lc3 +
    m4 l1 = 0 and m2 lc2 + m3 l2 = m4 lc4, solved for lc4, lc3, lc1 (docs/closed_chains.md)."""
    m1, m2, m3, m4 = m
    lc4 = (m2 * lc2 + m3 * l2) / m4
    lc3 = m4 * l1 * lc4 / (m3 * l2)
    lc1 = -(m3 * lc3 + m4 * l1) / m1
    return [lc1, lc2, lc3, lc4]


def test_balanced_and_decoupled_arm_is_a_pair_of_double_integrators():
    m, l1, l2 = [2.0, 1.0, 0.8, 1.5], 0.5, 0.3
    lc = balanced_parameters(m, l1, l2, lc2=0.15)
    assert lc[0] < 0 and lc[2] > l1  # a counterweight behind the base, link 3 beyond its far joint
    arm = rd.models.parallelogram(l1=l1, l2=l2, l5=0.5, m=m, lc=lc)
    decoupling = analysis.parallelogram_decoupled(arm)
    assert decoupling.decoupled and decoupling.balanced
    assert analysis.gravity_structure(arm).balanced
    rng = np.random.default_rng(5)
    Q, QD, QDD = rng.uniform(-math.pi, math.pi, (10, 2)), rng.normal(size=(10, 2)), rng.normal(size=(10, 2))
    np.testing.assert_allclose(arm.inverse_dynamics(Q, QD, QDD), QDD * [decoupling.m11, decoupling.m22], atol=1e-12)
    # one condition missing: no longer balanced
    unbalanced = rd.models.parallelogram(l1=l1, l2=l2, l5=0.5, m=m, lc=[lc[0] + 0.05] + lc[1:])
    assert analysis.parallelogram_decoupled(unbalanced).decoupled
    assert not analysis.parallelogram_decoupled(unbalanced).balanced


def test_parallelogram_by_name_and_bad_inputs():
    arm = rd.models.get("parallelogram", l1=0.6)
    assert arm.name == "parallelogram" and arm.dof == 2 and arm.joint_names == ["q1", "q2"]
    assert arm.end_effector == "tool"
    assert analysis.parallelogram_decoupled(rd.models.parallelogram())  # the defaults satisfy (*)
    with pytest.raises(ValueError, match=r"l5.*-1"):
        rd.models.parallelogram(l5=-1.0)
    with pytest.raises(ValueError, match=r"m.*\(3,\)"):
        rd.models.parallelogram(m=[1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"I\[2\]"):
        rd.models.parallelogram(I=[0.1, 0.1, -0.1, 0.1])
    with pytest.raises(ValueError, match="parallelogram form"):
        analysis.parallelogram_decoupled(rd.models.planar_2r())
    with pytest.raises(ValueError, match="2-coordinate"):
        analysis.parallelogram_decoupled(rd.models.articulated_3r())
