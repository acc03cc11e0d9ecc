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
__all__: list[str] = ['BodyInertia', 'DHConvention', 'DHRow', 'Data', 'JointLimits', 'JointType', 'Model', 'aba', 'aba_batch', 'coriolis', 'coriolis_batch', 'crba', 'crba_batch', 'dh_build', 'forward_dynamics', 'forward_dynamics_batch', 'frame_placement', 'frame_placement_batch', 'gravity_torque', 'gravity_torque_batch', 'jacobian', 'jacobian_batch', 'kinetic_energy', 'kinetic_energy_batch', 'nonlinear_effects', 'nonlinear_effects_batch', 'potential_energy', 'potential_energy_batch', 'rnea', 'rnea_batch', 'urdf_load', 'urdf_load_string']
class JointType(enum.Enum):
    """
    Joint type: Revolute or Prismatic.
    """
    Prismatic: typing.ClassVar[JointType]
    Revolute: typing.ClassVar[JointType]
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
class Model:
    """
    Kinematic tree of bodies, each moved by one revolute or prismatic joint.
    Placements are 4x4 homogeneous transforms; frames are named.
    """
    def __init__(self, base: str = 'base') -> None:
        """
        An empty tree whose fixed base frame is `base`.
        """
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
    def total_mass(self) -> float:
        ...
    @property
    def body_names(self) -> list[str]:
        ...
    @property
    def dof(self) -> int:
        """
        Number of independent coordinates N.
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
    def frame_names(self) -> list[str]:
        """
        Every frame: the base, then bodies, fixed links and added frames, in order of creation.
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
    def name(self) -> str:
        """
        The robot's name (URDF <robot name>), may be empty.
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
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
def aba(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = M^-1 (tau - c - g) (ABA).
    """
def aba_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = M^-1 (tau - c - g) (ABA). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def coriolis(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Coriolis and centrifugal torque c(q, qd).
    """
def coriolis_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Coriolis and centrifugal torque c(q, qd). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def crba(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The joint-space inertia matrix M(q), (N, N), symmetric.
    """
def crba_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    The joint-space inertia matrix M(q), (N, N), symmetric. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def dh_build(rows: collections.abc.Sequence[DHRow], convention: DHConvention, gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Model:
    """
    A serial chain from DH rows: bodies link1..linkN, joints joint1..jointN.
    """
def forward_dynamics(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = M^-1 (tau - c - g) (CRBA + Cholesky; ValueError if M is not positive definite).
    """
def forward_dynamics_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = M^-1 (tau - c - g) (CRBA + Cholesky; ValueError if M is not positive definite). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def frame_placement(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Homogeneous transform (4, 4) of `frame` in the base frame at configuration q.
    """
def frame_placement_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Homogeneous transform (4, 4) of `frame` in the base frame at configuration q. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def gravity_torque(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravity torque g(q).
    """
def gravity_torque_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravity torque g(q). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def jacobian(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jacobian (6, N) of the origin of `frame`: [v; omega] = J(q) qd, base coordinates.
    """
def jacobian_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], frame: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jacobian (6, N) of the origin of `frame`: [v; omega] = J(q) qd, base coordinates. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def kinetic_energy(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Kinetic energy T = 1/2 qd^T M(q) qd.
    """
def kinetic_energy_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Kinetic energy T = 1/2 qd^T M(q) qd. Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def nonlinear_effects(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    c(q, qd) + g(q).
    """
def nonlinear_effects_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    c(q, qd) + g(q). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def potential_energy(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Potential energy U(q) = -sum_i m_i g^T p_ci (zero at the base origin).
    """
def potential_energy_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Potential energy U(q) = -sum_i m_i g^T p_ci (zero at the base origin). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def rnea(model: Model, data: Data, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics tau = M(q) qdd + c(q, qd) + g(q) (RNEA).
    """
def rnea_batch(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics tau = M(q) qdd + c(q, qd) + g(q) (RNEA). Batch: row t of the (T, N) inputs gives entry t of the (T, ...) result.
    """
def urdf_load(path: str, root: str, tip: str, locked_joints: collections.abc.Sequence[str], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Model:
    """
    A fixed-base model from a URDF file; `root`/`tip` (empty: the whole tree) extract a chain, `locked_joints` are welded at position 0.
    """
def urdf_load_string(xml: str, root: str, tip: str, locked_joints: collections.abc.Sequence[str], gravity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Model:
    """
    The same as urdf_load from URDF XML text.
    """
__version__: str = '0.1.0'
