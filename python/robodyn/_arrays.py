"""Array inputs converted in Python: real float64 arrays, with the argument's name in every error.

np.asarray(x, dtype=float) drops the imaginary part of complex input with only a ComplexWarning;
real_array refuses it, as the C++ bindings do (docs/robustness.md).
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

COMPLEX = "complex input where real numbers are expected (the imaginary part would be lost): pass its real part"


def real_array(value: Any, name: str) -> np.ndarray:
    """`value` as a float64 array; ValueError naming `name` for complex or non-numeric input."""
    try:
        x = np.asarray(value)
        if np.iscomplexobj(x) or (x.dtype == object and any(isinstance(v, (complex, np.complexfloating))
                                                            for v in x.flat)):
            raise ValueError(f"{name}: {COMPLEX}")
        return np.asarray(x, dtype=float)
    except (TypeError, ValueError) as error:
        if str(error).startswith(f"{name}: "):
            raise
        raise ValueError(f"{name} must be an array of real numbers: {error}") from None


def finite_vector(value: Any, name: str, n: int) -> np.ndarray:
    """`value` as a real, finite (n,) float array; ValueError naming `name` otherwise."""
    v = real_array(value, name)
    if v.shape != (n,):
        raise ValueError(f"{name} has shape {v.shape}, expected ({n},)")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def per_joint(value: Any, name: str, n: int) -> np.ndarray:
    """`value` as a finite (n,) float array, one entry per joint; a scalar is repeated."""
    v = real_array(value, name)
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape != (n,):
        raise ValueError(f"{name} has shape {v.shape}, expected a scalar or ({n},)")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def configuration(value: Any, name: str, n: Optional[int] = None) -> np.ndarray:
    """`value` as a finite (n,) float array (any length when n is None; a scalar is one entry)."""
    v = np.atleast_1d(real_array(value, name))
    if v.ndim != 1 or (n is not None and v.shape != (n,)):
        raise ValueError(f"{name} has shape {np.shape(value)}, expected ({n if n is not None else 'N'},)")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def positive(value: Any, name: str) -> float:
    """`value` as a finite float > 0; ValueError naming `name` otherwise."""
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value}")
    return x


def samples(value: Any, name: str, n: int) -> np.ndarray:
    """`value` as a real, finite (n,) or (T, n) float array; ValueError naming `name` otherwise."""
    x = real_array(value, name)
    if x.ndim not in (1, 2) or x.shape[-1] != n:
        raise ValueError(f"{name} has shape {x.shape}, expected ({n},) or (T, {n})")
    require_finite(x, name)
    return x


def require_finite(x: np.ndarray, name: str) -> None:
    """ValueError naming the first non-finite entry of x, as the C++ bindings word it."""
    bad = np.argwhere(~np.isfinite(x))
    if bad.size:
        at = tuple(int(i) for i in bad[0])
        raise ValueError(f"{name} must be finite, got {x[at]} at {name}[{', '.join(map(str, at))}]")
