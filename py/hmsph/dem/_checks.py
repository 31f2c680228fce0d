"""Option checks of the DEM modules (ValueError naming the parameter)."""

from __future__ import annotations

import math
from numbers import Real


def _positive(name, value, unit="m"):
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a positive number [{unit}], got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be positive and finite [{unit}], got {value!r}")
    return v


def _nonneg(name, value, unit):
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a number [{unit}], got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise ValueError(f"{name} must be >= 0 and finite [{unit}], got {value!r}")
    return v


def _shrinkage(value):
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise ValueError(f"shrinkage must be a finite volumetric strain, got {value!r}")
    v = float(value)
    if not -0.5 < v <= 0:
        raise ValueError(f"shrinkage must be a volumetric strain in (-0.5, 0] "
                         f"(negative = shrinking), got {value!r}")
    return v
