"""Free-flyer, spherical and planar joints (docs/math.md §1.6) against Pinocchio's JointModelFreeFlyer,
JointModelSpherical and JointModelPlanar on seeded random trees mixing them with revolute and
prismatic joints: sizes, the configuration space (neutral, integrate, difference) and the
dynamics, to 1e-12 relative."""

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from conftest import relative_error
from multi_dof_trees import KINDS, random_state, random_tree

TOL = 1e-12
TREES = [(seed, tuple(np.random.default_rng(seed).choice(KINDS, size=5))) for seed in range(12)]
TREES += [(100, ("floating", "revolute", "revolute", "spherical", "prismatic", "planar", "revolute"))]


def _close(what, actual, expected, tol=TOL):
    err = relative_error(actual, expected)
    assert err <= tol, f"{what}: relative error {err:.2e}"


@pytest.fixture(params=TREES, ids=lambda t: f"{t[0]}-" + "-".join(t[1]))
def tree(request):
    seed, kinds = request.param
    return random_tree(seed, kinds)


def test_sizes(tree):
    robot, model = tree
    assert (robot.nq, robot.nv, robot.dof) == (model.nq, model.nv, model.nv)


def test_configuration_space(tree):
    robot, model = tree
    rng = np.random.default_rng(1)
    np.testing.assert_array_equal(rd._core.neutral(robot._model), pin.neutral(model))
    for _ in range(3):
        q0, v, _ = random_state(model, rng)
        q1, _, _ = random_state(model, rng)
        v *= 3.0  # rotations beyond pi
        _close("integrate", rd._core.integrate(robot._model, q0[None], v[None])[0], pin.integrate(model, q0, v))
        _close("difference", rd._core.difference(robot._model, q0[None], q1[None])[0], pin.difference(model, q0, q1))


def test_dynamics(tree):
    robot, model = tree
    data = model.createData()
    rng = np.random.default_rng(2)
    for _ in range(3):
        q, v, a = random_state(model, rng)
        tau = rng.normal(size=model.nv)
        _close("inverse_dynamics", robot.inverse_dynamics(q, v, a), pin.rnea(model, data, q, v, a))
        M = pin.crba(model, data, q)
        _close("mass_matrix", robot.mass_matrix(q), np.triu(M) + np.triu(M, 1).T)
        for method in ("aba", "cholesky"):
            _close(f"forward_dynamics {method}", robot.forward_dynamics(q, v, tau, method=method),
                   pin.aba(model, data, q, v, tau))
        _close("gravity_torque", robot.gravity_torque(q), pin.computeGeneralizedGravity(model, data, q))
        C = pin.computeCoriolisMatrix(model, data, q, v)
        _close("coriolis", robot.coriolis(q, v), C @ v)
        _close("coriolis_matrix", robot.coriolis_matrix(q, v), C)
        _close("nonlinear_effects", robot.nonlinear_effects(q, v), pin.nonLinearEffects(model, data, q, v))
        pin.computeAllTerms(model, data, q, v)
        _close("kinetic_energy", robot.kinetic_energy(q, v), data.kinetic_energy)
        _close("potential_energy", robot.potential_energy(q), data.potential_energy)


def test_kinematics_and_centroidal(tree):
    robot, model = tree
    data = model.createData()
    q, v, _ = random_state(model, np.random.default_rng(3))
    pin.computeJointJacobians(model, data, q)
    for name in robot.body_names[-1:] + robot.body_names[:1]:
        jid = model.getJointId(name + "_joint") if model.existJointName(name + "_joint") else None
        if jid is None:
            continue
        for reference, pin_reference in (("local_world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL),
                                         ("world", pin.WORLD)):
            _close(f"jacobian {name} {reference}", robot.jacobian(q, name, reference=reference),
                   pin.getJointJacobian(model, data, jid, pin_reference))
    _close("center_of_mass", robot.center_of_mass(q), pin.centerOfMass(model, data, q))
    _close("centroidal_momentum_matrix", robot.centroidal_momentum_matrix(q), pin.computeCentroidalMap(model, data, q))
    pin.computeCentroidalMomentumTimeVariation(model, data, q, v, np.zeros(model.nv))
    _close("centroidal_momentum_bias", robot.centroidal_momentum_bias(q, v), data.dhg.vector)


def test_batches_equal_single_calls(tree):
    robot, model = tree
    rng = np.random.default_rng(4)
    Q, V, A = map(np.array, zip(*(random_state(model, rng) for _ in range(4))))
    batch = robot.inverse_dynamics(Q, V, A)
    for t in range(len(Q)):
        np.testing.assert_array_equal(batch[t], robot.inverse_dynamics(Q[t], V[t], A[t]))
    np.testing.assert_array_equal(robot.mass_matrix(Q, threads=2)[1], robot.mass_matrix(Q[1]))


def test_bad_configurations_raise_value_error():
    robot, model = random_tree(0, ("floating", "spherical", "revolute"))
    q, v, a = random_state(model, np.random.default_rng(5))
    with pytest.raises(ValueError, match=r"q has shape \(10,\), expected \(12,\)"):
        robot.inverse_dynamics(q[:robot.nv], v, a)
    for bad in (0.0, 1.01):
        q_bad = q.copy()
        q_bad[3:7] *= bad
        with pytest.raises(ValueError, match=r"q\[3:7\] \(the quaternion of the free-flyer joint 'b0_joint'\) has norm"):
            robot.mass_matrix(q_bad)
    q_bad = q.copy()
    q_bad[4] = np.nan
    with pytest.raises(ValueError, match="q"):
        robot.mass_matrix(q_bad)
    q_bad = q.copy()
    q_bad[7:11] = 0.0
    with pytest.raises(ValueError, match="spherical joint 'b1_joint'"):
        robot.gravity_torque(q_bad)
    q_near = q.copy()
    q_near[3:7] *= 1.0 + 5e-7  # within the tolerance: used normalized
    _close("a quaternion off unit norm by 5e-7", robot.gravity_torque(q_near), robot.gravity_torque(q))
