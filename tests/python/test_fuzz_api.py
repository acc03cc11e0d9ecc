"""Fuzzing the Python API: every public evaluation of Robot and ElasticJointRobot, and
rd.simulate, with inputs of random shapes, dtypes (int, bool, float32, complex, object), NaN and
inf entries, Fortran-order, strided and reversed arrays, lists, 0-d arrays and zero-length
batches. Every call ends in a result or a ValueError whose message names the argument (or says
"complex"); valid inputs give results bit-identical to those of the same values as C-contiguous
float64 arrays. Non-numeric objects (strings, None inside object arrays) may also raise the
TypeError of the argument conversion, which names the argument in the signature it prints.

Robot.save and Robot.load meet bad paths, directories, files of other kinds and random bytes;
deserialize_model meets random bytes and models' bytes with flipped bytes or cut short: each
gives the same model back (its bytes written again are the bytes read) or a ValueError.

Hypothesis runs derandomized (the same examples every run); ROBODYN_FUZZ_EXAMPLES=<n> runs a
random campaign of n examples per test. The corpus tests/data/fuzz/api_cases.json replays
interesting inputs. docs/robustness.md lists the rules.
"""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
import warnings
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import robodyn as rd
from robodyn import _core
from hand_models import four_bar

CORPUS = Path(__file__).resolve().parents[1] / "data" / "fuzz" / "api_cases.json"
CAMPAIGN = int(os.environ.get("ROBODYN_FUZZ_EXAMPLES", "0"))


def fuzz(examples: int):
    return settings(max_examples=CAMPAIGN or examples, deadline=None, derandomize=not CAMPAIGN,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# ---- the robots ----
def fuzz_robot() -> rd.Robot:
    """Three joints (revolute, prismatic, revolute) on two branches, a tool frame, motors and
    static and LuGre friction: every evaluation has something to compute."""
    robot = rd.Robot(gravity=(0.0, 0.0, -9.81))
    inertia = np.diag([0.01, 0.02, 0.025])
    robot.add_body("l1", axis=(0, 0, 1), mass=2.0, com=(0.1, 0.0, 0.05), inertia=inertia,
                   limits={"lower": -2.0, "upper": 2.0, "effort": 40.0})
    shift = np.eye(4)
    shift[:3, 3] = (0.3, 0.0, 0.1)
    robot.add_body("l2", parent="l1", joint="prismatic", axis=(1, 0, 0), origin=shift, mass=1.0, com=(0.1, 0, 0),
                   inertia=inertia, limits={"lower": -0.5, "upper": 0.5, "effort": 100.0})
    robot.add_body("l3", parent="l1", axis=(0, 1, 0), origin=shift, mass=0.5, com=(0.0, 0.0, 0.2), inertia=inertia,
                   limits={"lower": -2.5, "upper": 2.5, "effort": 10.0})
    robot.add_frame("tool", "l2", shift)
    robot.set_motors(rotor_inertia=[2e-5, 1e-5, 1e-5], gear_ratio=[50.0, 30.0, 20.0])
    robot.set_friction(viscous=0.1, coulomb=[0.2, 0.3, 0.1], breakaway=[0.3, 0.4, 0.15],
                       stribeck_velocity=0.01, model=["static", "lugre", "static"], sigma0=1e3, sigma1=10.0)
    return robot


def floating_robot() -> rd.Robot:
    """A free-flyer base carrying a revolute and a spherical joint, a tool frame."""
    robot = rd.Robot()
    inertia = np.diag([0.01, 0.02, 0.025])
    robot.add_body("trunk", joint="floating", mass=5.0, com=(0.0, 0.0, 0.1), inertia=inertia)
    shift = np.eye(4)
    shift[:3, 3] = (0.2, 0.0, 0.0)
    robot.add_body("arm", parent="trunk", axis=(0, 1, 0), origin=shift, mass=1.0, com=(0.1, 0, 0), inertia=inertia)
    robot.add_body("wrist", parent="arm", joint="spherical", origin=shift, mass=0.5, com=(0.05, 0, 0), inertia=inertia)
    robot.add_frame("tool", "wrist", shift)
    return robot


ROBOT = fuzz_robot()
N = ROBOT.dof
FLOATING = floating_robot()
NQ, NV = FLOATING.nq, FLOATING.nv
UNIT_QUATERNIONS = [slice(3, 7), slice(8, 12)]  # the free-flyer's and the spherical joint's (x, y, z, w)


def on_the_configuration_space(call_name: str, name: str, values: np.ndarray) -> np.ndarray:
    """The values of a floating robot's configuration argument with identity quaternions (exact
    in every dtype), so that only its other entries are random; other arguments as they are."""
    if not call_name.startswith("floating_") or name not in ("q", "q0", "q1"):
        return values
    values = values.copy()
    for block in UNIT_QUATERNIONS:
        values[..., block] = (0.0, 0.0, 0.0, 1.0)
    return values
ELASTIC = rd.ElasticJointRobot(rd.models.planar_2r(), stiffness=[500.0, 300.0], motor_inertia=[2.0, 0.64],
                               damping=[1.0, 0.5])
CHAIN = four_bar()
NT, NA = CHAIN.tree_dof, CHAIN.dof


# ---- the calls: name -> (function, argument names and sizes) ----
def _frame(call: Callable) -> Callable:
    return lambda *a: call(*a, frame="tool")


CALLS = {
    "inverse_dynamics": (ROBOT.inverse_dynamics, [("q", N), ("qd", N), ("qdd", N)]),
    "mass_matrix": (ROBOT.mass_matrix, [("q", N)]),
    "gravity_torque": (ROBOT.gravity_torque, [("q", N)]),
    "coriolis": (ROBOT.coriolis, [("q", N), ("qd", N)]),
    "nonlinear_effects": (ROBOT.nonlinear_effects, [("q", N), ("qd", N)]),
    "coriolis_matrix": (ROBOT.coriolis_matrix, [("q", N), ("qd", N)]),
    "mass_matrix_derivative": (ROBOT.mass_matrix_derivative, [("q", N), ("qd", N)]),
    "regressor": (lambda *a: ROBOT.regressor(*a, friction=("viscous", "coulomb", "offset"), motors=True),
                  [("q", N), ("qd", N), ("qdd", N)]),
    "regressor_derivatives": (lambda *a: ROBOT.regressor_derivatives(*a, friction="viscous,coulomb", motors=True),
                              [("q", N), ("qd", N), ("qdd", N)]),
    "forward_dynamics": (ROBOT.forward_dynamics, [("q", N), ("qd", N), ("tau", N)]),
    "from_mujoco_state": (ROBOT.from_mujoco_state, [("qpos", N), ("qvel", N)]),
    "to_mujoco_state": (ROBOT.to_mujoco_state, [("q", N), ("qd", N)]),
    "from_mujoco_acceleration": (ROBOT.from_mujoco_acceleration, [("qpos", N), ("qvel", N), ("qacc", N)]),
    "to_mujoco_acceleration": (ROBOT.to_mujoco_acceleration, [("q", N), ("qd", N), ("qdd", N)]),
    "from_mujoco_force": (ROBOT.from_mujoco_force, [("qpos", N), ("qfrc", N)]),
    "to_mujoco_force": (ROBOT.to_mujoco_force, [("q", N), ("tau", N)]),
    "forward_dynamics_cholesky": (lambda *a: ROBOT.forward_dynamics(*a, method="cholesky"),
                                  [("q", N), ("qd", N), ("tau", N)]),
    "inverse_dynamics_fext": (lambda q, qd, qdd, w: ROBOT.inverse_dynamics(q, qd, qdd, f_ext={"tool": w},
                                                                           reference="local"),
                              [("q", N), ("qd", N), ("qdd", N), ("f_ext", 6)]),
    "forward_dynamics_fext": (lambda q, qd, tau, w: ROBOT.forward_dynamics(q, qd, tau, f_ext={"tool": w}),
                              [("q", N), ("qd", N), ("tau", N), ("f_ext", 6)]),
    "forward_dynamics_cholesky_fext": (lambda q, qd, tau, w: ROBOT.forward_dynamics(
        q, qd, tau, method="cholesky", f_ext={"tool": w}, reference="world"),
        [("q", N), ("qd", N), ("tau", N), ("f_ext", 6)]),
    "forward_dynamics_stiction": (ROBOT.forward_dynamics_stiction, [("q", N), ("qd", N), ("tau", N)]),
    "kinetic_energy": (ROBOT.kinetic_energy, [("q", N), ("qd", N)]),
    "potential_energy": (ROBOT.potential_energy, [("q", N)]),
    "jacobian": (_frame(ROBOT.jacobian), [("q", N)]),
    "frame_placement": (_frame(ROBOT.frame_placement), [("q", N)]),
    "jdot_qd": (_frame(ROBOT.jdot_qd), [("q", N), ("qd", N)]),
    "jacobian_derivative": (_frame(ROBOT.jacobian_derivative), [("q", N), ("qd", N)]),
    "center_of_mass": (ROBOT.center_of_mass, [("q", N)]),
    "com_velocity": (ROBOT.com_velocity, [("q", N), ("qd", N)]),
    "com_jacobian": (ROBOT.com_jacobian, [("q", N)]),
    "centroidal_momentum_matrix": (ROBOT.centroidal_momentum_matrix, [("q", N)]),
    "centroidal_momentum": (ROBOT.centroidal_momentum, [("q", N), ("qd", N)]),
    "centroidal_momentum_bias": (ROBOT.centroidal_momentum_bias, [("q", N), ("qd", N)]),
    "task_space": (lambda q, qd: ROBOT.task_space(q, qd, frame="tool", rows="linear", damping=0.1),
                   [("q", N), ("qd", N)]),
    "inverse_dynamics_derivatives": (ROBOT.inverse_dynamics_derivatives, [("q", N), ("qd", N), ("qdd", N)]),
    "forward_dynamics_derivatives": (ROBOT.forward_dynamics_derivatives, [("q", N), ("qd", N), ("tau", N)]),
    "gravity_jacobian": (ROBOT.gravity_jacobian, [("q", N)]),
    "linearize": (ROBOT.linearize, [("q", N), ("qd", N), ("qdd", N)]),
    "linearize_equilibrium": (ROBOT.linearize, [("q", N)]),
    "linearization_terms": (ROBOT.linearization_terms, [("q", N), ("qd", N), ("qdd", N)]),
    "friction_torque": (ROBOT.friction_torque, [("qd", N)]),
    "lugre_state_derivative": (ROBOT.lugre_state_derivative, [("qd", N), ("z", N)]),
    "lugre_friction": (ROBOT.lugre_friction, [("qd", N), ("z", N)]),
    "motor_torque": (ROBOT.motor_torque, [("tau", N)]),
    "joint_torque": (ROBOT.joint_torque, [("tau_m", N)]),
    "motor_side": (lambda q: ROBOT.motor_side(q, search=False).inertia, [("q", N)]),
    "elastic_dynamics": (ELASTIC.dynamics, [("x", 4 * ELASTIC.dof), ("tau", ELASTIC.dof)]),
    "elastic_energy": (ELASTIC.energy, [("x", 4 * ELASTIC.dof)]),
    "elastic_linearize": (ELASTIC.linearize, [("x", 4 * ELASTIC.dof), ("tau", ELASTIC.dof)]),
    "elastic_equilibrium_theta": (lambda theta: ELASTIC.equilibrium(theta=theta), [("theta", ELASTIC.dof)]),
    "elastic_equilibrium_tau": (lambda tau: ELASTIC.equilibrium(tau=tau), [("tau", ELASTIC.dof)]),
    "integrate": (ROBOT.integrate, [("q", N), ("v", N)]),
    "difference": (ROBOT.difference, [("q0", N), ("q1", N)]),
    "normalize": (ROBOT.normalize, [("q", N)]),
    "floating_integrate": (lambda q, v: FLOATING.integrate(q, v, dt=0.5), [("q", NQ), ("v", NV)]),
    "floating_difference": (FLOATING.difference, [("q0", NQ), ("q1", NQ)]),
    "floating_normalize": (FLOATING.normalize, [("q", NQ)]),
    "floating_inverse_dynamics": (FLOATING.inverse_dynamics, [("q", NQ), ("qd", NV), ("qdd", NV)]),
    "floating_mass_matrix": (FLOATING.mass_matrix, [("q", NQ)]),
    "floating_forward_dynamics": (FLOATING.forward_dynamics, [("q", NQ), ("qd", NV), ("tau", NV)]),
    "floating_jacobian": (_frame(FLOATING.jacobian), [("q", NQ)]),
    "floating_jdot_qd": (_frame(FLOATING.jdot_qd), [("q", NQ), ("qd", NV)]),
    "floating_centroidal_momentum": (FLOATING.centroidal_momentum, [("q", NQ), ("qd", NV)]),
    "floating_regressor": (FLOATING.regressor, [("q", NQ), ("qd", NV), ("qdd", NV)]),
    "floating_linearize": (FLOATING.linearize, [("q", NQ), ("qd", NV), ("qdd", NV)]),
    "floating_task_space": (lambda q, qd: FLOATING.task_space(q, qd, frame="tool", damping=0.1),
                            [("q", NQ), ("qd", NV)]),
    "chain_loop_residual": (CHAIN.loop_residual, [("q", NT)]),
    "chain_loop_error": (CHAIN.loop_error, [("x", NT)]),
    "chain_loop_error_of_state": (CHAIN.loop_error, [("x", 2 * NT)]),
    "chain_loop_jacobian": (CHAIN.loop_jacobian, [("q", NT)]),
    "chain_loop_acceleration_bias": (CHAIN.loop_acceleration_bias, [("q", NT), ("qd", NT)]),
    "chain_velocity_map": (CHAIN.velocity_map, [("q", NT)]),
    "chain_constrained_dynamics": (CHAIN.constrained_dynamics, [("q", NT), ("qd", NT), ("tau_act", NA)]),
    "chain_energy": (CHAIN.energy, [("x", 2 * NT)]),
    "chain_solve_positions": (CHAIN.solve_positions, [("q_act", NA)]),
    "chain_state": (CHAIN.state, [("q_act", NA), ("qd_act", NA)]),
    "chain_actuated_state": (CHAIN.actuated_state, [("x", 2 * NT)]),
    "chain_mass_matrix": (CHAIN.mass_matrix, [("q_act", NA)]),
    "chain_forward_dynamics": (CHAIN.forward_dynamics, [("q_act", NA), ("qd_act", NA), ("tau_act", NA)]),
    "chain_inverse_dynamics": (CHAIN.inverse_dynamics, [("q_act", NA), ("qd_act", NA), ("qdd_act", NA)]),
    "chain_gravity_torque": (CHAIN.gravity_torque, [("q_act", NA)]),
    "chain_coriolis": (CHAIN.coriolis, [("q_act", NA), ("qd_act", NA)]),
    "chain_kinetic_energy": (CHAIN.kinetic_energy, [("q_act", NA), ("qd_act", NA)]),
    "chain_potential_energy": (CHAIN.potential_energy, [("q_act", NA)]),
}
SINGLE_ONLY = {"elastic_equilibrium_theta", "elastic_equilibrium_tau"}  # (N,) only: a batch is a shape error

# Robot members that take no array inputs, or are covered by the tests below this table
NOT_FUZZED_HERE = {
    "add_body", "add_frame", "from_urdf", "from_dh", "set_motors", "set_transmission", "set_friction", "nq", "nv",
    "with_rotor_bodies", "coordinate_change", "inertial_parameters", "friction", "name", "dof", "joint_names",
    "body_names", "frame_names", "joint_types", "gravity", "limits", "masses", "total_mass", "end_effector",
    "transmission", "rotor_inertia", "reflected_inertia", "from_mjcf", "to_urdf", "coordinate_map",
    "tree_joint_names", "set_coordinate_map", "model", "from_model",
    "save", "load",  # files: test_save_and_load_write_and_read_models_or_raise_value_error
    "urdf_source",  # a description; robodyn.viz reads it (test_viz_scene)
    "view",  # starts a server: test_viz_viewer checks its q
    "parameter_names", "dynamic_parameters",  # no array inputs: test_regressor checks them
    "set_dynamic_parameters",  # changes the robot: its pi in test_builder_parameters_build_or_raise_value_error
    "nq", "nv", "multi_dof_joints", "neutral",  # descriptions; neutral: test_floating_api
    "random_configuration",  # takes a seed: test_floating_api checks what it draws
    "actuated", "actuated_joints", "nu", "selection_matrix",  # descriptions: test_floating_simulation
    "set_actuated",  # names or indices, not arrays: test_actuation_of_a_floating_base
}


# ElasticJointRobot and ClosedChainRobot members without array inputs (descriptions, copies)
NOT_FUZZED_ELASTIC = {"dof", "stiffness", "damping", "motor_inertia", "elastic_joints"}
NOT_FUZZED_CHAIN = {"name", "dof", "tree_dof", "constraints", "actuated", "passive", "joint_names", "limits", "loops",
                    "baumgarte", "q_guess", "chain"}


def public_members(cls: type) -> set:
    return {name for name in dir(cls) if not name.startswith("_")}


def test_every_public_method_is_fuzzed():
    """A method added to Robot, ElasticJointRobot or ClosedChainRobot lands in CALLS (or, with a
    reason, in the NOT_FUZZED sets)."""
    fuzzed = {name.removesuffix("_cholesky").removesuffix("_equilibrium") for name in CALLS}
    assert public_members(rd.Robot) - fuzzed - NOT_FUZZED_HERE == set()
    elastic = {name.removeprefix("elastic_").removesuffix("_theta").removesuffix("_tau") for name in CALLS
               if name.startswith("elastic_")}
    assert public_members(rd.ElasticJointRobot) - elastic - NOT_FUZZED_ELASTIC == set()
    chain = {name.removeprefix("chain_").removesuffix("_of_state") for name in CALLS if name.startswith("chain_")}
    assert public_members(rd.ClosedChainRobot) - chain - NOT_FUZZED_CHAIN == set()


# ---- inputs ----
VALID_DTYPES = [np.float64, np.float32, np.int64, np.int32, np.bool_, object]
LAYOUTS = ["c", "fortran", "strided", "reversed", "list"]
DEFECTS = ["nan", "inf", "-inf", "complex", "wider", "narrower", "0-d", "3-d", "strings", "none", "rows"]


def render(values: np.ndarray, dtype: Any, layout: str) -> Any:
    """`values` as an input of that dtype and memory layout (the values are exact in the dtype)."""
    x = values.astype(dtype)
    if layout == "fortran":
        return np.asfortranarray(x)
    if layout == "strided":
        wide = np.repeat(x, 2, axis=-1)
        return wide[..., ::2]
    if layout == "reversed":
        return np.ascontiguousarray(x[..., ::-1])[..., ::-1]
    if layout == "list":
        return x.tolist()
    return np.ascontiguousarray(x)


def exact_values(rng: np.random.Generator, shape: tuple, dtype: Any) -> np.ndarray:
    """Values representable in `dtype`: halves in [-2, 2] (exact in float32), 0/1 for bool."""
    if dtype is np.bool_:
        return rng.integers(0, 2, shape).astype(float)
    if dtype in (np.int64, np.int32):
        return rng.integers(-2, 3, shape).astype(float)
    return rng.integers(-4, 5, shape) / 2.0


def spoil(x: np.ndarray, defect: str, rng: np.random.Generator) -> Any:
    """A copy of the float64 input with one defect."""
    x = np.array(x, dtype=float)
    if defect in ("nan", "inf", "-inf"):
        x.flat[rng.integers(x.size)] = float(defect)
        return x
    if defect == "complex":
        return x + 1j
    if defect == "wider":
        return np.concatenate([x, np.zeros(x.shape[:-1] + (1,))], axis=-1)
    if defect == "narrower":
        return x[..., :-1]
    if defect == "0-d":
        return np.float64(0.5)
    if defect == "3-d":
        return x.reshape((1,) * (3 - x.ndim) + x.shape)
    if defect == "strings":
        return np.array(["a"] * x.size, dtype=object).reshape(x.shape) if x.size else "q"
    if defect == "none":
        y = x.astype(object)
        if y.size:
            y.flat[0] = None
        else:
            y = [None] * x.shape[-1]
        return y
    if defect == "rows":  # a batch of another length than the first argument's
        return np.zeros((x.shape[0] + 1, x.shape[-1]) if x.ndim == 2 else (2, x.shape[-1]))
    raise AssertionError(defect)


def outcome(call: Callable, args: list) -> tuple:
    """("ok", result) or ("error", exception); ComplexWarning counts as an error (a silent cast)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", getattr(np, "exceptions", np).ComplexWarning)
        try:
            return "ok", call(*args)
        except Exception as error:  # noqa: BLE001 - the test classifies it
            return "error", error


def same(a: Any, b: Any) -> bool:
    """Bit-identical results (arrays, floats, tuples and NamedTuples or dataclasses of them)."""
    if hasattr(a, "__dataclass_fields__"):
        return all(same(getattr(a, k), getattr(b, k)) for k in a.__dataclass_fields__)
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    a, b = np.asarray(a), np.asarray(b)
    numeric = a.dtype.kind in "fc"
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=numeric)


MESSAGE = {"nan": "must be finite", "inf": "must be finite", "-inf": "must be finite", "complex": "complex",
           "wider": "shape", "narrower": "shape", "0-d": "shape", "3-d": "shape", "none": "finite",
           "rows": "shape", "strings": ""}


def check_refused(error: Exception, name: str, defect: str, names: list, dispatch: bool) -> None:
    """The error names the argument `name` with `defect`. `dispatch`: the defect changed whether
    the call is a single sample or a batch (a 0-d or 3-d first argument beside batches), so every
    other argument has a wrong shape too and the message may name any of them."""
    if defect in ("strings",) and isinstance(error, TypeError):
        assert name in str(error), str(error)  # the signature printed names the argument
        return
    assert isinstance(error, ValueError), f"{name} with {defect}: {type(error).__name__}: {error}"
    message = str(error)
    assert MESSAGE[defect] in message, (name, defect, message)
    if defect not in ("complex", "strings"):
        named = names if dispatch else [name]
        assert any(re.search(rf"\b{re.escape(n)}\b", message) for n in named), (name, defect, message)


@pytest.mark.parametrize("call_name", sorted(CALLS))
@given(data=st.data())
@fuzz(50)
def test_valid_inputs_of_any_layout_and_dtype_equal_float64(call_name, data):
    call, params = CALLS[call_name]
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    T = data.draw(st.sampled_from([None, None, 0, 1, 4]))
    args, canonical = [], []
    for name, size in params:
        dtype = data.draw(st.sampled_from(VALID_DTYPES))
        layout = data.draw(st.sampled_from(LAYOUTS[:-1] if T == 0 else LAYOUTS))  # [] has lost its width
        values = on_the_configuration_space(call_name, name, exact_values(rng, (size,) if T is None else (T, size),
                                                                          dtype))
        args.append(render(values, dtype, layout))
        canonical.append(np.ascontiguousarray(values))
    got, expected = outcome(call, args), outcome(call, canonical)
    assert got[0] == expected[0], (got, expected)
    if got[0] == "ok":
        assert same(got[1], expected[1])
    else:  # the same refusal either way, a ValueError (e.g. a singular task Jacobian)
        assert isinstance(got[1], ValueError) and str(got[1]) == str(expected[1])


@pytest.mark.parametrize("call_name", sorted(CALLS))
@given(data=st.data())
@fuzz(50)
def test_a_defective_input_raises_value_error_naming_it(call_name, data):
    call, params = CALLS[call_name]
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    T = None if call_name in SINGLE_ONLY else data.draw(st.sampled_from([None, 0, 3]))
    args = [on_the_configuration_space(call_name, name, exact_values(rng, (size,) if T is None else (T, size),
                                                                     np.float64)) for name, size in params]
    k = data.draw(st.integers(0, len(params) - 1))
    defect = data.draw(st.sampled_from([d for d in DEFECTS if not (d == "rows" and k == 0)]))
    if (defect == "rows" and T is None) or (defect in ("nan", "inf", "-inf", "none") and T == 0):
        defect = "wider"  # no batch to mismatch, no entry to spoil
    args[k] = spoil(args[k], defect, rng)
    kind, result = outcome(call, args)
    assert kind == "error", f"{call_name}: {params[k][0]} with {defect} was accepted: {result!r}"
    dispatch = k == 0 and T is not None and defect in ("0-d", "3-d") and len(params) > 1
    check_refused(result, params[k][0], defect, [p for p, _ in params], dispatch)


# ---- per-joint parameters of the builders ----
PER_JOINT = {
    "set_motors.rotor_inertia": lambda r, v: r.set_motors(rotor_inertia=v, gear_ratio=10.0),
    "set_motors.gear_ratio": lambda r, v: r.set_motors(rotor_inertia=1e-4, gear_ratio=v),
    "set_friction.viscous": lambda r, v: r.set_friction(viscous=v),
    "set_friction.coulomb": lambda r, v: r.set_friction(coulomb=v),
    "set_transmission.Gamma": lambda r, v: r.set_transmission(v, rotor_inertia=1e-4),
    "with_rotor_bodies.rotor_inertia": lambda r, v: r.with_rotor_bodies(v, gear_ratio=10.0),
    "gravity": lambda r, v: setattr(r, "gravity", v),
    "set_dynamic_parameters.pi": lambda r, v: r.set_dynamic_parameters(v),
    "set_coordinate_map.T": lambda r, v: r.set_coordinate_map(v),
    "set_coordinate_map.q0": lambda r, v: r.set_coordinate_map(np.eye(N), v),
    "ElasticJointRobot.stiffness": lambda r, v: rd.ElasticJointRobot(r, stiffness=v, motor_inertia=1.0),
    "ElasticJointRobot.motor_inertia": lambda r, v: rd.ElasticJointRobot(r, stiffness=100.0, motor_inertia=v),
    "ElasticJointRobot.damping": lambda r, v: rd.ElasticJointRobot(r, stiffness=100.0, motor_inertia=1.0, damping=v),
}
PER_JOINT_SHAPE = {"set_transmission.Gamma": (N, N), "set_coordinate_map.T": (N, N), "gravity": (3,)}


@pytest.mark.parametrize("target", sorted(PER_JOINT))
@given(value=st.one_of(
    st.sampled_from([np.nan, np.inf, -np.inf, -1.0, 0.0, 1e308, -0.0, 1j, "a", None, [], [[1.0]]]),
    st.lists(st.sampled_from([1.0, 0.5, 0.0, -1.0, np.nan, np.inf, 2.0]), min_size=0, max_size=5)))
@fuzz(25)
def test_builder_parameters_build_or_raise_value_error(target, value):
    robot = fuzz_robot()
    shape = PER_JOINT_SHAPE.get(target, (N,))
    if shape == (N, N) and isinstance(value, list) and len(value) == N:
        value = np.diag(value)
    kind, result = outcome(lambda: PER_JOINT[target](robot, value), [])
    if kind == "error":
        assert isinstance(result, (ValueError, TypeError)), f"{type(result).__name__}: {result}"
        if isinstance(result, TypeError):
            assert value is None or isinstance(value, str), result  # not a number at all
        return
    if value is None:
        return  # the default (damping) or refused above
    # accepted: finite real numbers of a sensible shape, and the robot still evaluates
    v = np.asarray(value)
    assert v.dtype != object and not np.iscomplexobj(v) and np.all(np.isfinite(v.astype(float))), value
    if isinstance(result, (rd.Robot, rd.ElasticJointRobot)):
        robot = result if isinstance(result, rd.Robot) else result.model
    q = np.full(robot.dof, 0.2)
    tau = robot.inverse_dynamics(q, q, q)
    if np.abs(v.astype(float)).max(initial=0.0) <= 1e150:  # beyond, results may overflow (not checked)
        assert np.all(np.isfinite(tau))


# ---- rd.simulate ----
SIM_KEYS = {
    "t_final": st.sampled_from([1.0, 0.0, -1.0, np.nan, np.inf, 1e-300, "1", None]),
    "dt": st.sampled_from([0.01, None, 0.0, -0.01, np.nan, np.inf, 1e-300, 2.0]),
    "method": st.sampled_from(["rk4", "rk45", "euler", "", None]),
    "rtol": st.sampled_from([1e-6, 0.0, -1.0, np.nan, np.inf]),
    "atol": st.sampled_from([1e-9, 0.0, -1.0, np.nan]),
    "max_steps": st.sampled_from([1_000_000, 10, 0, -5, 10**30, 2.5]),
    "max_step": st.sampled_from([None, 0.1, 0.0, -1.0, np.nan]),
    "t_eval": st.sampled_from([None, [0.0, 0.5, 1.0], [], [0.5, 0.2], [0.0, np.nan], [-1.0, 0.5], [0.0, 5.0],
                               [[0.0, 1.0]]]),
    "form": st.sampled_from(["velocity", "momentum", "energy"]),
    "saturate": st.booleans(),
}


def x0_strategy(nx: int):
    return st.sampled_from(["ok", "nan", "wider", "narrower", "complex", "0-d", "int", "fortran", "list"])


@given(data=st.data())
@fuzz(200)
def test_simulate_returns_a_result_or_raises_value_error(data):
    system = data.draw(st.sampled_from([ROBOT, ELASTIC, rd.models.planar_2r()]))
    nx = 4 * system.dof if isinstance(system, rd.ElasticJointRobot) else 2 * system.dof
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    x0 = exact_values(rng, (nx,), np.float64) / 4
    variant = data.draw(x0_strategy(nx))
    if variant in DEFECTS:
        x0 = spoil(x0, variant, rng)
    elif variant == "int":
        x0 = np.zeros(nx, dtype=int)
    elif variant == "list":
        x0 = x0.tolist()
    kwargs = {key: data.draw(strategy) for key, strategy in SIM_KEYS.items() if data.draw(st.booleans())}
    kwargs.setdefault("t_final", 0.2)
    if kwargs.get("method", "rk4") == "rk4":
        kwargs.setdefault("dt", 0.01)
    control = data.draw(st.sampled_from([None, "pd", "samples", "bad samples", "callable", "raising", "nan",
                                         "wrong size", "not callable"]))
    n = system.dof
    controls = {
        None: None,
        "pd": rd.control.PD(Kp=np.full(n, 10.0), Kd=np.full(n, 1.0), q_ref=np.zeros(n)),
        "samples": np.zeros((5, n)),
        "bad samples": np.full((5, n + 1), 1.0),
        "callable": lambda t, x: np.zeros(n),
        "raising": lambda t, x: 1 / 0,
        "nan": lambda t, x: np.full(n, np.nan),
        "wrong size": lambda t, x: np.zeros(n + 2),
        "not callable": 42,
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # rk45 running out of steps warns
        try:
            result = rd.simulate(system, x0, control=controls[control], **kwargs)
        except (ValueError, ZeroDivisionError, TypeError) as error:
            if isinstance(error, ZeroDivisionError):
                assert control == "raising"  # the controller's own exception comes through
            elif isinstance(error, TypeError):
                # not a number at all: a str or None where a float is expected
                assert any(isinstance(v, str) or v is None for v in kwargs.values()), error
            return
    assert result.x.ndim == 2 and result.x.shape[0] == result.t.shape[0] == result.u.shape[0]
    assert np.all(np.isfinite(result.x)) and np.all(np.isfinite(result.u))


def test_a_tiny_rk4_step_is_refused_instead_of_running_for_ever():
    with pytest.raises(ValueError, match=r"max_steps"):
        rd.simulate(rd.models.planar_2r(), np.zeros(4), t_final=1.0, dt=1e-300)


# ---- the corpus ----
def corpus_cases() -> list:
    return json.loads(CORPUS.read_text())


def decode(value: Any) -> Any:
    """JSON values as they are (lists, numbers, NaN), or {"complex": [...]} (+ 1j), or
    {"values": [...], "dtype": "float64", "shape": [...], "order": "C" | "F"}."""
    if isinstance(value, dict):
        if "complex" in value:
            return np.array(value["complex"], dtype=float) + 1j
        x = np.array(value["values"], dtype=value.get("dtype", "float64"))
        x = x.reshape(value.get("shape", x.shape))
        return np.asfortranarray(x) if value.get("order") == "F" else x
    return value


@pytest.mark.parametrize("case", corpus_cases(), ids=lambda c: c["id"])
def test_corpus(case):
    """Each case: a call of CALLS, its arguments (decode) and "ok" (then the result equals that of
    the same values as float64) or a regex the ValueError's message matches."""
    call, _ = CALLS[case["call"]]
    args = [decode(a) for a in case["args"]]
    kind, result = outcome(call, args)
    if case["expect"] == "ok":
        assert kind == "ok", result
        assert same(result, call(*[np.array(np.asarray(a), dtype=float) for a in args]))
    else:
        assert kind == "error" and isinstance(result, ValueError), result
        assert re.search(case["expect"], str(result)), (case["expect"], str(result))


# ---- trajectories and time scaling ----
TRAJECTORY = rd.trajectory.quintic([0.0, 0.5], [1.0, -0.5], 2.0)
PIECEWISE = {"t": np.array([0.0, 0.5, 1.0]), "q": np.zeros((3, 2)), "qd": np.ones((3, 2)),
             "qdd_start": np.zeros((2, 2)), "qdd_end": np.ones((2, 2))}
FUNCTIONS = {
    "cubic": (lambda q0, q1: rd.trajectory.cubic(q0, q1, 1.0), {"q0": np.zeros(2), "q1": np.ones(2)}),
    "quintic": (lambda q0, q1: rd.trajectory.quintic(q0, q1, 1.0), {"q0": np.zeros(2), "q1": np.ones(2)}),
    "trapezoidal": (lambda q0, q1, v_max, a_max: rd.trajectory.trapezoidal(q0, q1, v_max, a_max),
                    {"q0": np.zeros(2), "q1": np.ones(2), "v_max": np.ones(2), "a_max": np.ones(2)}),
    "piecewise_cubic": (rd.trajectory.piecewise_cubic, PIECEWISE),
    "sample": (TRAJECTORY.sample, {"t": np.linspace(0.0, 2.0, 5)}),
    "scaled_torque": (lambda tau, g: rd.time_scaling.scaled_torque(tau, g, 2.0),
                      {"tau": np.ones((4, 2)), "g": np.zeros((4, 2))}),
    "minimum_factor": (rd.time_scaling.minimum_factor, {"tau": np.ones((4, 2)), "g": np.zeros((4, 2)),
                                                        "tau_max": np.full(2, 3.0)}),
    "active_constraint": (rd.time_scaling.active_constraint, {"tau": np.ones((4, 2)), "g": np.zeros((4, 2)),
                                                              "tau_max": np.full(2, 3.0)}),
}


@pytest.mark.parametrize("function", sorted(FUNCTIONS))
@given(data=st.data())
@fuzz(20)
def test_trajectory_and_time_scaling_inputs(function, data):
    """Valid inputs in any layout give the float64 result; complex, NaN and mis-shaped ones a
    ValueError naming the argument (strings: that or the TypeError of float())."""
    call, arguments = FUNCTIONS[function]
    names = list(arguments)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    args = [render(v, data.draw(st.sampled_from([np.float64, np.float32, object])),
                   data.draw(st.sampled_from(LAYOUTS))) for v in arguments.values()]
    expected = call(*arguments.values())
    assert same(call(*args), expected) if not isinstance(expected, rd.trajectory.Trajectory) else True
    k = data.draw(st.integers(0, len(names) - 1))
    # the arguments that set the sizes (the first; q of piecewise_cubic): widening them is a defect of the others
    sets_sizes = k == 0 or (function == "piecewise_cubic" and names[k] == "q")
    defect = data.draw(st.sampled_from(["nan", "inf", "complex", "3-d", "strings"] + ([] if sets_sizes else ["wider"])))
    if defect == "inf" and names[k] == "tau_max":
        defect = "nan"  # an infinite torque limit is no limit, a valid input
    spoiled = list(arguments.values())
    spoiled[k] = spoil(spoiled[k], defect, rng)
    kind, error = outcome(call, spoiled)
    assert kind == "error", f"{function}: {names[k]} with {defect} accepted"
    if defect == "strings" and isinstance(error, TypeError):
        return
    assert isinstance(error, ValueError), f"{type(error).__name__}: {error}"
    assert re.search(rf"\b{re.escape(names[k])}\b", str(error)) or defect == "complex", (names[k], str(error))


# ---- controllers ----
TIMES = np.array([0.0, 0.5, 1.0])
CONTROLLERS = {  # name -> (builder of the controller from its arguments, valid arguments, system)
    "PD": (rd.control.PD, {"Kp": np.full(2, 10.0), "Kd": np.ones(2), "q_ref": np.zeros(2)}, "rigid"),
    "PDGravity": (rd.control.PDGravity, {"Kp": np.full((2, 2), 1.0) + 9 * np.eye(2), "Kd": np.ones(2),
                                         "q_ref": np.zeros(2)}, "rigid"),
    "ComputedTorque": (rd.control.ComputedTorque, {"Kp": np.full(2, 10.0), "Kd": np.ones(2), "t": TIMES,
                                                   "q": np.zeros((3, 2)), "qd": np.zeros((3, 2)),
                                                   "qdd": np.zeros((3, 2))}, "rigid"),
    "ElasticPD": (rd.control.ElasticPD, {"Kp": np.full(2, 10.0), "Kd": np.ones(2), "q_ref": np.zeros(2)}, "elastic"),
    "OpenLoop": (rd.control.OpenLoop, {"tau": np.ones((4, 2))}, "rigid"),
    "StateFeedback": (rd.control.StateFeedback, {"K": np.hstack([10 * np.eye(2), np.eye(2)]), "x_ref": np.zeros(4)},
                      "rigid"),
}
SYSTEMS = {"rigid": (rd.models.planar_2r(), np.zeros(4)), "elastic": (ELASTIC, np.zeros(8))}


@pytest.mark.parametrize("controller", sorted(CONTROLLERS))
@given(data=st.data())
@fuzz(15)
def test_controller_parameters_simulate_or_raise_value_error(controller, data):
    build, arguments, kind = CONTROLLERS[controller]
    system, x0 = SYSTEMS[kind]
    run = lambda args: rd.simulate(system, x0, t_final=0.02, dt=0.01, control=build(**args)).x
    expected = run(arguments)
    layouts = {name: render(v, np.float64, data.draw(st.sampled_from(LAYOUTS))) for name, v in arguments.items()}
    assert same(run(layouts), expected)
    name = data.draw(st.sampled_from(sorted(arguments)))
    defect = data.draw(st.sampled_from(["nan", "complex", "3-d", "strings"] + ([] if name == "t" else ["wider"])))
    rng = np.random.default_rng(0)
    kind_, error = outcome(run, [{**arguments, name: spoil(arguments[name], defect, rng)}])
    assert kind_ == "error", f"{controller}: {name} with {defect} accepted"
    if defect == "strings" and isinstance(error, TypeError):
        return
    assert isinstance(error, ValueError), f"{type(error).__name__}: {error}"
    assert re.search(rf"\b{re.escape(name)}\b", str(error)) or defect == "complex", (name, defect, str(error))


# ---- models as bytes and files ----
MODELS = {  # every record of the format: frames, motors, static and LuGre friction, a coordinate map
    "fuzz robot": ROBOT,
    "elastic": ELASTIC.model,
    "parallelogram": rd.models.get("parallelogram"),
    "rotor bodies": rd.models.puma560().with_rotor_bodies(rotor_inertia=1e-4, gear_ratio=50.0, rotor_mass=0.3),
}
MODEL_BYTES = {name: _core.serialize_model(robot._model) for name, robot in MODELS.items()}
HEADER = MODEL_BYTES["fuzz robot"][:12]  # the magic and the version


def loads_as_itself_or_refuses(data: bytes) -> str:
    """"ok" when the bytes load as a model whose bytes they are, "refused" on a ValueError."""
    try:
        model = _core.deserialize_model(data)
    except ValueError as error:
        assert str(error).startswith("serialized model: "), str(error)
        return "refused"
    assert _core.serialize_model(model) == data
    return "ok"


@given(data=st.one_of(st.binary(max_size=300), st.binary(max_size=600).map(lambda tail: HEADER + tail)))
@fuzz(300)
def test_random_bytes_deserialize_or_raise_value_error(data):
    loads_as_itself_or_refuses(data)


@given(name=st.sampled_from(sorted(MODEL_BYTES)), data=st.data())
@fuzz(300)
def test_flipped_and_cut_model_bytes_deserialize_or_raise_value_error(name, data):
    original = bytearray(MODEL_BYTES[name])
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, len(original) - 1))
        original[at] ^= data.draw(st.integers(1, 255))
    if data.draw(st.booleans()):
        original = original[:data.draw(st.integers(0, len(original) - 1))]
    loads_as_itself_or_refuses(bytes(original))


def test_unchanged_model_bytes_load_as_themselves():
    assert all(loads_as_itself_or_refuses(data) == "ok" for data in MODEL_BYTES.values())


def flipped(data: bytes, at: int) -> bytes:
    """`data` with every bit of byte `at` flipped."""
    return data[:at] + bytes([data[at] ^ 0xFF]) + data[at + 1:]


FILE_CASES = ["model", "model as str path", "missing file", "missing directory", "directory", "urdf text",
              "empty file", "random bytes", "flipped model", "cut model", "not a path"]


@given(case=st.sampled_from(FILE_CASES), name=st.sampled_from(sorted(MODELS)), data=st.data())
@fuzz(150)
def test_save_and_load_write_and_read_models_or_raise_value_error(case, name, data):
    """Robot.save then Robot.load gives the same model; a path that cannot be written or read,
    and a file that holds no model, raise ValueError naming the path (TypeError: not a path)."""
    robot = MODELS[name]
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        path = folder / "robot.robodyn"
        if case in ("model", "model as str path"):
            target = str(path) if case == "model as str path" else path
            robot.save(target)
            loaded = rd.Robot.load(target)
            assert type(loaded) is rd.Robot
            assert _core.serialize_model(loaded._model) == MODEL_BYTES[name]
            assert loaded.joint_names == robot.joint_names and loaded.frame_names == robot.frame_names
            return
        if case == "not a path":
            bad = data.draw(st.sampled_from([None, 3, 2.5, ["robot.robodyn"]]))
            for call in (lambda: robot.save(bad), lambda: rd.Robot.load(bad)):
                with pytest.raises(TypeError):
                    call()
            return
        if case in ("missing directory", "directory"):
            target = folder / "no" / "such" if case == "missing directory" else folder
            with pytest.raises(ValueError, match=f"cannot write model file '{re.escape(str(target))}': "):
                robot.save(target)
            reason = "no such file" if case == "missing directory" else "not a regular file"
            with pytest.raises(ValueError, match=f"cannot read model file '{re.escape(str(target))}': {reason}"):
                rd.Robot.load(target)
            return
        if case == "missing file":
            with pytest.raises(ValueError, match=f"cannot read model file '{re.escape(str(path))}': no such file"):
                rd.Robot.load(path)
            return
        contents = {
            "urdf text": lambda: b'<?xml version="1.0"?>\n<robot name="arm"><link name="base"/></robot>\n',
            "empty file": lambda: b"",
            "random bytes": lambda: data.draw(st.binary(max_size=200)),
            "flipped model": lambda: flipped(MODEL_BYTES[name], data.draw(st.integers(0, len(HEADER) - 1))),
            "cut model": lambda: MODEL_BYTES[name][:data.draw(st.integers(0, len(MODEL_BYTES[name]) - 1))],
        }[case]()
        path.write_bytes(contents)
        with pytest.raises(ValueError, match=f"^model file '{re.escape(str(path))}': serialized model: "):
            rd.Robot.load(path)
