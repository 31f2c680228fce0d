"""Option checks shared by every run: each returns the checked value and raises
ValueError whose message starts with the option's name (as the caller spells it:
``"spacing"`` for a keyword, ``"--spacing"`` on a command line), so that the error
says which option to fix.

``unit`` (optional) is appended in brackets, e.g. ``positive("spacing", v, "m")`` ->
"spacing must be positive [m], got -1".
"""

from __future__ import annotations

import math
from numbers import Integral, Real

__all__ = [
    "SHRINKAGE_RANGE",
    "number",
    "positive",
    "non_negative",
    "integer",
    "in_range",
    "shrinkage",
]

#: The volumetric shrinkage strains a run accepts: the open interval (-0.5, 0). Zero
#: is no drying at all; beyond half the volume no clay goes (from GWC 80 % the
#: saturated drying path of :func:`hmsph.materials.gwc_from_shrinkage` runs out of
#: water at about -0.68), and the DEM spheres would have shrunk by a sixth of their
#: radius, far past their contacts.
SHRINKAGE_RANGE = (-0.5, 0.0)


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def number(name: str, value, unit: str = "") -> float:
    """A finite real number (not a bool); returns it as a float."""
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {value!r}")
    return float(value)


def positive(name: str, value, unit: str = "") -> float:
    """A finite number > 0."""
    v = number(name, value, unit)
    if not v > 0:
        raise ValueError(f"{name} must be positive{_unit(unit)}, got {value!r}")
    return v


def non_negative(name: str, value, unit: str = "") -> float:
    """A finite number >= 0."""
    v = number(name, value, unit)
    if not v >= 0:
        raise ValueError(f"{name} must be >= 0{_unit(unit)}, got {value!r}")
    return v


def integer(name: str, value, minimum: int | None = None) -> int:
    """An integer (not a bool, not a float), at least ``minimum`` if given."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return int(value)


def in_range(
    name: str,
    value,
    low: float,
    high: float,
    *,
    low_open: bool = False,
    high_open: bool = True,
    unit: str = "",
) -> float:
    """A finite number in the interval from ``low`` to ``high``; by default [low, high).
    ``low_open`` / ``high_open`` leave the ends out."""
    v = number(name, value, unit)
    above = v > low if low_open else v >= low
    below = v < high if high_open else v <= high
    if not (above and below):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise ValueError(f"{name} must be in {interval}{_unit(unit)}, got {value!r}")
    return v


def shrinkage(name: str, value) -> float:
    """A final volumetric shrinkage strain: negative, in :data:`SHRINKAGE_RANGE`."""
    lo, hi = SHRINKAGE_RANGE
    v = number(name, value)
    if not lo < v < hi:
        raise ValueError(
            f"{name} must be a negative volumetric strain in ({lo:g}, {hi:g}) "
            f"(-0.05 for 5 % shrinkage), got {value!r}"
        )
    return v
