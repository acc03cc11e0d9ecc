"""The multi-dof joints of a model (free-flyer, spherical, planar; docs/math.md, "Multi-dof
joints"): their kinds and coordinates, where each body's entries sit in q, and the ValueError of
what assumes 1-dof coordinates."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from . import _core

_Configuration = _core.JointConfiguration

#: The velocity coordinates of each multi-dof joint, and the name add_body knows it by.
NV = {_Configuration.FreeFlyer: 6, _Configuration.Spherical: 3, _Configuration.Planar: 3}
KINDS = {_Configuration.FreeFlyer: "floating", _Configuration.Spherical: "spherical", _Configuration.Planar: "planar"}
#: The entries of q that place a body: 7 for a free-flyer's first sub-body, 4 for a spherical or
#: planar joint's, 0 for the sub-bodies after it, 1 for a 1-dof joint.
NQ = {_Configuration.Scalar: 1, _Configuration.FreeFlyer: 7, _Configuration.Spherical: 4, _Configuration.Planar: 4,
      _Configuration.Rigid: 0}


def configuration_offsets(model: _core.Model) -> np.ndarray:
    """The offset in q of each of the nv coordinates' configuration entries. Coordinate i has body
    i's configuration: a multi-dof joint keeps its coordinates under a coordinate map, which maps
    1-dof coordinates only (Model.set_coordinate_map); without a map these are Data's idx_q."""
    sizes = [NQ[c] for c in model.configurations[:model.nv]]
    return np.concatenate([[0], np.cumsum(sizes[:-1])]).astype(int) if sizes else np.zeros(0, dtype=int)


def coordinates(model: _core.Model, kinds: Optional[Sequence[str]] = None) -> dict:
    """{coordinate index: the name of its multi-dof joint} for the nv coordinates of those joints
    (of the `kinds` of KINDS only, when given)."""
    owner = {}
    for first, name in zip(model.multi_dof_first, model.multi_dof_names):
        if kinds is None or KINDS[model.configurations[first]] in kinds:
            owner.update({i: name for i in range(first, first + NV[model.configurations[first]])})
    return owner


def refuse(model: _core.Model, where: str, why: str) -> None:
    """ValueError naming the model's first multi-dof joint when it has one: `where` does not
    apply to such joints because `why`."""
    if model.multi_dof_first:
        kind = KINDS[model.configurations[model.multi_dof_first[0]]]
        raise ValueError(f"{where}: joint '{model.multi_dof_names[0]}' is a {kind} joint (nq = {model.nq} != nv = "
                         f"{model.nv}); {why}")


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    """A point uniform on the unit sphere S^(n-1): a normalized standard normal n-vector."""
    while True:
        x = rng.standard_normal(n)
        norm = np.linalg.norm(x)
        if norm > 1e-8:
            return x / norm
