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
    "mirror_indices",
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

    def mirror_indices(self) -> np.ndarray:
        """(N,) index of the real particle each virtual particle mirrors across the base
        plane z = 0 (:func:`mirror_indices`), -1 for real particles and for virtual ones
        with no real particle at their reflection (beyond the footprint, or under a sample
        thinner than the base)."""
        return mirror_indices(self.positions, self.is_virtual, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), self.spacing)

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


def mirror_indices(positions, is_virtual, point, normal, spacing, tolerance=0.75) -> np.ndarray:
    """For each virtual particle, the real particle nearest to its reflection in the plane
    through ``point`` with normal ``normal``, if that one lies within ``tolerance`` x
    ``spacing`` of the reflection; -1 otherwise, and for real particles. (N,) int64.

    This is the particle whose stress a virtual particle of a rigid, rough wall takes
    (FracturingSphState.mirror). The tolerance accepts the half-spacing offset of the base
    columns when the real and virtual counts differ in parity (module docstring), and
    refuses a reflection that falls a whole spacing off the real lattice.
    """
    from scipy.spatial import cKDTree

    x = np.asarray(positions, dtype=float)
    virt = np.asarray(is_virtual, dtype=bool)
    if x.ndim != 2 or x.shape[1] != 3 or virt.shape != (len(x),):
        raise ValueError("positions must be N x 3 and is_virtual N booleans")
    n = np.asarray(normal, dtype=float)
    if n.shape != (3,) or not np.all(np.isfinite(n)) or not np.linalg.norm(n) > 0:
        raise ValueError(f"normal must be a non-zero 3-vector, got {normal!r}")
    n = n / np.linalg.norm(n)
    p0 = np.asarray(point, dtype=float)
    if p0.shape != (3,) or not np.all(np.isfinite(p0)):
        raise ValueError(f"point must be 3 finite numbers, got {point!r}")
    dx = _check_length("spacing", spacing)
    out = np.full(len(x), -1, dtype=np.int64)
    real_idx = np.flatnonzero(~virt)
    virt_idx = np.flatnonzero(virt)
    if len(real_idx) == 0 or len(virt_idx) == 0:
        return out
    xv = x[virt_idx]
    reflected = xv - 2.0 * ((xv - p0) @ n)[:, None] * n[None, :]
    dist, k = cKDTree(x[real_idx]).query(reflected)
    ok = dist <= tolerance * dx
    out[virt_idx[ok]] = real_idx[k[ok]]
    return out


def _check_angle(value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise ValueError(f"lattice_angle must be a finite angle in degrees, got {value!r}")
    return float(value)


def _turned_columns(angle, spacing, centre, box):
    """(x, y) of the points of a square lattice of spacing ``spacing``, turned by ``angle``
    degrees about ``centre`` (a point of the lattice's cell-centre grid at angle 0), that
    lie strictly inside ``box`` = (xmin, xmax, ymin, ymax)."""
    xmin, xmax, ymin, ymax = box
    reach = math.hypot(xmax - xmin, ymax - ymin)
    n = int(math.ceil(reach / spacing)) + 2
    u = (np.arange(-n, n + 1) + 0.5) * spacing
    U, V = np.meshgrid(u, u, indexing="ij")
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    X, Y = centre[0] + c * U - s * V, centre[1] + s * U + c * V
    keep = (X > xmin) & (X < xmax) & (Y > ymin) & (Y < ymax)
    order = np.lexsort((Y[keep], X[keep]))
    return np.column_stack([X[keep][order], Y[keep][order]])


def _stack_layers(cols, zs, layers):
    """Every column (x, y) at every height of zs, column by column; and their layers."""
    pos = np.column_stack([np.repeat(cols, len(zs), axis=0), np.tile(zs, len(cols))])
    return pos, np.tile(layers, len(cols))


# ------------------------------------------------------------------------ builders


def werribee_bar(
    length: float = 0.25,
    width: float = 0.03,
    thickness: float = 0.016,
    spacing: float = 0.001,
    *,
    lattice_angle: float = 0.0,
    max_particles: int | None = None,
) -> Sample:
    """The Werribee clay bar of the bar tests (doc/werribee.md), as particle arrays.

    Args:
        length: bar length L along x [m] (paper: 0.25).
        width: bar width b along y [m] (paper: 0.03).
        thickness: bar thickness h along z [m] (paper: 0.008, 0.012 or 0.016).
        spacing: particle spacing dx [m] (paper: 0.0008 to 0.0014).
        lattice_angle: angle [degrees] by which the particle lattice is turned about the
            vertical axis through the footprint's centre, the outline unchanged (a test of
            how much the lattice steers the cracks). 0: the lattice of the paper's counts.
            Otherwise the real particles are the points of the turned lattice (layers as
            at 0) whose centres lie inside the footprint, and the base those within three
            spacings of it, so the counts are close to, not equal to, those at 0.
        max_particles: refuse to build more particles than this (default
            :data:`MAX_PARTICLES`).

    Returns:
        A :class:`Sample`: ``nx*ny*nz`` real particles on the cell centres of the
        footprint [0, L] x [0, b], base at z = 0, and
        ``floor(L/dx+6) x floor(b/dx+6) x 3`` virtual base particles (module docstring);
        with a lattice angle, the turned lattice's points instead.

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

    angle = _check_angle(lattice_angle)
    cx, cy = 0.5 * length, 0.5 * width
    if angle == 0.0:
        real = _block(
            _centred(nx, spacing, cx), _centred(ny, spacing, cy), _layers_z(nz, spacing, below=False)
        )
        virtual = _block(
            _centred(nbx, spacing, cx), _centred(nby, spacing, cy), _layers_z(nbz, spacing, below=True)
        )
        real_layer = np.tile(np.arange(nz), nx * ny)
        virtual_layer = np.tile(-1 - np.arange(nbz), nbx * nby)
    else:
        margin = BOUNDARY_LAYERS * spacing
        real_cols = _turned_columns(angle, spacing, (cx, cy), (0.0, length, 0.0, width))
        virtual_cols = _turned_columns(
            angle, spacing, (cx, cy), (-margin, length + margin, -margin, width + margin)
        )
        real, real_layer = _stack_layers(real_cols, _layers_z(nz, spacing, below=False), np.arange(nz))
        virtual, virtual_layer = _stack_layers(
            virtual_cols, _layers_z(nbz, spacing, below=True), -1 - np.arange(nbz)
        )
        _check_count(len(real) + len(virtual), max_particles)

    positions = np.vstack([real, virtual])
    is_virtual = np.zeros(len(positions), dtype=bool)
    is_virtual[len(real) :] = True
    footprint = (
        (cx - 0.5 * nx * spacing, cx + 0.5 * nx * spacing, cy - 0.5 * ny * spacing, cy + 0.5 * ny * spacing)
        if angle == 0.0
        else (0.0, length, 0.0, width)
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
    lattice_angle: float = 0.0,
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
        lattice_angle: angle [degrees] by which the lattice is turned about the disc's
            axis (the counts stay; the lattice axes are then at this angle to x and y).
        max_particles: refuse to build more particles than this (default
            :data:`MAX_PARTICLES`).

    Raises:
        ValueError: as :func:`werribee_bar`.
    """
    diameter = _check_length("diameter", diameter)
    thickness = _check_length("thickness", thickness)
    angle = _check_angle(lattice_angle)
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
        if angle != 0.0:
            c, sn = math.cos(math.radians(angle)), math.sin(math.radians(angle))
            X, Y = c * X - sn * Y, sn * X + c * Y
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
