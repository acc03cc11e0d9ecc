"""robodyn: dynamic models of robot manipulators.

    M(q) qdd + c(q, qd) + g(q) = tau

The C++ core (robodyn._core) evaluates the model; Robot is its Python face. Submodules
(robodyn.models, robodyn.cli, ...) are imported on first use: ``rd.models.puma560()``.
"""

import importlib
from pathlib import Path

from . import _core, control
from .closed_chain import ClosedChainRobot
from .elastic import ElasticJointRobot, with_rotor_bodies
from .errors import ModelWarning
from .parallel import get_num_threads, set_num_threads, threads
from .robot import Robot
from .simulation import simulate

__version__: str = _core.__version__
__all__ = ["ClosedChainRobot", "ElasticJointRobot", "ModelWarning", "Robot", "__version__", "cmake_prefix", "control", "simulate",
           "with_rotor_bodies"]
__all__ += ["get_num_threads", "set_num_threads", "threads"]


def cmake_prefix() -> str:
    """The prefix to add to CMAKE_PREFIX_PATH for find_package(robodyn): the installed package
    directory, which holds lib/cmake/robodyn, lib/librobodyn.so and include/robodyn."""
    return str(Path(_core.__file__).resolve().parent)


def __getattr__(name: str):
    """Imports the submodule `name` (models, cli, ...) on first access."""
    if not name.startswith("_"):
        try:
            return importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"{__name__}.{name}":
                raise
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
