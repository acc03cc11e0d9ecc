"""The API on robots with multi-dof joints (free-flyer, spherical, planar; docs/math.md,
"Multi-dof joints"): each method against Pinocchio, a closed form or finite differences through
the configuration space (q (+) v) on seeded random trees mixing every joint type, and the
functions that assume 1-dof coordinates refusing with a ValueError that names the joint.

Tolerances: Pinocchio and closed forms 1e-10 relative to the scale of the compared quantity;
finite differences (central, in both the perturbation and the time step) 1e-6.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import analysis, cli, identification, optimal
from multi_dof_trees import random_tree

KINDS = ["floating", "revolute", "spherical", "prismatic", "planar", "revolute", "revolute"]
SEEDS = [1, 2, 3]
TOL = 1e-10
FD_TOL = 1e-6


def build(seed, kinds=KINDS, rooted=False):
    """A robodyn Robot and the matching Pinocchio model (multi_dof_trees.random_tree)."""
    return random_tree(seed, kinds, rooted)


@pytest.fixture(scope="module", params=SEEDS)
def case(request):
    robot, pm = build(request.param)
    rng = np.random.default_rng(request.param + 100)
    q = pin.randomConfiguration(pm, -np.ones(pm.nq), np.ones(pm.nq))
    return robot, pm, pm.createData(), q, rng.normal(size=pm.nv), rng.normal(size=pm.nv)


def close(a, b, tol=TOL):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.abs(b).max()))
    assert np.abs(a - b).max() <= tol * scale, np.abs(a - b).max() / scale


def pin_mass_matrix(pm, pd, q):
    M = pin.crba(pm, pd, q)
    return np.triu(M) + np.triu(M, 1).T


def test_the_models_agree_and_have_every_joint_type(case):
    robot, pm, pd, q, v, a = case
    assert (robot.nq, robot.nv) == (pm.nq, pm.nv) == (19, 16)
    assert robot.multi_dof_joints == ["b0_joint", "b2_joint", "b4_joint"]
    close(robot.inverse_dynamics(q, v, a), pin.rnea(pm, pd, q, v, a))


# ---- derivatives and linearization ----
def test_inverse_dynamics_derivatives_match_pinocchio(case):
    robot, pm, pd, q, v, a = case
    pin.computeRNEADerivatives(pm, pd, q, v, a)
    dq, dv = robot.inverse_dynamics_derivatives(q, v, a)
    close(dq, pd.dtau_dq)
    close(dv, pd.dtau_dv)


def test_forward_dynamics_derivatives_match_pinocchio(case):
    robot, pm, pd, q, v, tau = case
    pin.computeABADerivatives(pm, pd, q, v, tau)
    dq, dv, dtau = robot.forward_dynamics_derivatives(q, v, tau)
    close(dq, pd.ddq_dq)
    close(dv, pd.ddq_dv)
    close(dtau, np.triu(pd.Minv) + np.triu(pd.Minv, 1).T)


def test_gravity_jacobian_matches_pinocchio(case):
    robot, pm, pd, q, _, _ = case
    close(robot.gravity_jacobian(q), pin.computeGeneralizedGravityDerivatives(pm, pd, q))


def ad(kind, w):
    """The matrix of ad_w = [w, .] in the Lie algebra of a multi-dof joint, from Pinocchio's
    se(3) action: [linear; angular] for the free-flyer, so(3), and se(2) as (vx, vy, omega)."""
    if kind == "floating":
        return pin.Motion(w).action
    if kind == "spherical":
        return pin.skew(w)
    x = pin.Motion(np.array([w[0], w[1], 0, 0, 0, w[2]])).action
    return x[np.ix_([0, 1, 5], [0, 1, 5])]


def tangent_transport(robot, v):
    """The upper left block of A: -ad(v_j) on each multi-dof joint j, 0 elsewhere."""
    block = np.zeros((robot.nv, robot.nv))
    model = robot.model
    for first, conf in zip(model.multi_dof_first, (model.configurations[f] for f in model.multi_dof_first)):
        kind = {rd._core.JointConfiguration.FreeFlyer: "floating", rd._core.JointConfiguration.Spherical: "spherical",
                rd._core.JointConfiguration.Planar: "planar"}[conf]
        n = 6 if kind == "floating" else 3
        block[first:first + n, first:first + n] = -ad(kind, v[first:first + n])
    return block


def test_linearize_is_the_tangent_space_linearization(case):
    """A = [[-ad(qd), I], [dqdd/dq, dqdd/dqd]], B = [[0], [M^-1]] with Pinocchio's ABA derivatives."""
    robot, pm, pd, q, v, a = case
    A, B = robot.linearize(q, v, a)
    n = robot.nv
    tau = pin.rnea(pm, pd, q, v, a)
    pin.computeABADerivatives(pm, pd, q, v, tau)
    close(A[:n, :n], tangent_transport(robot, v))
    close(A[:n, n:], np.eye(n))
    close(A[n:, :n], pd.ddq_dq, 1e-9)
    close(A[n:, n:], pd.ddq_dv, 1e-9)
    close(B[:n], np.zeros((n, n)))
    close(B[n:], np.triu(pd.Minv) + np.triu(pd.Minv, 1).T, 1e-9)


def test_linearize_matches_finite_differences_through_integrate():
    """d e / dt = A e for e = (q_d (-) q, qd - qd_d) at x = (q_d (+) eps dq, qd_d + eps dqd):
    central differences in eps and in time along q(t) = q (+) t qd (exact to first order in t)."""
    robot, pm = build(4)
    rng = np.random.default_rng(7)
    q, v, a = robot.random_configuration(rng), rng.normal(size=robot.nv), rng.normal(size=robot.nv)
    tau = robot.inverse_dynamics(q, v, a)
    A, _ = robot.linearize(q, v, a)
    n, eps, h = robot.nv, 1e-4, 1e-4

    def rate(x):  # d e / dt at the perturbed state x = [dq; dqd]
        qe, ve = robot.integrate(q, x[:n]), v + x[n:]
        e_plus = robot.difference(robot.integrate(q, v, h), robot.integrate(qe, ve, h))
        e_minus = robot.difference(robot.integrate(q, v, -h), robot.integrate(qe, ve, -h))
        return np.concatenate([(e_plus - e_minus) / (2 * h), robot.forward_dynamics(qe, ve, tau) - a])

    A_fd = np.column_stack([(rate(eps * e) - rate(-eps * e)) / (2 * eps) for e in np.eye(2 * n)])
    close(A, A_fd, FD_TOL)
    assert np.abs(A[:n, :n]).max() > 0.1  # the transport term is there to be checked


# ---- the regressor and identification ----
def test_regressor_matches_pinocchio(case):
    """Each body's 10 columns (the last sub-body of a multi-dof joint carries the body) are
    Pinocchio's; the massless sub-bodies' parameters are zero, so Y pi = tau."""
    robot, pm, pd, q, v, a = case
    Y = robot.regressor(q, v, a)
    Y_pin = pin.computeJointTorqueRegressor(pm, pd, q, v, a)
    for j in range(1, pm.njoints):
        b = robot.body_names.index(pm.names[j].removesuffix("_joint"))
        cols = Y[:, 10 * b:10 * b + 10]
        close(identification.to_pinocchio_order(cols), Y_pin[:, 10 * (j - 1):10 * j])
    close(Y @ robot.inertial_parameters(), pin.rnea(pm, pd, q, v, a))


@pytest.mark.parametrize("seed", SEEDS)
def test_the_base_rows_are_the_newton_euler_equations_of_the_whole_robot(seed):
    """The free-flyer's 6 torques are the wrench on the base body, in its frame about its
    origin, that the whole robot's momentum needs: hdot_G - [m g; 0], moved from the CoM."""
    robot, _ = build(seed, rooted=True)
    rng = np.random.default_rng(seed)
    q, v, a = robot.random_configuration(rng), rng.normal(size=robot.nv), rng.normal(size=robot.nv)
    tau = robot.regressor(q, v, a)[:6] @ robot.inertial_parameters()
    hdot = robot.centroidal_momentum_matrix(q) @ a + robot.centroidal_momentum_bias(q, v)
    force = hdot[:3] - robot.total_mass * robot.gravity
    X = robot.frame_placement(q, "b0")
    R, p = X[:3, :3], X[:3, 3]
    torque = hdot[3:] + np.cross(robot.center_of_mass(q) - p, force)
    close(tau, np.concatenate([R.T @ force, R.T @ torque]))


def test_base_parameters_and_identify_on_a_floating_robot():
    """base_parameters samples random configurations (their count is the rank of the stacked
    regressor); identify with qd and qdd given reproduces noise-free torques exactly."""
    robot, pm = build(5, ["floating", "revolute", "spherical"])
    base = identification.base_parameters(robot, samples=60)
    rng = np.random.default_rng(3)
    Q = np.array([robot.random_configuration(rng) for _ in range(80)])
    V, A = rng.normal(size=(80, robot.nv)), rng.normal(size=(80, robot.nv))
    Y = robot.regressor(Q, V, A)
    W = Y.reshape(-1, Y.shape[-1])
    assert base.count == np.linalg.matrix_rank(W, tol=1e-9 * np.abs(W).max())
    tau = robot.inverse_dynamics(Q, V, A)
    result = identification.identify(robot, np.arange(80) * 0.01, Q, tau, qd=V, qdd=A, progress=False)
    # (result.predict and result.robot evaluate a copy of the robot, which needs the serialization
    # of multi-dof joints; the base regressor of the data gives the same prediction)
    close(result.base.base_regressor(Y) @ result.base_parameters, tau, 1e-8)
    close(Y @ result.parameters, tau, 1e-8)
    with pytest.raises(ValueError, match="b0_joint.*give qd and qdd"):
        identification.identify(robot, np.arange(80) * 0.01, Q, tau, progress=False)


# ---- task space ----
@pytest.mark.parametrize("body", ["b6", "b5", "b0"])
def test_jacobians_match_pinocchio(case, body):
    robot, pm, pd, q, v, _ = case
    jid = pm.getJointId(body + "_joint")
    pin.computeJointJacobians(pm, pd, q)
    for reference, pin_reference in [("local_world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL),
                                     ("world", pin.WORLD)]:
        close(robot.jacobian(q, body, reference=reference), pin.getJointJacobian(pm, pd, jid, pin_reference))
    pin.forwardKinematics(pm, pd, q, v, np.zeros(pm.nv))
    classical = pin.getClassicalAcceleration(pm, pd, jid, pin.LOCAL_WORLD_ALIGNED)
    close(robot.jdot_qd(q, v, body), classical.vector)
    pin.computeJointJacobiansTimeVariation(pm, pd, q, v)
    Jdot = robot.jacobian_derivative(q, v, body)
    close(Jdot, pin.getJointJacobianTimeVariation(pm, pd, jid, pin.LOCAL_WORLD_ALIGNED))
    h = 1e-5
    J_fd = (robot.jacobian(robot.integrate(q, v, h), body) - robot.jacobian(robot.integrate(q, v, -h), body)) / (2 * h)
    close(Jdot, J_fd, FD_TOL)
    close(Jdot @ v, robot.jdot_qd(q, v, body))


@pytest.mark.parametrize("seed", SEEDS)
def test_task_space_matches_the_closed_form(seed):
    """Lambda = (J M^-1 J^T)^-1, mu = Lambda (J M^-1 c - Jdot qd), p = Lambda J M^-1 g from
    Pinocchio's M, c, g, J and classical acceleration, at the last body (below the free-flyer)."""
    robot, pm = build(seed, rooted=True)
    pd = pm.createData()
    rng = np.random.default_rng(seed)
    q, v = robot.random_configuration(rng), rng.normal(size=robot.nv)
    ts = robot.task_space(q, v, "b6")
    jid = pm.getJointId("b6_joint")
    M = pin_mass_matrix(pm, pd, q)
    pin.computeJointJacobians(pm, pd, q)
    J = pin.getJointJacobian(pm, pd, jid, pin.LOCAL_WORLD_ALIGNED)
    pin.forwardKinematics(pm, pd, q, v, np.zeros(pm.nv))
    jdot_qd = pin.getClassicalAcceleration(pm, pd, jid, pin.LOCAL_WORLD_ALIGNED).vector
    g = pin.computeGeneralizedGravity(pm, pd, q)
    c = pin.nle(pm, pd, q, v) - g
    Minv_JT = np.linalg.solve(M, J.T)
    Lambda = np.linalg.inv(J @ Minv_JT)
    close(ts.inertia, Lambda, 1e-9)
    close(ts.mu, Lambda @ (J @ np.linalg.solve(M, c) - jdot_qd), 1e-9)
    close(ts.p, Lambda @ J @ np.linalg.solve(M, g), 1e-9)
    close(ts.jbar, Minv_JT @ Lambda, 1e-9)
    close(ts.nullspace, np.eye(robot.nv) - J.T @ (Minv_JT @ Lambda).T, 1e-9)


# ---- Coriolis, energies, centroidal ----
def test_coriolis_matrix_is_skew_compatible_along_the_configuration_space(case):
    """Mdot - 2 S is skew with Mdot = dM/dt along q(t) = q (+) t qd (central differences),
    S qd = c, and mass_matrix_derivative = S + S^T = that Mdot."""
    robot, pm, pd, q, v, _ = case
    h = 1e-5
    Mdot = (robot.mass_matrix(robot.integrate(q, v, h)) - robot.mass_matrix(robot.integrate(q, v, -h))) / (2 * h)
    S = robot.coriolis_matrix(q, v)
    K = Mdot - 2 * S
    close(K + K.T, np.zeros_like(K), FD_TOL)
    close(robot.mass_matrix_derivative(q, v), Mdot, FD_TOL)
    close(S @ v, robot.coriolis(q, v))
    close(S, pin.computeCoriolisMatrix(pm, pd, q, v))
    close(robot.coriolis(q, v), pin.nle(pm, pd, q, v) - pin.computeGeneralizedGravity(pm, pd, q))


def test_energies_match_pinocchio(case):
    robot, pm, pd, q, v, _ = case
    T = robot.kinetic_energy(q, v)
    close(T, 0.5 * v @ pin_mass_matrix(pm, pd, q) @ v)
    close(T, pin.computeKineticEnergy(pm, pd, q, v))
    close(robot.potential_energy(q), pin.computePotentialEnergy(pm, pd, q))


def test_centroidal_quantities_match_pinocchio(case):
    robot, pm, pd, q, v, _ = case
    close(robot.center_of_mass(q), pin.centerOfMass(pm, pd, q))
    close(robot.com_jacobian(q), pin.jacobianCenterOfMass(pm, pd, q))
    close(robot.centroidal_momentum_matrix(q), pin.computeCentroidalMap(pm, pd, q))
    close(robot.centroidal_momentum(q, v), pin.computeCentroidalMomentum(pm, pd, q, v).vector)
    pin.computeCentroidalMomentumTimeVariation(pm, pd, q, v, np.zeros(pm.nv))
    close(robot.centroidal_momentum_bias(q, v), pd.dhg.vector)
    close(robot.com_velocity(q, v), pd.vcom[0])


# ---- batches and threads ----
def batch_calls(robot):
    """name -> (method, the argument kinds): q (nq), v (nv)."""
    return {
        "inverse_dynamics": (robot.inverse_dynamics, "qvv"), "mass_matrix": (robot.mass_matrix, "q"),
        "gravity_torque": (robot.gravity_torque, "q"), "coriolis": (robot.coriolis, "qv"),
        "nonlinear_effects": (robot.nonlinear_effects, "qv"), "coriolis_matrix": (robot.coriolis_matrix, "qv"),
        "mass_matrix_derivative": (robot.mass_matrix_derivative, "qv"),
        "forward_dynamics": (robot.forward_dynamics, "qvv"),
        "forward_dynamics_cholesky": (lambda *x, **kw: robot.forward_dynamics(*x, method="cholesky", **kw), "qvv"),
        "inverse_dynamics_fext": (lambda *x, **kw: robot.inverse_dynamics(*x, f_ext={"b6": np.ones(6)}, **kw),
                                  "qvv"),
        "kinetic_energy": (robot.kinetic_energy, "qv"), "potential_energy": (robot.potential_energy, "q"),
        "jacobian": (lambda q, **kw: robot.jacobian(q, "b6", reference="local", **kw), "q"),
        "frame_placement": (lambda q, **kw: robot.frame_placement(q, "b6", **kw), "q"),
        "jdot_qd": (lambda q, v, **kw: robot.jdot_qd(q, v, "b6", **kw), "qv"),
        "jacobian_derivative": (lambda q, v, **kw: robot.jacobian_derivative(q, v, "b6", **kw), "qv"),
        "center_of_mass": (robot.center_of_mass, "q"), "com_velocity": (robot.com_velocity, "qv"),
        "com_jacobian": (robot.com_jacobian, "q"),
        "centroidal_momentum_matrix": (robot.centroidal_momentum_matrix, "q"),
        "centroidal_momentum": (robot.centroidal_momentum, "qv"),
        "centroidal_momentum_bias": (robot.centroidal_momentum_bias, "qv"),
        "inverse_dynamics_derivatives": (robot.inverse_dynamics_derivatives, "qvv"),
        "forward_dynamics_derivatives": (robot.forward_dynamics_derivatives, "qvv"),
        "gravity_jacobian": (robot.gravity_jacobian, "q"), "linearize": (robot.linearize, "qvv"),
        "linearization_terms": (robot.linearization_terms, "qvv"),
        "regressor": (robot.regressor, "qvv"), "regressor_derivatives": (robot.regressor_derivatives, "qvv"),
        "forward_dynamics_stiction": (robot.forward_dynamics_stiction, "qvv"),
        "task_space": (lambda q, v, **kw: robot.task_space(q, v, "b6", damping=0.1, **kw), "qv"),
        "integrate": (robot.integrate, "qv"), "normalize": (robot.normalize, "q"),
    }


def _rows(result, t):
    if isinstance(result, tuple):
        return tuple(_rows(x, t) for x in result)
    if hasattr(result, "__dataclass_fields__"):
        return {k: _rows(getattr(result, k), t) for k in result.__dataclass_fields__}
    return np.asarray(result)[t] if np.ndim(result) else result


def _equal(a, b):
    if isinstance(a, dict):
        return all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return all(_equal(x, y) for x, y in zip(a, b))
    return np.array_equal(np.asarray(a), np.asarray(b))


def test_batches_equal_single_calls_in_any_number_of_threads():
    robot, _ = build(2)
    rng = np.random.default_rng(11)
    Q = np.array([robot.random_configuration(rng) for _ in range(5)])
    V = rng.normal(size=(2, 5, robot.nv))
    for name, (method, kinds) in batch_calls(robot).items():
        args = [Q if k == "q" else V[i - 1] for i, k in enumerate(kinds)]
        threaded = name not in ("integrate", "normalize")  # one loop without threads
        batch = method(*args, threads=1) if threaded else method(*args)
        if threaded:
            assert _equal(_rows(batch, slice(None)), _rows(method(*args, threads=2), slice(None))), name
        for t in range(len(Q)):
            single = method(*(x[t] for x in args))
            assert _equal(_rows(batch, t), _rows(single, slice(None))), name


# ---- the configuration space ----
def test_configuration_space_matches_pinocchio(case):
    robot, pm, _, q, v, _ = case
    rng = np.random.default_rng(5)
    close(robot.neutral(), pin.neutral(pm), 0.0)
    close(robot.integrate(q, v), pin.integrate(pm, q, v))
    close(robot.integrate(q, v, dt=0.3), pin.integrate(pm, q, 0.3 * v))
    q1 = pin.randomConfiguration(pm, -np.ones(pm.nq), np.ones(pm.nq))
    close(robot.difference(q, q1), pin.difference(pm, q, q1))
    Q0 = np.array([pin.randomConfiguration(pm, -np.ones(pm.nq), np.ones(pm.nq)) for _ in range(4)])
    Q1 = np.array([pin.randomConfiguration(pm, -np.ones(pm.nq), np.ones(pm.nq)) for _ in range(4)])
    V = rng.normal(size=(4, pm.nv))
    close(robot.integrate(Q0, V, 0.5), np.array([pin.integrate(pm, x, 0.5 * y) for x, y in zip(Q0, V)]))
    close(robot.difference(Q0, Q1), np.array([pin.difference(pm, x, y) for x, y in zip(Q0, Q1)]))
    close(robot.difference(q1, robot.integrate(q, robot.difference(q, q1))), np.zeros(pm.nv))  # up to -quaternion
    scaled = q.copy()
    scaled[3:7] *= 3.0
    close(robot.normalize(scaled), pin.normalize(pm, scaled))


def test_random_configuration_draws_within_the_documented_boxes():
    robot, pm = build(1)
    robot.add_body("slider", "b6", "prismatic", limits={"lower": 0.2, "upper": 0.3})
    Q = np.array([robot.random_configuration(seed) for seed in range(200)])
    assert np.array_equal(robot.random_configuration(7), robot.random_configuration(np.random.default_rng(7)))
    for block in [slice(3, 7), slice(8, 12)]:  # the free-flyer's and the spherical joint's quaternions
        close(np.linalg.norm(Q[:, block], axis=1), np.ones(200), 1e-15)
        assert np.abs(Q[:, block].mean(axis=0)).max() < 0.15  # spread over S^3, both hemispheres
    close(np.hypot(Q[:, 15], Q[:, 16]), np.ones(200), 1e-15)  # the planar joint's (cos, sin)
    assert np.abs(Q[:, :3]).max() <= 1.0 and np.abs(Q[:, :3]).max() > 0.9
    revolute = Q[:, 7]
    assert np.abs(revolute).max() <= np.pi and np.abs(revolute).max() > 3.0
    assert Q[:, -1].min() >= 0.2 and Q[:, -1].max() <= 0.3
    robot.inverse_dynamics(Q, np.zeros((200, robot.nv)), np.zeros((200, robot.nv)))  # all valid


@pytest.mark.parametrize("defect", ["zero", "nan", "size nv"])
def test_bad_configurations_raise_value_errors_naming_q(defect):
    robot, _ = build(1)
    q = robot.neutral()
    if defect == "zero":
        q[3:7] = 0.0
        message = r"q\[3:7\] \(the quaternion of the free-flyer joint 'b0_joint'\) has norm 0"
    elif defect == "nan":
        q[5] = np.nan
        message = r"q must be finite"
    else:
        q = np.zeros(robot.nv)
        message = r"q has shape \(16,\), expected \(19,\)"
    v = np.zeros(robot.nv)
    for call in (lambda: robot.inverse_dynamics(q, v, v), lambda: robot.mass_matrix(q), lambda: robot.linearize(q),
                 lambda: robot.jacobian(q), lambda: robot.inverse_dynamics_derivatives(q, v, v)):
        with pytest.raises(ValueError, match=message):
            call()
    with pytest.raises(ValueError, match=r"q\b"):
        robot.integrate(q, v)
    if defect == "zero":
        with pytest.raises(ValueError, match=r"normalize: q\[3:7\].*has norm 0"):
            robot.normalize(q)
    if defect == "size nv":
        with pytest.raises(ValueError, match=r"q has shape \(16,\), expected \(19,\).*nv was given"):
            robot.integrate(q, v)


# ---- what refuses multi-dof joints, and what works on their 1-dof joints ----
def refusals(robot):
    q = robot.neutral()
    return {
        "coupling_structure": lambda: analysis.coupling_structure(robot),
        "gravity_structure": lambda: analysis.gravity_structure(robot),
        "dynamic_bounds": lambda: analysis.dynamic_bounds(robot),
        "certified_bounds": lambda: analysis.certified_bounds(robot, np.zeros(robot.nv), np.ones(robot.nv)),
        "carried_distances": lambda: analysis.carried_distances(robot, np.zeros(robot.nv), np.ones(robot.nv)),
        "coriolis_gain": lambda: analysis.coriolis_gain(robot, q),
        "counterweight": lambda: analysis.counterweight(robot, "b1", mass=1.0),
        "parallelogram_decoupled": lambda: analysis.parallelogram_decoupled(robot),
        "motor_side": lambda: robot.motor_side(q),
        "set_transmission": lambda: robot.set_transmission(np.eye(robot.nv), 1.0),
        "with_rotor_bodies": lambda: robot.with_rotor_bodies(1e-4, 10.0),
        "coordinate_change": lambda: robot.coordinate_change(lambda x: (x, np.eye(robot.nv)), q, np.zeros(robot.nv)),
        "ElasticJointRobot": lambda: rd.ElasticJointRobot(robot, 100.0, 1.0),
        "ClosedChainRobot": lambda: rd.ClosedChainRobot(robot, [("b5", "b6")]),
        "minimum_time": lambda: optimal.minimum_time(robot, q, q, 10.0),
        "minimum_energy": lambda: optimal.minimum_energy(robot, q, q, 1.0),
        "energy": lambda: optimal.energy(robot, rd.trajectory.cubic(q, q, 1.0)),
        "excitation": lambda: identification.excitation(robot, 1.0),
        "random_excitation": lambda: identification.random_excitation(robot, 1.0),
        "set_motors": lambda: robot.set_motors(1e-4, 10.0),
    }


@pytest.mark.parametrize("name", sorted(refusals(build(1)[0])))
def test_what_assumes_one_dof_coordinates_refuses_naming_the_joint(name):
    robot, _ = build(1)
    with pytest.raises(ValueError, match=rf"{name.removeprefix('random_')}.*'b0_joint'"):
        refusals(robot)[name]()


def test_coordinate_maps_refuse_multi_dof_joints():
    robot, _ = build(1)
    with pytest.raises(ValueError, match="multi-dof"):
        robot.set_coordinate_map(np.eye(robot.nv)[:, :3])


def test_motors_and_friction_act_on_the_one_dof_joints():
    """set_motors on the revolute and prismatic coordinates adds B_m there; a scalar friction
    level reaches those coordinates only, and a level on a multi-dof coordinate raises."""
    robot, pm = build(1)
    pd = pm.createData()
    one_dof = [name for name, kind in zip(robot.joint_names, robot.joint_types) if kind in ("revolute", "prismatic")
               and name in ("b1_joint", "b3_joint", "b5_joint", "b6_joint")]
    assert len(one_dof) == 4
    robot.set_motors(1e-3, 10.0, joints=one_dof)
    q = robot.neutral()
    B = np.zeros(robot.nv)
    B[[robot.joint_names.index(j) for j in one_dof]] = 0.1
    close(robot.mass_matrix(q), pin_mass_matrix(pm, pd, q) + np.diag(B))
    robot.set_friction(viscous=0.5)
    v = np.ones(robot.nv)
    expected = np.zeros(robot.nv)
    expected[[robot.joint_names.index(j) for j in one_dof]] = 0.5
    close(robot.friction_torque(v), expected)
    with pytest.raises(ValueError, match=r"coulomb\[0\].*multi-dof joint 'b0_joint'"):
        robot.set_friction(coulomb=np.full(robot.nv, 0.5))
    robot.set_friction(viscous=np.full(robot.nv, 0.5))  # damping, MuJoCo's of ball and free joints
    close(robot.friction_torque(v), np.full(robot.nv, 0.5))
    with pytest.raises(ValueError, match="belongs to the free-flyer 'b0_joint', which has no motor"):
        robot.set_motors(1e-3, 10.0, joints=[robot.joint_names[0]])


def test_inspect_reports_a_floating_robot():
    robot, pm = build(1)
    text = cli.summary(robot, "floating", bounds=True)
    q = robot.neutral()
    com = ", ".join(cli._num(x) for x in robot.center_of_mass(q))
    assert f"nq = {robot.nq}, nv = {robot.nv}" in text
    assert f"total mass {cli._num(robot.total_mass)} kg" in text
    assert f"centre of mass at the neutral configuration: ({com}) m" in text
    assert "multi-dof joints: b0_joint (floating), b2_joint (spherical), b4_joint (planar)" in text
    close(robot.total_mass, sum(inertia.mass for inertia in pm.inertias))
