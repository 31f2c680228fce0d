"""Sample geometry for the desiccation tests: the Werribee bar and the disc.

Everything is in SI units: lengths in metres, positions in metres. A builder returns a
:class:`Sample` holding plain numpy arrays; it imports no YADE (a later step turns the
positions into YADE bodies).

Lattice
-------
Particles sit at the centres of the cells of a regular cubic lattice of spacing ``dx``.
Real particles fill the sample; three layers of virtual (boundary) particles lie under
the base (z < 0) and reach three spacings beyond the footprint on every side.

Particle counts. The number of cells along a dimension ``a`` is ``grid_count(a, dx)``:
``a/dx`` rounded to the nearest integer, an exact tie (``a/dx = n + 1/2``) going to the
*odd* neighbour. The quotient is formed exactly, on lengths snapped to whole nanometres,
so ``0.016/0.0008`` is exactly 20 and ``0.25/0.0008`` is exactly the tie 312.5 (not
312.49999999999994). Of the usual tie-breaks only this one reproduces the paper: half-up
gives 38 across the 30 mm width at 0.8 mm (+2.7 %), half-even (Python's ``round``) gives
312 x 38 (+2.4 %), half-down gives 312 (-0.3 %, and 115,440 instead of 115,810 at
h = 8 mm). Half-to-odd gives exactly, for L = 250 mm, b = 30 mm:

========  =============  =========  ====================
spacing   h              real grid  real particles
========  =============  =========  ====================
0.8 mm    16 mm          313x37x20  231,620
0.9 mm    16 mm          278x33x18  165,132
1.0 mm    16 mm          250x30x16  120,000
1.4 mm    16 mm          179x21x11   41,349
0.8 mm    8 / 12 mm      313x37x10  115,810 / 173,715
========  =============  =========  ====================

The virtual base has ``floor(L/dx + 6) x floor(b/dx + 6) x 3`` particles (the cells of
the box [-3dx, L+3dx] x [-3dx, b+3dx] x [-3dx, 0] that fit whole), which gives the
paper's 41,022 / 33,111 / 27,648 / 14,904 exactly.

Placement. The real lattice is centred on the footprint [0, L] x [0, b] (so the bar is
mirror-symmetric about its mid-planes); real layers are at z = (k + 1/2) dx, k = 0..nz-1,
the base at z = 0. The virtual lattice is centred on the same point, its layers at
z = -(k + 1/2) dx, k = 0..2. When the real and virtual counts along an axis differ in
parity (e.g. 313 real vs 318 virtual at 0.8 mm) the virtual columns are offset by half a
spacing from the real ones along that axis; the outermost virtual particle is then 2.5
spacings beyond the outermost real one instead of 3. This is the price of matching the
paper's counts exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Real

import numpy as np

__all__ = [
    "Sample",
    "grid_count",
    "boundary_count",
    "werribee_bar",
    "disc",
    "MAX_PARTICLES",
    "BOUNDARY_LAYERS",
]

#: Default guard on the total number of particles a builder may create.
MAX_PARTICLES = 5_000_000

#: Number of virtual particle layers under the base, and their overhang in spacings.
BOUNDARY_LAYERS = 3

_NM_PER_M = 1_000_000_000


@dataclass(frozen=True, eq=False)
class Sample:
    """A sample as particle arrays. All lengths in metres.

    Real particles come first in every array, virtual ones after them.

    Attributes:
        kind: ``"bar"`` or ``"disc"``.
        positions: (N, 3) float array, particle centres [m].
        is_virtual: (N,) bool array, True for the fixed boundary (base) particles.
        spacing: lattice spacing dx [m]; every particle has volume dx**3.
        dims: nominal dimensions [m]: bar ``{"length", "width", "thickness"}``,
            disc ``{"diameter", "thickness"}``.
        nx, ny, nz: real-lattice cell counts along x, y, z (for the disc, the counts of
            the square lattice the circle is cut from).
        boundary_counts: (nbx, nby, nbz) cell counts of the virtual lattice (for the
            disc, of the square lattice the extended circle is cut from).
        layer: (N,) int array; real layers 0 (bottom) .. nz-1 (top), virtual layers
            -1 (just under the base) .. -3.
        height: (N,) float array, the z coordinate [m] (the base is at z = 0).
        footprint: (xmin, xmax, ymin, ymax) [m], the outline of the real cells.
    """

    kind: str
    positions: np.ndarray
    is_virtual: np.ndarray
    spacing: float
    dims: dict
    nx: int
    ny: int
    nz: int
    boundary_counts: tuple
    layer: np.ndarray
    footprint: tuple
    height: np.ndarray = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "height", self.positions[:, 2])

    @property
    def n_real(self) -> int:
        """Number of real particles."""
        return int(np.count_nonzero(~self.is_virtual))

    @property
    def n_virtual(self) -> int:
        """Number of virtual (boundary) particles."""
        return int(np.count_nonzero(self.is_virtual))

    @property
    def n_particles(self) -> int:
        """Total number of particles."""
        return int(self.positions.shape[0])

    @property
    def real_positions(self) -> np.ndarray:
        """(n_real, 3) positions of the real particles [m]."""
        return self.positions[~self.is_virtual]

    @property
    def virtual_positions(self) -> np.ndarray:
        """(n_virtual, 3) positions of the virtual particles [m]."""
        return self.positions[self.is_virtual]

    @property
    def particle_volume(self) -> float:
        """Volume of one particle, dx**3 [m^3]."""
        return self.spacing**3

    @property
    def top(self) -> float:
        """Height of the top surface of the real particles, nz * dx [m]."""
        return self.nz * self.spacing

    def relative_height(self) -> np.ndarray:
        """(N,) position of each real particle's layer between the bottom layer (0.0)
        and the top layer (1.0); NaN for virtual particles; 1.0 if nz == 1."""
        rel = np.full(self.n_particles, np.nan)
        real = ~self.is_virtual
        rel[real] = self.layer[real] / (self.nz - 1) if self.nz > 1 else 1.0
        return rel

    def summary(self) -> dict:
        """Counts and dimensions as plain Python values (JSON-serialisable)."""
        return {
            "kind": self.kind,
            "spacing_m": float(self.spacing),
            "dims_m": {k: float(v) for k, v in self.dims.items()},
            "grid": [int(self.nx), int(self.ny), int(self.nz)],
            "boundary_grid": [int(n) for n in self.boundary_counts],
            "n_real": self.n_real,
            "n_virtual": self.n_virtual,
        }


# --------------------------------------------------------------------------- checks


def _check_length(name: str, value) -> float:
    """Return value as float if it is a positive finite length, else raise ValueError."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ValueError(f"{name} must be a positive length in metres, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a positive finite length in metres, got {value!r}")
    return v


def _check_spacing_fits(spacing: float, **dims: float) -> None:
    for name, value in dims.items():
        if spacing > value * (1.0 + 1e-12):
            raise ValueError(
                f"spacing={spacing!r} m is larger than {name}={value!r} m; "
                f"the sample needs at least one particle across its {name}"
            )


def _check_count(n: int, max_particles) -> None:
    limit = MAX_PARTICLES if max_particles is None else max_particles
    if n > limit:
        raise ValueError(
            f"the sample would have {n:,} particles, more than max_particles={limit:,}; "
            "lengths are in metres (0.25, not 250) -- check the units, use a larger "
            "spacing, or raise max_particles"
        )


def _nanometres(value: float) -> int:
    return int(round(value * _NM_PER_M))


# ------------------------------------------------------------------------ counting


def grid_count(length: float, spacing: float) -> int:
    """Number of lattice cells of size ``spacing`` along ``length`` (both in metres).

    ``length/spacing`` rounded to the nearest integer, an exact tie going to the odd
    neighbour (312.5 -> 313, 37.5 -> 37). The division is exact on lengths snapped to
    whole nanometres, so decimal inputs behave as written. This is the rule that
    reproduces the paper's Table 1 (see the module docstring). At least 1.
    """
    length = _check_length("length", length)
    spacing = _check_length("spacing", spacing)
    num, den = _nanometres(length), _nanometres(spacing)
    if den == 0:
        raise ValueError(f"spacing={spacing!r} m is below one nanometre")
    q, r = divmod(num, den)
    if 2 * r > den:
        n = q + 1
    elif 2 * r < den:
        n = q
    else:  # exact tie: go to the odd neighbour
        n = q if q % 2 == 1 else q + 1
    return max(int(n), 1)


def boundary_count(length: float, spacing: float, overhang: int = BOUNDARY_LAYERS) -> int:
    """Number of whole cells of size ``spacing`` in ``length + 2*overhang*spacing``,
    i.e. ``floor(length/spacing + 2*overhang)`` computed exactly (lengths in metres)."""
    length = _check_length("length", length)
    spacing = _check_length("spacing", spacing)
    num, den = _nanometres(length), _nanometres(spacing)
    if den == 0:
        raise ValueError(f"spacing={spacing!r} m is below one nanometre")
    return int(num // den) + 2 * int(overhang)


def _centred(n: int, spacing: float, centre: float) -> np.ndarray:
    """n lattice coordinates of spacing ``spacing`` centred on ``centre``."""
    return centre + (np.arange(n) - 0.5 * (n - 1)) * spacing


def _layers_z(n: int, spacing: float, below: bool) -> np.ndarray:
    k = np.arange(n)
    return -(k + 0.5) * spacing if below else (k + 0.5) * spacing


def _block(xs, ys, zs) -> np.ndarray:
    # Order: x slowest, z fastest (column by column).
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


# ------------------------------------------------------------------------ builders


def werribee_bar(
    length: float = 0.25,
    width: float = 0.03,
    thickness: float = 0.016,
    spacing: float = 0.001,
    *,
    max_particles: int | None = None,
) -> Sample:
    """The Werribee clay bar of the bar tests (doc/werribee.md), as particle arrays.

    Args:
        length: bar length L along x [m] (paper: 0.25).
        width: bar width b along y [m] (paper: 0.03).
        thickness: bar thickness h along z [m] (paper: 0.008, 0.012 or 0.016).
        spacing: particle spacing dx [m] (paper: 0.0008 to 0.0014).
        max_particles: refuse to build more particles than this (default
            :data:`MAX_PARTICLES`).

    Returns:
        A :class:`Sample`: ``nx*ny*nz`` real particles on the cell centres of the
        footprint [0, L] x [0, b], base at z = 0, and
        ``floor(L/dx+6) x floor(b/dx+6) x 3`` virtual base particles (module docstring).

    Raises:
        ValueError: a non-positive, NaN or infinite dimension or spacing, a spacing
            larger than a dimension, or too many particles -- before anything is built.
    """
    length = _check_length("length", length)
    width = _check_length("width", width)
    thickness = _check_length("thickness", thickness)
    spacing = _check_length("spacing", spacing)
    _check_spacing_fits(spacing, thickness=thickness, width=width, length=length)

    nx, ny, nz = (grid_count(a, spacing) for a in (length, width, thickness))
    nbx, nby = boundary_count(length, spacing), boundary_count(width, spacing)
    nbz = BOUNDARY_LAYERS
    _check_count(nx * ny * nz + nbx * nby * nbz, max_particles)

    cx, cy = 0.5 * length, 0.5 * width
    real = _block(_centred(nx, spacing, cx), _centred(ny, spacing, cy), _layers_z(nz, spacing, below=False))
    virtual = _block(
        _centred(nbx, spacing, cx), _centred(nby, spacing, cy), _layers_z(nbz, spacing, below=True)
    )
    real_layer = np.tile(np.arange(nz), nx * ny)
    virtual_layer = np.tile(-1 - np.arange(nbz), nbx * nby)

    positions = np.vstack([real, virtual])
    is_virtual = np.zeros(len(positions), dtype=bool)
    is_virtual[len(real) :] = True
    footprint = (
        cx - 0.5 * nx * spacing,
        cx + 0.5 * nx * spacing,
        cy - 0.5 * ny * spacing,
        cy + 0.5 * ny * spacing,
    )
    return Sample(
        kind="bar",
        positions=positions,
        is_virtual=is_virtual,
        spacing=spacing,
        dims={"length": length, "width": width, "thickness": thickness},
        nx=nx,
        ny=ny,
        nz=nz,
        boundary_counts=(nbx, nby, nbz),
        layer=np.concatenate([real_layer, virtual_layer]).astype(np.int64),
        footprint=footprint,
    )


def disc(
    diameter: float = 0.064,
    thickness: float = 0.008,
    spacing: float = 0.001,
    *,
    max_particles: int | None = None,
) -> Sample:
    """The disc of the disc tests (Rodriguez et al. 2007), as particle arrays.

    The axis is the z axis through the origin, the base at z = 0. Real particles are the
    cell centres of a square lattice (``grid_count(D, dx)`` cells per side, centred on
    the axis) that lie inside the circle of radius D/2, on ``grid_count(H, dx)`` layers.
    Three virtual layers under the base hold the cell centres of the same lattice,
    extended, within radius D/2 + 3 dx (three spacings beyond the footprint).

    Args:
        diameter: disc diameter D [m] (paper: 0.064).
        thickness: disc thickness H [m] (paper: 0.004, 0.008 or 0.016).
        spacing: particle spacing dx [m].
        max_particles: refuse to build more particles than this (default
            :data:`MAX_PARTICLES`).

    Raises:
        ValueError: as :func:`werribee_bar`.
    """
    diameter = _check_length("diameter", diameter)
    thickness = _check_length("thickness", thickness)
    spacing = _check_length("spacing", spacing)
    _check_spacing_fits(spacing, thickness=thickness, diameter=diameter)

    n = grid_count(diameter, spacing)
    nz = grid_count(thickness, spacing)
    nb = n + 2 * BOUNDARY_LAYERS
    nbz = BOUNDARY_LAYERS
    radius = 0.5 * diameter
    estimate = math.ceil(math.pi * (0.5 * n + 1) ** 2) * nz + math.ceil(math.pi * (0.5 * nb + 1) ** 2) * nbz
    _check_count(estimate, max_particles)

    def cut(count, r_max, zs, layers):
        xy = _centred(count, spacing, 0.0)
        X, Y = np.meshgrid(xy, xy, indexing="ij")
        keep = X**2 + Y**2 <= r_max**2 * (1.0 + 1e-12)
        cols = np.column_stack([X[keep], Y[keep]])
        pos = np.column_stack([np.repeat(cols, len(zs), axis=0), np.tile(zs, len(cols))])
        return pos, np.tile(layers, len(cols))

    real, real_layer = cut(n, radius, _layers_z(nz, spacing, below=False), np.arange(nz))
    virtual, virtual_layer = cut(
        nb, radius + BOUNDARY_LAYERS * spacing, _layers_z(nbz, spacing, below=True), -1 - np.arange(nbz)
    )
    positions = np.vstack([real, virtual])
    is_virtual = np.zeros(len(positions), dtype=bool)
    is_virtual[len(real) :] = True
    half = 0.5 * n * spacing
    return Sample(
        kind="disc",
        positions=positions,
        is_virtual=is_virtual,
        spacing=spacing,
        dims={"diameter": diameter, "thickness": thickness},
        nx=n,
        ny=n,
        nz=nz,
        boundary_counts=(nb, nb, nbz),
        layer=np.concatenate([real_layer, virtual_layer]).astype(np.int64),
        footprint=(-half, half, -half, half),
    )
