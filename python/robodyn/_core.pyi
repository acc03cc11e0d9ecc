"""
robodyn C++ core: Model, Data and the dynamics algorithms.

Functions taking a Data evaluate one sample in that workspace; the *_batch functions
evaluate a (T, N) batch row by row in one C++ loop with the GIL released.
"""
from __future__ import annotations
import collections.abc
import enum
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BodyInertia', 'ClosedChain', 'ClosedChainData', 'ClosedChainOptions', 'ComputedTorque', 'Controller', 'DHConvention', 'DHRow', 'Data', 'ElasticData', 'ElasticJoints', 'ElasticPD', 'FrictionKind', 'JointConfiguration', 'JointFriction', 'JointLimits', 'JointType', 'LoopConstraint', 'Model', 'OpenLoop', 'PD', 'PDGravity', 'Reference', 'RegressorColumns', 'RotorCoordinates', 'aba', 'aba_batch', 'aba_fext', 'aba_fext_batch', 'assemble', 'assemble_batch', 'base_coordinates', 'center_of_mass', 'center_of_mass_batch', 'centroidal_momentum', 'centroidal_momentum_batch', 'centroidal_momentum_bias', 'centroidal_momentum_bias_batch', 'centroidal_momentum_matrix', 'centroidal_momentum_matrix_batch', 'closed_chain_dynamics', 'closed_chain_dynamics_batch', 'closed_chain_forward_dynamics', 'closed_chain_forward_dynamics_batch', 'closed_chain_inverse_dynamics', 'closed_chain_inverse_dynamics_batch', 'closed_chain_mass_matrix', 'closed_chain_mass_matrix_batch', 'com_jacobian', 'com_jacobian_batch', 'com_velocity', 'com_velocity_batch', 'coriolis', 'coriolis_batch', 'coriolis_derivatives', 'coriolis_derivatives_batch', 'coriolis_matrix', 'coriolis_matrix_batch', 'coriolis_matrix_times', 'coriolis_matrix_times_batch', 'crba', 'crba_batch', 'deserialize_model', 'dexp_inverse', 'dh_build', 'difference', 'dynamic_parameters', 'elastic_dynamics', 'elastic_dynamics_batch', 'elastic_energy', 'elastic_energy_batch', 'forward_dynamics', 'forward_dynamics_batch', 'forward_dynamics_derivatives', 'forward_dynamics_derivatives_batch', 'forward_dynamics_fext', 'forward_dynamics_fext_batch', 'forward_dynamics_stiction', 'forward_dynamics_stiction_batch', 'frame_placement', 'frame_placement_batch', 'friction_torque', 'friction_torque_batch', 'get_num_threads', 'gravity_jacobian', 'gravity_jacobian_batch', 'gravity_torque', 'gravity_torque_batch', 'inertial_parameters', 'integrate', 'jacobian', 'jacobian_batch', 'jacobian_derivative', 'jacobian_derivative_batch', 'jdot_qd', 'jdot_qd_batch', 'kinetic_energy', 'kinetic_energy_batch', 'linearize', 'linearize_batch', 'load_model', 'loop_acceleration_bias', 'loop_acceleration_bias_batch', 'loop_jacobian', 'loop_jacobian_batch', 'loop_residual', 'loop_residual_batch', 'lugre_friction', 'lugre_friction_batch', 'lugre_state_derivative', 'lugre_state_derivative_batch', 'mass_matrix_derivative', 'mass_matrix_derivative_batch', 'motor_count', 'neutral', 'nonlinear_effects', 'nonlinear_effects_batch', 'normalize', 'parameter_count', 'parameter_names', 'potential_energy', 'potential_energy_batch', 'reduced_elastic_model', 'regressor', 'regressor_batch', 'regressor_derivatives', 'regressor_derivatives_batch', 'rnea', 'rnea_batch', 'rnea_derivatives', 'rnea_derivatives_batch', 'rnea_fext', 'rnea_fext_batch', 'save_model', 'serialize_model', 'set_batch_threads', 'set_dynamic_parameters', 'set_num_threads', 'simulate_closed_chain', 'simulate_elastic', 'simulate_momentum', 'simulate_rigid', 'solve_positions', 'solve_positions_batch', 'tree_model', 'urdf_load', 'urdf_load_string', 'urdf_to_string', 'velocity_map', 'velocity_map_batch', 'with_rotor_bodies']
class JointType(enum.Enum):
    """
    Joint type: Revolute, Prismatic, or the multi-dof FreeFlyer, Spherical and Planar.
    """
    FreeFlyer: typing.ClassVar[JointType]
    Planar: typing.ClassVar[JointType]
    Prismatic: typing.ClassVar[JointType]
    Revolute: typing.ClassVar[JointType]
    Spherical: typing.ClassVar[JointType]
    @classmethod
    def __new__(cls, value):
        ...
class JointConfiguration(enum.Enum):
    """
    How a body's placement follows q: its own coordinate (Scalar), a multi-dof joint's configuration (FreeFlyer, Spherical, Planar: its first sub-body), or fixed to that (Rigid: the later sub-bodies).
    """
    FreeFlyer: typing.ClassVar[JointConfiguration]
    Planar: typing.ClassVar[JointConfiguration]
    Rigid: typing.ClassVar[JointConfiguration]
    Scalar: typing.ClassVar[JointConfiguration]
    Spherical: typing.ClassVar[JointConfiguration]
    @classmethod
    def __new__(cls, value):
        ...
class Reference(enum.Enum):
    """
    Where a frame's twist or wrench is taken: LocalWorldAligned (the frame's origin, base axes), Local (the frame's origin and axes), World (the base origin, base axes).
    """
    Local: typing.ClassVar[Reference]
    LocalWorldAligned: typing.ClassVar[Reference]
    World: typing.ClassVar[Reference]
    @classmethod
    def __new__(cls, value):
        ...
class JointLimits:
    """
    Position, velocity and effort limits of one joint (inf: unknown).
    """
    def __init__(self, lower: typing.SupportsFloat | typing.SupportsIndex, upper: typing.SupportsFloat | typing.SupportsIndex, velocity: typing.SupportsFloat | typing.SupportsIndex, effort: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def effort(self) -> float:
        ...
    @property
    def lower(self) -> float:
        ...
    @property
    def upper(self) -> float:
        ...
    @property
    def velocity(self) -> float:
        ...
class BodyInertia:
    """
    Inertial parameters in the body frame: mass, centre of mass com (3,), inertia (3, 3) about the centre of mass.
    """
    def __init__(self, mass: typing.SupportsFloat | typing.SupportsIndex, com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def com(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def mass(self) -> float:
        ...
class FrictionKind(enum.Enum):
    """
    Friction model of a joint: Static (no internal state) or LuGre.
    """
    LuGre: typing.ClassVar[FrictionKind]
    Static: typing.ClassVar[FrictionKind]
    @classmethod
    def __new__(cls, value):
        ...
class JointFriction:
    """
    Friction of one joint (docs/math.md section 2); the levels are magnitudes >= 0.
    Static: F_V v + (F_C + (F_S - F_C) exp(-|v / v_s|^delta)) s(v), F_C = coulomb_pos for
    v > 0 and coulomb_neg for v < 0, s = sgn or tanh(v / smoothing); no Stribeck term while
    breakaway is 0. LuGre: dz/dt = v - sigma0 |v| z / g(v), tau_f = sigma0 z + sigma1 dz/dt +
    viscous v, g(v) = F_C + (F_S - F_C) exp(-(v / v_s)^2).
    """
    def __init__(self, kind: FrictionKind = ..., viscous: typing.SupportsFloat | typing.SupportsIndex = 0.0, coulomb_pos: typing.SupportsFloat | typing.SupportsIndex = 0.0, coulomb_neg: typing.SupportsFloat | typing.SupportsIndex = 0.0, breakaway: typing.SupportsFloat | typing.SupportsIndex = 0.0, stribeck_velocity: typing.SupportsFloat | typing.SupportsIndex = 0.0, stribeck_exponent: typing.SupportsFloat | typing.SupportsIndex = 2.0, smoothing: typing.SupportsFloat | typing.SupportsIndex = 0.0, sigma0: typing.SupportsFloat | typing.SupportsIndex = 0.0, sigma1: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def breakaway(self) -> float:
        ...
    @property
    def coulomb_neg(self) -> float:
        ...
    @property
    def coulomb_pos(self) -> float:
        ...
    @property
    def kind(self) -> FrictionKind:
        ...
    @property
    def sigma0(self) -> float:
        ...
    @property
    def sigma1(self) -> float:
        ...
    @property
    def smoothing(self) -> float:
        ...
    @property
    def stribeck_exponent(self) -> float:
        ...
    @property
    def stribeck_velocity(self) -> float:
        ...
    @property
    def viscous(self) -> float:
        ...
class Model:
    """
    Kinematic tree of bodies, each moved by one revolute or prismatic joint.
    Placements are 4x4 homogeneous transforms; frames are named; the N coordinates q map to the tree joints (coordinate map), motors and friction act on q.
    """
    def __getstate__(self) -> bytes:
        ...
    def __init__(self, base: str = 'base') -> None:
        """
        An empty tree whose fixed base frame is `base`.
        """
    def __setstate__(self, arg0: typing.Any) -> None:
        ...
    def add_body(self, name: str, parent: str, joint_name: str, type: JointType, axis: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], inertia: BodyInertia, limits: JointLimits, body_origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> int:
        """
        Adds a body moved by joint `joint_name` about `axis` (joint frame); `origin` places the joint frame in frame `parent`, `body_origin` the body frame in the moving joint frame. Returns the body index.
        """
    def add_fixed_body(self, name: str, parent: str, origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], inertia: BodyInertia) -> int:
        """
        Adds a link welded to frame `parent` (merged into the body carrying it). Returns the frame index.
        """
    def add_frame(self, name: str, parent: str, origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> int:
        """
        Adds a massless named frame. Returns the frame index.
        """
    def frame_id(self, name: str) -> int:
        """
        Index of frame `name` (ValueError if unknown).
        """
    def set_coordinate_map(self, T: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], names: collections.abc.Sequence[str], limits: collections.abc.Sequence[JointLimits]) -> None:
        """
        q_tree = T q + q0: T (tree_dof, N) of full column rank; `names` and `limits` describe the N coordinates. Clears motors and friction.
        """
    def set_friction(self, friction: collections.abc.Sequence[JointFriction]) -> None:
        """
        Friction of every coordinate, one JointFriction each (ValueError naming the joint).
        """
    def set_motors(self, rotor_inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Gamma: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        """
        Motors with rotor inertias I_m (> 0) behind the transmission theta_m = Gamma q (motors x N, full row rank): B_m = Gamma^T diag(I_m) Gamma.
        """
    def total_mass(self) -> float:
        ...
    @property
    def B_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The reflected rotor inertia Gamma^T diag(I_m) Gamma (empty without motors).
        """
    @property
    def Gamma(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The transmission theta_m = Gamma q (empty without motors).
        """
    @property
    def body_names(self) -> list[str]:
        ...
    @property
    def configurations(self) -> list[JointConfiguration]:
        """
        How each body's placement follows q.
        """
    @property
    def coordinate_limits(self) -> list[JointLimits]:
        """
        Limits of the N coordinates q.
        """
    @property
    def coordinate_map(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        T (tree_dof, N) of q_tree = T q + q0 (empty without a map).
        """
    @property
    def coordinate_names(self) -> list[str]:
        """
        Names of the N coordinates q.
        """
    @property
    def coordinate_offset(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        q0 (tree_dof,) of q_tree = T q + q0 (empty without a map).
        """
    @property
    def dof(self) -> int:
        """
        Number of independent coordinates N (= nv).
        """
    @property
    def end_effector(self) -> int:
        """
        Index of the default frame of jacobian().
        """
    @end_effector.setter
    def end_effector(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def frame_bodies(self) -> list[int]:
        """
        The body each frame is welded to, in frame order (-1: the base).
        """
    @property
    def frame_names(self) -> list[str]:
        """
        Every frame: the base, then bodies, fixed links and added frames, in order of creation.
        """
    @property
    def friction(self) -> list[JointFriction]:
        """
        Friction per coordinate (empty without friction).
        """
    @property
    def gravity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Gravity (3,) in the base frame.
        """
    @gravity.setter
    def gravity(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def has_coordinate_map(self) -> bool:
        ...
    @property
    def has_friction(self) -> bool:
        ...
    @property
    def has_motors(self) -> bool:
        ...
    @property
    def is_tree(self) -> bool:
        """
        True when ABA applies: no coordinate map and a diagonal B_m.
        """
    @property
    def joint_names(self) -> list[str]:
        ...
    @property
    def joint_types(self) -> list[JointType]:
        ...
    @property
    def limits(self) -> list[JointLimits]:
        ...
    @property
    def masses(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Body masses (nbodies,), merged fixed links included.
        """
    @property
    def multi_dof_first(self) -> list[int]:
        """
        The first body of each multi-dof joint.
        """
    @property
    def multi_dof_names(self) -> list[str]:
        """
        The name of each multi-dof joint.
        """
    @property
    def name(self) -> str:
        """
        The robot's name (URDF <robot name>), may be empty.
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
    @property
    def nq(self) -> int:
        """
        The size of the configuration q.
        """
    @property
    def nv(self) -> int:
        """
        The size of the velocity, nv = dof.
        """
    @property
    def parents(self) -> list[int]:
        """
        The parent body of each body (-1: the base); parents[i] < i.
        """
    @property
    def rotor_inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        I_m per motor (empty without motors).
        """
    @property
    def tree_dof(self) -> int:
        """
        Number of tree joints.
        """
class Data:
    """
    Workspace of one thread for a model: every buffer, allocated once.
    """
    def __init__(self, model: Model) -> None:
        ...
class DHConvention(enum.Enum):
    """
    Standard (frame i at the far end of link i) or Modified (Craig).
    """
    Modified: typing.ClassVar[DHConvention]
    Standard: typing.ClassVar[DHConvention]
    @classmethod
    def __new__(cls, value):
        ...
class DHRow:
    """
    One DH row: a, alpha, d, theta (offset), joint type, inertia, limits.
    """
    def __init__(self, a: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, d: typing.SupportsFloat | typing.SupportsIndex, theta: typing.SupportsFloat | typing.SupportsIndex, type: JointType, inertia: BodyInertia, limits: JointLimits) -> None:
        ...
class RotorCoordinates(enum.Enum):
    """
    What turns the rotor bodies: Rigid (rotor i turns n_r,i q_i, N coordinates) or Free (n_r,i theta_i, 2N coordinates (q, theta)).
    """
    Free: typing.ClassVar[RotorCoordinates]
    Rigid: typing.ClassVar[RotorCoordinates]
    @classmethod
    def __new__(cls, value):
        ...
class ElasticJoints:
    """
    Joint springs K (N,) > 0 and transmission dampers D (N,) >= 0.
    """
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        ...
    def __init__(self, stiffness: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], damping: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def damping(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def stiffness(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class ElasticData:
    """
    Workspace of elastic_dynamics and elastic_energy for one model.
    """
    def __init__(self, model: Model) -> None:
        ...
class RegressorColumns:
    """
    The regressor's columns after the bodies': viscous, Coulomb and offset friction (N each), then one per motor.
    """
    coulomb: bool
    motors: bool
    offset: bool
    viscous: bool
    def __init__(self, viscous: bool = False, coulomb: bool = False, offset: bool = False, motors: bool = False) -> None:
        ...
class LoopConstraint:
    """
    The origins of frames frame_a and frame_b coincide along `directions` (k, 3), rows in base coordinates (k = 0: chosen by ClosedChain).
    """
    def __init__(self, frame_a: typing.SupportsInt | typing.SupportsIndex, frame_b: typing.SupportsInt | typing.SupportsIndex, directions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def directions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def frame_a(self) -> int:
        ...
    @property
    def frame_b(self) -> int:
        ...
class ClosedChainOptions:
    """
    Baumgarte stabilisation phi'' + 2 alpha phi' + beta^2 phi = 0, and Newton's tolerance (relative to the chain's length scale) and iterations.
    """
    def __init__(self, alpha: typing.SupportsFloat | typing.SupportsIndex = 10.0, beta: typing.SupportsFloat | typing.SupportsIndex = 10.0, tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-12, max_iterations: typing.SupportsInt | typing.SupportsIndex = 50) -> None:
        ...
    @property
    def alpha(self) -> float:
        ...
    @property
    def beta(self) -> float:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @property
    def tolerance(self) -> float:
        ...
class ClosedChain:
    """
    A tree model (copied) closed by loop constraints, with its actuated coordinates.
    """
    def __init__(self, model: Model, loops: collections.abc.Sequence[LoopConstraint], actuated: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], options: ClosedChainOptions = ...) -> None:
        ...
    @property
    def actuated(self) -> list[int]:
        """
        Indices of the actuated coordinates.
        """
    @property
    def constraints(self) -> int:
        """
        m = N - n_a.
        """
    @property
    def dof(self) -> int:
        """
        n_a, the independent (actuated) coordinates.
        """
    @property
    def length_scale(self) -> float:
        """
        Newton's length scale (m).
        """
    @property
    def loops(self) -> list[LoopConstraint]:
        """
        The loops, with their (orthonormal) directions.
        """
    @property
    def model(self) -> Model:
        """
        A copy of the tree model.
        """
    @property
    def options(self) -> ClosedChainOptions:
        ...
    @property
    def passive(self) -> list[int]:
        """
        Indices of the passive coordinates.
        """
    @property
    def tree_dof(self) -> int:
        """
        N, the tree coordinates.
        """
class ClosedChainData:
    """
    Workspace of the closed-chain functions for one chain.
    """
    def __init__(self, chain: ClosedChain) -> None:
        ...
    @property
    def loop_forces(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        lambda (m,) of the last closed_chain_dynamics: M qdd + h = S tau_a + K^T lambda.
        """
class Controller:
    """
    A control law tau(t, x) evaluated in C++ at every integrator stage (or control instant).
    """
class OpenLoop(Controller):
    """
    Open-loop torque samples tau (T, N) at times (T,).
    """
    def __init__(self, times: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], zero_order_hold: bool = False) -> None:
        ...
class PD(Controller):
    """
    tau = Kp (q_ref - q) - Kd qd.
    """
    def __init__(self, Kp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class PDGravity(PD):
    """
    tau = Kp (q_ref - q) - Kd qd + g(q).
    """
    def __init__(self, model: Model, Kp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class ComputedTorque(Controller):
    """
    tau = rnea(q, qd, qdd_d + Kd (qd_d - qd) + Kp (q_d - q)), the reference interpolated linearly.
    """
    def __init__(self, model: Model, Kp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], times: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class ElasticPD(Controller):
    """
    tau = g(q_ref) + Kp (theta_ref - theta) - Kd thetad, theta_ref = q_ref + K^-1 g(q_ref).
    """
    def __init__(self, model: Model, elastic: ElasticJoints, Kp: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def theta_ref(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
def aba(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (ABA; ValueError unless model.is_tree).
    """
def aba_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (ABA; ValueError unless model.is_tree). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def aba_fext(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics with external wrenches (ABA): qdd = (M + B_m)^-1 (tau - c - g - tau_f + sum_k J_k^T f_k). The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces').
    """
def aba_fext_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics with external wrenches (ABA): qdd = (M + B_m)^-1 (tau - c - g - tau_f + sum_k J_k^T f_k). The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces'). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def assemble(chain: ClosedChain, data: ClosedChainData, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The closed state x = [q, qd] (2N,) of the actuated (q_act, qd_act), Newton from q_guess.
    """
def assemble_batch(chain: ClosedChain, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The closed state x = [q, qd] (2N,) of the actuated (q_act, qd_act), Newton from q_guess. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def base_coordinates(model: Model) -> list[int]:
    """
    The coordinates of the joints carried by the base (the default actuated coordinates).
    """
def center_of_mass(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centre of mass p_G (3,) of the bodies, base coordinates.
    """
def center_of_mass_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centre of mass p_G (3,) of the bodies, base coordinates. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def centroidal_momentum(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centroidal momentum h_G = A_G qd (6,), rows [linear; angular].
    """
def centroidal_momentum_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centroidal momentum h_G = A_G qd (6,), rows [linear; angular]. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def centroidal_momentum_bias(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Adot_G qd (6,): the rate of the centroidal momentum at qdd = 0, so that hdot_G = A_G qdd + Adot_G qd.
    """
def centroidal_momentum_bias_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Adot_G qd (6,): the rate of the centroidal momentum at qdd = 0, so that hdot_G = A_G qdd + Adot_G qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def centroidal_momentum_matrix(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centroidal momentum matrix A_G (6, N): h_G = A_G qd, rows [linear; angular], the angular momentum about the centre of mass, base axes.
    """
def centroidal_momentum_matrix_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centroidal momentum matrix A_G (6, N): h_G = A_G qd, rows [linear; angular], the angular momentum about the centre of mass, base axes. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def closed_chain_dynamics(chain: ClosedChain, data: ClosedChainData, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    qdd (N,) of the constrained tree at any state (q, qd): KKT with Baumgarte stabilisation; the loop forces of a single call are in data.loop_forces.
    """
def closed_chain_dynamics_batch(chain: ClosedChain, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    qdd (N,) of the constrained tree at any state (q, qd): KKT with Baumgarte stabilisation; the loop forces of a single call are in data.loop_forces. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def closed_chain_forward_dynamics(chain: ClosedChain, data: ClosedChainData, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    qdd_a (n_a,) of the closed chain under actuated torques tau_act (projected form).
    """
def closed_chain_forward_dynamics_batch(chain: ClosedChain, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    qdd_a (n_a,) of the closed chain under actuated torques tau_act (projected form). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def closed_chain_inverse_dynamics(chain: ClosedChain, data: ClosedChainData, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    tau_a (n_a,): the actuator torques of the motion (q_act, qd_act, qdd_act).
    """
def closed_chain_inverse_dynamics_batch(chain: ClosedChain, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    tau_a (n_a,): the actuator torques of the motion (q_act, qd_act, qdd_act). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def closed_chain_mass_matrix(chain: ClosedChain, data: ClosedChainData, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    M_closed = W^T M W (n_a, n_a) at the actuated q_act.
    """
def closed_chain_mass_matrix_batch(chain: ClosedChain, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    M_closed = W^T M W (n_a, n_a) at the actuated q_act. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def com_jacobian(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centre-of-mass Jacobian J_G (3, N): pdot_G = J_G qd.
    """
def com_jacobian_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The centre-of-mass Jacobian J_G (3, N): pdot_G = J_G qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def com_velocity(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The velocity of the centre of mass pdot_G = J_G qd (3,).
    """
def com_velocity_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The velocity of the centre of mass pdot_G = J_G qd (3,). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def coriolis(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Coriolis and centrifugal torque c(q, qd).
    """
def coriolis_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Coriolis and centrifugal torque c(q, qd). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def coriolis_derivatives(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dc_dq, dc_dqd), (N, N) each, of the Coriolis and centrifugal vector c(q, qd) (rigid-body terms; dc_dq is C1 of the linearization in docs/math.md §4.3).
    """
def coriolis_derivatives_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dc_dq, dc_dqd), (N, N) each, of the Coriolis and centrifugal vector c(q, qd) (rigid-body terms; dc_dq is C1 of the linearization in docs/math.md §4.3). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def coriolis_matrix(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The Coriolis matrix S(q, qd) of the Christoffel symbols, (N, N): c = S qd, Mdot - 2 S skew-symmetric.
    """
def coriolis_matrix_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The Coriolis matrix S(q, qd) of the Christoffel symbols, (N, N): c = S qd, Mdot - 2 S skew-symmetric. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def coriolis_matrix_times(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    S(q, qd) qd_r by the modified Newton-Euler recursion, O(N).
    """
def coriolis_matrix_times_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd_r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    S(q, qd) qd_r by the modified Newton-Euler recursion, O(N). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def crba(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The joint-space inertia matrix M(q) + B_m, (N, N), symmetric.
    """
def crba_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The joint-space inertia matrix M(q) + B_m, (N, N), symmetric. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def deserialize_model(data: str) -> Model:
    """
    The model of serialize_model's bytes, the same bit for bit. ValueError for any other bytes: another magic number, an unknown version, truncated or trailing data, or a model the builders would refuse.
    """
def dexp_inverse(model: Model, theta: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], xi: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    dexp^-1_theta(xi) to third order, joint by joint (nv,).
    """
def dh_build(rows: collections.abc.Sequence[DHRow], convention: DHConvention, gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Model:
    """
    A serial chain from DH rows: bodies link1..linkN, joints joint1..jointN.
    """
def difference(model: Model, q0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    q1 (-) q0 for every row of (T, nq) inputs: (T, nv).
    """
def dynamic_parameters(model: Model, columns: RegressorColumns = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    The model's own P dynamic parameters: inertial_parameters, F_V, F_C, tau_off, I_m.
    """
def elastic_dynamics(model: Model, data: ElasticData, elastic: ElasticJoints, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    State derivative xdot = [qd, thetad, qdd, thetadd] (4N) of an elastic-joint model at x (4N) under motor torques tau (N).
    """
def elastic_dynamics_batch(model: Model, elastic: ElasticJoints, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    elastic_dynamics for every row of x (T, 4N) and tau (T, N): (T, 4N).
    """
def elastic_energy(model: Model, data: ElasticData, elastic: ElasticJoints, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Total energy: kinetic, gravity and springs 1/2 (q - theta)^T K (q - theta).
    """
def elastic_energy_batch(model: Model, elastic: ElasticJoints, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    elastic_energy for every row of x (T, 4N): (T,).
    """
def forward_dynamics(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (CRBA + Cholesky, every model; ValueError if M is not positive definite).
    """
def forward_dynamics_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = (M + B_m)^-1 (tau - c - g - tau_f) (CRBA + Cholesky, every model; ValueError if M is not positive definite). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def forward_dynamics_derivatives(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dqdd_dq, dqdd_dqd, dqdd_dtau), (N, N) each, of qdd = forward_dynamics(q, qd, tau): -M^-1 dtau_dq, -M^-1 dtau_dqd and M^-1 at that qdd (ValueError if M is not positive definite).
    """
def forward_dynamics_derivatives_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dqdd_dq, dqdd_dqd, dqdd_dtau), (N, N) each, of qdd = forward_dynamics(q, qd, tau): -M^-1 dtau_dq, -M^-1 dtau_dqd and M^-1 at that qdd (ValueError if M is not positive definite). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def forward_dynamics_fext(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics with external wrenches (CRBA + Cholesky): qdd = (M + B_m)^-1 (tau - c - g - tau_f + sum_k J_k^T f_k). The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces').
    """
def forward_dynamics_fext_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics with external wrenches (CRBA + Cholesky): qdd = (M + B_m)^-1 (tau - c - g - tau_f + sum_k J_k^T f_k). The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces'). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def forward_dynamics_stiction(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocity_threshold: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool]]:
    """
    Forward dynamics with Karnopp-type stiction: coordinates with friction slower than velocity_threshold stay stuck (qdd = 0) while the friction that holds them is within their break-away levels, else they break away; the coupled stuck set is solved exactly. Returns (qdd, friction torque, stuck flags).
    """
def forward_dynamics_stiction_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocity_threshold: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool]]:
    """
    Forward dynamics with Karnopp-type stiction: coordinates with friction slower than velocity_threshold stay stuck (qdd = 0) while the friction that holds them is within their break-away levels, else they break away; the coupled stuck set is solved exactly. Returns (qdd, friction torque, stuck flags). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def frame_placement(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Homogeneous transform (4, 4) of `frame` in the base frame at configuration q.
    """
def frame_placement_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Homogeneous transform (4, 4) of `frame` in the base frame at configuration q. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def friction_torque(model: Model, data: Data, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Friction torque tau_f(qd) per coordinate (zero without friction; LuGre in its steady state).
    """
def friction_torque_batch(model: Model, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Friction torque tau_f(qd) per coordinate (zero without friction; LuGre in its steady state). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def get_num_threads() -> int:
    """
    The default number of threads of batch calls (set_num_threads).
    """
def gravity_jacobian(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    G(q) = dg/dq, (N, N): the gravity Jacobian, analytic, O(N^2).
    """
def gravity_jacobian_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    G(q) = dg/dq, (N, N): the gravity Jacobian, analytic, O(N^2). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def gravity_torque(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravity torque g(q).
    """
def gravity_torque_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravity torque g(q). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def inertial_parameters(model: Model) -> numpy.typing.NDArray[numpy.float64]:
    """
    The 10 inertial parameters per body [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] in the user's body frame, I about its origin, (10 nbodies,).
    """
def integrate(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    q (+) v for every row of (T, nq) and (T, nv) inputs: (T, nq).
    """
def jacobian(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex, reference: Reference = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jacobian (6, N) of `frame`, rows [linear; angular], in `reference`: the origin's velocity in base axes (LocalWorldAligned), in the frame's axes (Local), or the body point at the base origin (World).
    """
def jacobian_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex, reference: Reference = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jacobian (6, N) of `frame`, rows [linear; angular], in `reference`: the origin's velocity in base axes (LocalWorldAligned), in the frame's axes (Local), or the body point at the base origin (World). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def jacobian_derivative(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jdot(q, qd) (6, N): the time derivative along qd of the Jacobian of the origin of `frame`.
    """
def jacobian_derivative_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jdot(q, qd) (6, N): the time derivative along qd of the Jacobian of the origin of `frame`. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def jdot_qd(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jdot(q, qd) qd (6,) of the origin of `frame`: its classical acceleration [a; alpha] at qdd = 0, base coordinates, so that [a; alpha] = J qdd + Jdot qd.
    """
def jdot_qd_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jdot(q, qd) qd (6,) of the origin of `frame`: its classical acceleration [a; alpha] at qdd = 0, base coordinates, so that [a; alpha] = J qdd + Jdot qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def kinetic_energy(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Kinetic energy T = 1/2 qd^T (M(q) + B_m) qd.
    """
def kinetic_energy_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kinetic energy T = 1/2 qd^T (M(q) + B_m) qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def linearize(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (A, B), (2N, 2N) and (2N, N): the state equation of x = [q, qd] linearized along (q, qd, qdd), A = [[0, I], [-M^-1 D, -M^-1 C2]], B = [[0], [M^-1]] with D = dtau/dq, C2 = dtau/dqd (docs/math.md §4.3).
    """
def linearize_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (A, B), (2N, 2N) and (2N, N): the state equation of x = [q, qd] linearized along (q, qd, qdd), A = [[0, I], [-M^-1 D, -M^-1 C2]], B = [[0], [M^-1]] with D = dtau/dq, C2 = dtau/dqd (docs/math.md §4.3). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def load_model(path: str) -> Model:
    """
    The model saved by save_model in the file `path` (ValueError when it cannot be read or is not one).
    """
def loop_acceleration_bias(chain: ClosedChain, data: ClosedChainData, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kdot qd (m,): phi'' = K qdd + Kdot qd.
    """
def loop_acceleration_bias_batch(chain: ClosedChain, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kdot qd (m,): phi'' = K qdd + Kdot qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def loop_jacobian(chain: ClosedChain, data: ClosedChainData, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    K(q) = dphi/dq (m, N).
    """
def loop_jacobian_batch(chain: ClosedChain, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    K(q) = dphi/dq (m, N). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def loop_residual(chain: ClosedChain, data: ClosedChainData, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    phi(q) (m,): the loop-closure error D^T (p_a - p_b) of every loop.
    """
def loop_residual_batch(chain: ClosedChain, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    phi(q) (m,): the loop-closure error D^T (p_a - p_b) of every loop. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def lugre_friction(model: Model, data: Data, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Friction torque with the LuGre states z: sigma0 z + sigma1 dz/dt + sigma2 v at LuGre joints, the static friction elsewhere.
    """
def lugre_friction_batch(model: Model, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Friction torque with the LuGre states z: sigma0 z + sigma1 dz/dt + sigma2 v at LuGre joints, the static friction elsewhere. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def lugre_state_derivative(model: Model, data: Data, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    LuGre internal dynamics dz/dt = v - sigma0 |v| z / g(v) (zero at joints without LuGre).
    """
def lugre_state_derivative_batch(model: Model, qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], z: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    LuGre internal dynamics dz/dt = v - sigma0 |v| z / g(v) (zero at joints without LuGre). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def mass_matrix_derivative(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    dM/dt along qd, (N, N): Mdot = S + S^T.
    """
def mass_matrix_derivative_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    dM/dt along qd, (N, N): Mdot = S + S^T. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def motor_count(model: Model) -> int:
    """
    The motors the regressor counts: the rows of Gamma, N without motors.
    """
def neutral(model: Model) -> numpy.typing.NDArray[numpy.float64]:
    """
    The neutral configuration (nq,).
    """
def nonlinear_effects(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    c(q, qd) + g(q), without friction.
    """
def nonlinear_effects_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    c(q, qd) + g(q), without friction. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def normalize(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Every row of (T, nq) with unit quaternions and planar (cos, sin): (T, nq).
    """
def parameter_count(model: Model, columns: RegressorColumns = ...) -> int:
    """
    P, the number of dynamic parameters of the regressor with `columns`.
    """
def parameter_names(model: Model, columns: RegressorColumns = ...) -> list[str]:
    """
    The names of the P dynamic parameters (m_<body>, ..., fv_<coordinate>, ..., Im_<motor>).
    """
def potential_energy(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Potential energy U(q) = -sum_i m_i g^T p_ci (zero at the base origin).
    """
def potential_energy_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Potential energy U(q) = -sum_i m_i g^T p_ci (zero at the base origin). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def reduced_elastic_model(model: Model, motor_inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Model:
    """
    The reduced elastic-joint model (2N coordinates (q, theta)) with motor inertias B (N,) after the gears.
    """
def regressor(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], columns: RegressorColumns = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    The regressor Y(q, qd, qdd), (N, P): inverse dynamics = Y @ dynamic_parameters(model, columns); the bodies' 10 nbodies columns (rigid-body terms), then the friction and motor columns of `columns`.
    """
def regressor_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], columns: RegressorColumns = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    The regressor Y(q, qd, qdd), (N, P): inverse dynamics = Y @ dynamic_parameters(model, columns); the bodies' 10 nbodies columns (rigid-body terms), then the friction and motor columns of `columns`. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def regressor_derivatives(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], columns: RegressorColumns = ...) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dY_dq, dY_dqd, dY_dqdd), (N, P, N) each, of regressor(model, data, q, qd, qdd, columns): dY[:, j, k] = d Y[:, j] / d x_k.
    """
def regressor_derivatives_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], columns: RegressorColumns = ...) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dY_dq, dY_dqd, dY_dqdd), (N, P, N) each, of regressor(model, data, q, qd, qdd, columns): dY[:, j, k] = d Y[:, j] / d x_k. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def rnea(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics tau = (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) (RNEA), the whole model: motors and friction when configured, LuGre friction in its steady state.
    """
def rnea_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics tau = (M(q) + B_m) qdd + c(q, qd) + g(q) + tau_f(qd) (RNEA), the whole model: motors and friction when configured, LuGre friction in its steady state. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def rnea_derivatives(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dtau_dq, dtau_dqd), (N, N) each, of the inverse dynamics tau = rnea(q, qd, qdd): the whole model (coordinate map, motors, friction slopes), analytic (Carpentier & Mansard recursion), O(N^2).
    """
def rnea_derivatives_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (dtau_dq, dtau_dqd), (N, N) each, of the inverse dynamics tau = rnea(q, qd, qdd): the whole model (coordinate map, motors, friction slopes), analytic (Carpentier & Mansard recursion), O(N^2). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def rnea_fext(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics with external wrenches: tau = rnea(q, qd, qdd) - sum_k J_k^T f_k. The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces').
    """
def rnea_fext_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frames: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], wrenches: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference: Reference) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics with external wrenches: tau = rnea(q, qd, qdd) - sum_k J_k^T f_k. The wrenches [force; torque] (K, 6) act on `frames` (K), all in `reference` (docs/math.md, 'External forces'). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def save_model(model: Model, path: str) -> None:
    """
    Writes serialize_model(model) to the file `path` (replaced if it exists).
    """
def serialize_model(model: Model) -> bytes:
    """
    The model as bytes of robodyn's binary model format (robodyn::serialize): a magic number, the format version, then every field, little-endian.
    """
def set_batch_threads(n: typing.SupportsInt | typing.SupportsIndex | None) -> int | None:
    """
    Sets the number of threads of the batches this (Python) thread starts, overriding the default; None restores the default. Returns the previous setting (robodyn.threads(n) is the context manager).
    """
def set_dynamic_parameters(model: Model, pi: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], columns: RegressorColumns = ..., strict: bool = False) -> list[str]:
    """
    Sets the P dynamic parameters (bodies, friction levels, rotor inertias), everything validated before the model changes; returns the descriptions of the bodies that are not physically consistent (strict: ValueError instead).
    """
def set_num_threads(n: typing.SupportsInt | typing.SupportsIndex) -> None:
    """
    Sets the default number of threads of every batch (*_batch) call: the T samples are split into n contiguous chunks, one thread and workspace each, with results identical to one thread. Default 1.
    """
def simulate_closed_chain(chain: ClosedChain, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t_eval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], control: typing.Any, method: str, dt: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_step: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex, effort: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, progress: collections.abc.Callable | None = None, control_period: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple:
    """
    Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' (Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. progress(k, T) is called after each output. control_period h > 0: the controller is evaluated at t = 0, h, 2h, ... only and its torque held in between (no step straddles an instant); 0: at every stage. Returns (x, u, energy, steps, rejected, success). Closed chain: x = [q, qd] of the tree (2N), torques tau_a on the actuated coordinates, Baumgarte-stabilised KKT dynamics.
    """
def simulate_elastic(model: Model, elastic: ElasticJoints, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t_eval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], control: typing.Any, method: str, dt: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_step: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex, effort: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, progress: collections.abc.Callable | None = None, control_period: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple:
    """
    Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' (Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. progress(k, T) is called after each output. control_period h > 0: the controller is evaluated at t = 0, h, 2h, ... only and its torque held in between (no step straddles an instant); 0: at every stage. Returns (x, u, energy, steps, rejected, success). Elastic: x = [q, theta, qd, thetad].
    """
def simulate_momentum(model: Model, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t_eval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], control: typing.Any, method: str, dt: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_step: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex, effort: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, progress: collections.abc.Callable | None = None, control_period: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple:
    """
    Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' (Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. progress(k, T) is called after each output. control_period h > 0: the controller is evaluated at t = 0, h, 2h, ... only and its torque held in between (no step straddles an instant); 0: at every stage. Returns (x, u, energy, steps, rejected, success). Momentum form: x = [q, p], p = (M + B_m) qd; the controller sees [q, qd].
    """
def simulate_rigid(model: Model, x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], t_eval: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], control: typing.Any, method: str, dt: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex, atol: typing.SupportsFloat | typing.SupportsIndex, max_step: typing.SupportsFloat | typing.SupportsIndex, max_steps: typing.SupportsInt | typing.SupportsIndex, effort: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, progress: collections.abc.Callable | None = None, control_period: typing.SupportsFloat | typing.SupportsIndex = 0.0, external_forces: collections.abc.Callable | None = None, reference: Reference = ...) -> tuple:
    """
    Integrates from t = 0, x0 to every time of t_eval under control (a Controller, or a Python function f(t, x) -> tau called at every stage with the GIL). method 'rk4' (steps of at most dt) or 'rk45' (Dormand-Prince 5(4), rtol, atol, max_step, max_steps). effort: clip tau to [-effort, effort]. progress(k, T) is called after each output. control_period h > 0: the controller is evaluated at t = 0, h, 2h, ... only and its torque held in between (no step straddles an instant); 0: at every stage. Returns (x, u, energy, steps, rejected, success). Rigid: x = [q, qd] (+ the LuGre states z). external_forces: f(t, x) -> (frames (K,), wrenches (K, 6)), the environment's wrenches in `reference`, at every stage.
    """
def solve_positions(chain: ClosedChain, data: ClosedChainData, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    q (N,) closing every loop with the actuated coordinates q_act, by Newton from q_guess (N,) (ValueError without convergence or at a singular configuration).
    """
def solve_positions_batch(chain: ClosedChain, q_act: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_guess: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    q (N,) closing every loop with the actuated coordinates q_act, by Newton from q_guess (N,) (ValueError without convergence or at a singular configuration). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def tree_model(model: Model) -> Model:
    """
    The kinematic tree alone, one coordinate per joint (q_tree): bodies, frames, gravity and end effector, without coordinate map, motors or friction.
    """
def urdf_load(path: str, root: str, tip: str, locked_joints: collections.abc.Sequence[str], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], friction: bool, strict: bool, mimic: bool, floating_base: bool) -> tuple:
    """
    A model from a URDF file and its warnings: (model, [(kind, message, name, links, on_base, size), ...]). `root`/`tip` (empty: the whole tree) extract a chain, `locked_joints` are welded at position 0, `friction` reads <dynamics damping friction>, `strict` refuses unphysical inertias, `mimic` maps <mimic> joints onto their masters, `floating_base` moves the root link by the free-flyer 'root_joint' in the frame 'universe'.
    """
def urdf_load_string(xml: str, root: str, tip: str, locked_joints: collections.abc.Sequence[str], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], friction: bool, strict: bool, mimic: bool, floating_base: bool) -> tuple:
    """
    The same as urdf_load from URDF XML text.
    """
def urdf_to_string(model: Model) -> tuple[str, list[str]]:
    """
    The model as URDF text, and one line per thing URDF cannot hold (motors, LuGre friction, ...): (text, lost).
    """
def velocity_map(chain: ClosedChain, data: ClosedChainData, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    W = dq/dq_a (N, n_a) at a closed configuration q: qd = W qd_a.
    """
def velocity_map_batch(chain: ClosedChain, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    W = dq/dq_a (N, n_a) at a closed configuration q: qd = W qd_a. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def with_rotor_bodies(model: Model, rotor_inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gear_ratio: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], rotor_mass: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], rotor_transverse_inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], coordinates: RotorCoordinates) -> Model:
    """
    A new model with one rotor body per joint, each (N,): spin inertia I_m, reduction n_r, mass and transverse inertia; rotor i is carried by the parent of body i at joint i's frame and spins about its axis.
    """
__version__: str = '0.1.0'
