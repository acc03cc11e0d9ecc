"""The symbolic Euler-Lagrange model: the closed form of the 2R (docs/math.md §1.1), the Christoffel
properties, and agreement with the numeric core (M, c, g, S) on the 2R, 3R, PR and Cartesian
robots."""

import math

import numpy as np
import pytest
import sympy as sp

import robodyn as rd
from robodyn import symbolic

# l2 does not enter the dynamics (only the tool frame), so the symbolic model has no l2
PLANAR_2R = dict(m1=2.0, m2=1.0, l1=0.5, d1=0.25, d2=0.25, I1=2.0 * 0.25 / 12, I2=0.25 / 12, g0=9.81)


def thin_rod(I):
    return sp.diag(0, I, I)


def pr_description():
    """rd.models.pr by hand: the carriage slides along x, link 2 turns about z on it."""
    (q1, q2), qd = symbolic.coordinates(2)
    m1, m2, d2, I2, g0 = sp.symbols("m1 m2 d2 I2 g0", positive=True)
    u = sp.Matrix([sp.cos(q2), sp.sin(q2), 0])
    bodies = (symbolic.Body(m1, sp.ImmutableMatrix([q1, 0, 0]), sp.ImmutableMatrix(sp.eye(3)),
                            sp.ImmutableMatrix(sp.zeros(3))),
              symbolic.Body(m2, sp.ImmutableMatrix(sp.Matrix([q1, 0, 0]) + d2 * u),
                            sp.ImmutableMatrix(sp.rot_axis3(-q2)), sp.ImmutableMatrix(thin_rod(I2))))
    return symbolic.Description((q1, q2), qd, bodies, sp.ImmutableMatrix([0, -g0, 0]))


def point_mass(m, p):
    return symbolic.Body(m, sp.ImmutableMatrix(p), sp.ImmutableMatrix(sp.eye(3)), sp.ImmutableMatrix(sp.zeros(3)))


def cartesian_description():
    """rd.models.cartesian_skew by hand: joint 2 slides along (cos alpha, sin alpha, 0)."""
    (q1, q2), qd = symbolic.coordinates(2)
    m1, m2, alpha, g0 = sp.symbols("m1 m2 alpha g0", positive=True)
    p2 = sp.Matrix([q1 + q2 * sp.cos(alpha), q2 * sp.sin(alpha), 0])
    bodies = tuple(point_mass(m, p) for m, p in ((m1, sp.Matrix([q1, 0, 0])), (m2, p2)))
    return symbolic.Description((q1, q2), qd, bodies, sp.ImmutableMatrix([0, -g0, 0]))


def articulated_3r_rows():
    """rd.models.articulated_3r's DH table with its default parameters as exact rationals."""
    h, l = sp.Rational(1, 2), sp.Rational(1, 2)
    I1, I2, I3 = sp.Rational(3, 800), 2 * l**2 / 12, l**2 / 12
    return [dict(alpha=sp.pi / 2, d=h, mass=3, com=(0, -h / 2, 0), inertia=sp.diag(I1 / 2, I1, I1 / 2)),
            dict(a=l, mass=2, com=(-l / 2, 0, 0), inertia=thin_rod(I2)),
            dict(a=l, mass=1, com=(-l / 2, 0, 0), inertia=thin_rod(I3))]


def assert_agrees(robot, model, rng, samples=5):
    """M, c, g and the Christoffel S of the numeric core equal the symbolic ones to 1e-10 at random states."""
    for _ in range(samples):
        q, qd = rng.uniform(-2.0, 2.0, (2, robot.dof))
        np.testing.assert_allclose(robot.mass_matrix(q), model.M(q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.coriolis(q, qd), model.c(q, qd), rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.gravity_torque(q), model.g(q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.coriolis_matrix(q, qd), model.S(q, qd), rtol=0, atol=1e-10)
        np.testing.assert_allclose(model.S(q, qd) @ qd, model.c(q, qd), rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def planar2():
    return symbolic.lagrangian(symbolic.planar(2))


def test_planar_2r_is_the_closed_form_of_math_md(planar2):
    q1, q2 = planar2.description.q
    qd1, qd2 = planar2.description.qd
    m1, m2, l1, d1, d2, I1, I2, g0 = sp.symbols("m1 m2 l1 d1 d2 I1 I2 g0")
    subs = {s: sp.Symbol(s.name) for s in planar2.description.parameters}
    a1 = I1 + m1 * d1**2 + I2 + m2 * d2**2 + m2 * l1**2
    a2, a3, a4, a5 = m2 * l1 * d2, I2 + m2 * d2**2, g0 * (m1 * d1 + m2 * l1), g0 * m2 * d2
    M = sp.Matrix([[a1 + 2 * a2 * sp.cos(q2), a3 + a2 * sp.cos(q2)], [a3 + a2 * sp.cos(q2), a3]])
    c = sp.Matrix([-a2 * sp.sin(q2) * (qd2**2 + 2 * qd1 * qd2), a2 * sp.sin(q2) * qd1**2])
    g = sp.Matrix([a4 * sp.cos(q1) + a5 * sp.cos(q1 + q2), a5 * sp.cos(q1 + q2)])
    for derived, expected in ((planar2.M, M), (planar2.c, c), (planar2.g, g)):
        assert sp.simplify(derived.subs(subs) - expected) == sp.zeros(*expected.shape)


def test_christoffel_factorization_makes_mdot_minus_2s_skew(planar2):
    q, qd = planar2.description.q, planar2.description.qd
    Mdot = sum((planar2.M.diff(qk) * qdk for qk, qdk in zip(q, qd)), sp.zeros(2, 2))
    N = Mdot - 2 * planar2.S
    assert sp.simplify(N + N.T) == sp.zeros(2, 2)
    assert sp.simplify(planar2.S * sp.Matrix(qd) - planar2.c) == sp.zeros(2, 1)
    gamma = planar2.christoffel
    assert all(sp.simplify(gamma[k][i][j] - gamma[k][j][i]) == 0 for k in range(2) for i in range(2) for j in range(2))


def test_latex_shows_every_term(planar2):
    text = planar2.latex()
    assert text.startswith("\\begin{aligned}") and text.endswith("\\end{aligned}")
    for term in ("M(q)", "c(q, \\dot q)", "g(q)", "S(q, \\dot q)", "\\cos{\\left(q_{2} \\right)}"):
        assert term in text


def test_numeric_needs_every_parameter(planar2):
    with pytest.raises(ValueError, match="missing parameters \\['m2'\\]"):
        planar2.numeric(**{k: v for k, v in PLANAR_2R.items() if k != "m2"})
    with pytest.raises(ValueError, match="unknown parameters \\['mass'\\]"):
        planar2.numeric(mass=1.0, **PLANAR_2R)


def test_planar_2r_agrees_with_the_core(planar2):
    p = PLANAR_2R
    robot = rd.models.planar_2r(m1=p["m1"], m2=p["m2"], l1=p["l1"], l2=0.5)
    assert_agrees(robot, planar2.numeric(**p), np.random.default_rng(0))


def test_pr_agrees_with_the_core():
    model = symbolic.lagrangian(pr_description()).numeric(m1=2.0, m2=1.0, d2=0.25, I2=0.25 / 12, g0=9.81)
    assert_agrees(rd.models.pr(), model, np.random.default_rng(1))


def test_cartesian_agrees_with_the_core():
    L = symbolic.lagrangian(cartesian_description())
    assert L.S == sp.zeros(2, 2)
    for alpha, robot in ((math.pi / 2, rd.models.cartesian()), (math.pi / 4, rd.models.cartesian_skew())):
        assert_agrees(robot, L.numeric(m1=2.0, m2=1.0, alpha=alpha, g0=9.81), np.random.default_rng(2))


def test_articulated_3r_from_dh_agrees_with_the_core():
    L = symbolic.lagrangian(symbolic.dh(articulated_3r_rows()))
    assert L.M[0, 1] == 0 and L.M[0, 2] == 0 and L.M[2, 2].free_symbols == set()
    assert_agrees(rd.models.articulated_3r(), L.numeric(g0=9.81), np.random.default_rng(3))


def test_dh_without_values_has_symbolic_inertial_parameters():
    description = symbolic.dh([dict(a=sp.Symbol("l1"))])
    names = {s.name for s in description.parameters}
    assert names == {"l1", "m1", "cx1", "cy1", "cz1", "Ixx1", "Ixy1", "Ixz1", "Iyy1", "Iyz1", "Izz1", "g0"}
    L = symbolic.lagrangian(description)
    assert L.S == sp.zeros(1, 1)
    assert sp.simplify(L.g[0]) == 0  # joint 1 is vertical: gravity does no work on it
