"""Crack maps from particles: voxels of the particle spacing, the top-surface map, the
crack depth from the top in each column, the side view (:func:`crack_maps`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

#: Refuse voxel grids larger than this (a wrong spacing or units).
MAX_VOXELS = 50_000_000


def cracked_mask(cracked, threshold=None) -> np.ndarray:
    """Per-particle boolean crack indicator.

    Args:
        cracked: a boolean array (used as is), or a numeric field (damage, fracture
            count, crack opening) compared with ``threshold``.
        threshold: a particle is cracked where ``field > threshold``; default 0 (any
            damage, at least one fracture, any opening). Ignored for boolean input.
    """
    field = np.asarray(cracked)
    if field.dtype == bool:
        return field.copy()
    if not np.issubdtype(field.dtype, np.number):
        raise ValueError(f"cracked must be a boolean or numeric array, got dtype {field.dtype}")
    t = 0.0 if threshold is None else float(threshold)
    if not math.isfinite(t):
        raise ValueError(f"threshold must be finite, got {threshold!r}")
    with np.errstate(invalid="ignore"):
        return np.asarray(field > t)


def estimate_spacing(positions) -> float:
    """Median nearest-neighbour distance of the particle centres [m] (exact dx for a
    lattice; about the particle diameter for a dense packing)."""
    pos = np.asarray(positions, dtype=float)
    if len(pos) < 2:
        raise ValueError("need at least two particles to estimate the spacing; pass spacing=")
    dist, _ = cKDTree(pos).query(pos, k=2)
    dx = float(np.median(dist[:, 1]))
    if not dx > 0:
        raise ValueError("particles coincide; pass spacing= explicitly")
    return dx


# ------------------------------------------------------------------------- maps


@dataclass(eq=False)
class CrackMaps:
    """Crack maps at particle resolution. Lengths in metres.

    Attributes:
        spacing: pixel (voxel) size dx [m].
        origin: (x, y, z) of the centre of voxel (0, 0, 0) [m].
        inside: (nx, ny) bool, columns that belong to the sample.
        top: (nx, ny) bool, True where the top surface is cracked (False outside).
        top_value: (nx, ny) float, the colouring field (e.g. damage) at the top, NaN
            outside.
        top_opening: (nx, ny) float crack opening at the top [m], or None.
        top_height: (nx, ny) float height of the top surface [m], NaN outside.
        column_depth: (nx, ny) float, depth reached from the top by the crack in each
            column [m]; 0 where the top is intact or outside.
        side: (nx, nz) bool, True where any particle across the width is cracked.
        side_inside: (nx, nz) bool, voxel rows holding particles.
        side_fraction: (nx, nz) float, fraction of the occupied voxels across the width
            that are cracked (1 under a crack through the whole width), NaN where empty.
        side_value: (nx, nz) float, mean of the colouring field over the occupied
            voxels across the width (a voxel holds the maximum of its particles), NaN
            where empty.
        depth_profile: (nx,) float, the maximum column depth at each x [m].
        n_particles: number of particles binned.
    """

    spacing: float
    origin: tuple
    inside: np.ndarray
    top: np.ndarray
    top_value: np.ndarray
    top_opening: np.ndarray | None
    top_height: np.ndarray
    column_depth: np.ndarray
    side: np.ndarray
    side_inside: np.ndarray
    side_fraction: np.ndarray
    side_value: np.ndarray
    depth_profile: np.ndarray
    n_particles: int

    @property
    def shape(self) -> tuple:
        """(nx, ny) of the top map."""
        return self.top.shape

    @property
    def extent(self) -> tuple:
        """(xmin, xmax, ymin, ymax) of the top map's pixel edges [m]."""
        dx = self.spacing
        nx, ny = self.top.shape
        x0, y0 = self.origin[0] - dx / 2, self.origin[1] - dx / 2
        return (x0, x0 + nx * dx, y0, y0 + ny * dx)

    @property
    def side_extent(self) -> tuple:
        """(xmin, xmax, zmin, zmax) of the side map's pixel edges [m]."""
        dx = self.spacing
        nx, nz = self.side.shape
        x0, z0 = self.origin[0] - dx / 2, self.origin[2] - dx / 2
        return (x0, x0 + nx * dx, z0, z0 + nz * dx)

    def x_centres(self) -> np.ndarray:
        """x of the pixel centres along i [m]."""
        return self.origin[0] + self.spacing * np.arange(self.top.shape[0])

    def y_centres(self) -> np.ndarray:
        """y of the pixel centres along j [m]."""
        return self.origin[1] + self.spacing * np.arange(self.top.shape[1])


def _grid_axis(coords, dx, lo=None, hi=None):
    """Origin (first pixel centre) and pixel count along one axis."""
    if lo is None:
        lo_c = float(coords.min())
        n = int(np.floor((float(coords.max()) - lo_c) / dx + 0.5)) + 1
        return lo_c, n
    lo, hi = float(lo), float(hi)
    if not hi > lo:
        raise ValueError(f"footprint must have max > min, got ({lo!r}, {hi!r})")
    n = max(1, int(math.ceil((hi - lo) / dx - 1e-6)))
    return lo + 0.5 * dx, n


def crack_maps(
    positions,
    cracked,
    *,
    threshold=None,
    opening=None,
    value=None,
    spacing=None,
    footprint=None,
    include=None,
    top_layers=1,
) -> CrackMaps:
    """Top-surface and side crack maps from particles.

    Args:
        positions: (N, 3) particle centres [m]. Pass reference (initial) positions for
            a clean map: the binning assumes displacements below dx/2.
        cracked: (N,) boolean mask, or a numeric field with ``threshold`` (see
            :func:`cracked_mask`).
        threshold: crack threshold for a numeric ``cracked``.
        opening: optional (N,) crack opening [m]; the maps keep its maximum per voxel.
        value: optional (N,) field to colour the maps (e.g. damage); default the
            numeric ``cracked`` field, or the mask as 0/1.
        spacing: voxel size [m]; default :func:`estimate_spacing`.
        footprint: optional (xmin, xmax, ymin, ymax) [m] of a rectangular sample; every
            pixel in it is inside the sample. Default: the columns holding particles,
            holes filled (right for a disc). Particles beyond the footprint are put in
            the nearest edge pixel.
        include: optional (N,) bool, the particles to use (e.g. ``~is_virtual``).
        top_layers: a column is cracked at the top if any of its top ``top_layers``
            voxels is cracked (default 1: the highest particle only).

    Empty pixels inside the sample (a packing's gaps) take the values of the nearest
    occupied column.
    """
    pos, mask, value, opening = _particles(positions, cracked, threshold, opening, value, include)
    if int(top_layers) < 1:
        raise ValueError(f"top_layers must be >= 1, got {top_layers!r}")
    top_layers = int(top_layers)
    dx = estimate_spacing(pos) if spacing is None else float(spacing)
    if not (math.isfinite(dx) and dx > 0):
        raise ValueError(f"spacing must be a positive finite length in metres, got {spacing!r}")
    origin, shape = _voxel_grid(pos, dx, footprint)
    occ, crk, val, opn = _bin(pos, mask, value, opening, origin, shape, dx)
    top, top_val, top_opn, depth, top_h, has = _columns(occ, crk, val, opn, top_layers, dx, origin[2])
    inside = ndimage.binary_fill_holes(has) if footprint is None else np.ones(has.shape, dtype=bool)
    top, top_val, top_opn, depth, top_h = _fill_gaps(inside, has, top, top_val, top_opn, depth, top_h)
    side, side_inside, side_frac, side_val = _side_view(occ, crk, val)
    depth_profile = depth.max(axis=1) if shape[1] else np.zeros(shape[0])
    return CrackMaps(
        spacing=dx,
        origin=origin,
        inside=inside,
        top=top,
        top_value=top_val,
        top_opening=top_opn,
        top_height=top_h,
        column_depth=depth,
        side=side,
        side_inside=side_inside,
        side_fraction=side_frac,
        side_value=side_val,
        depth_profile=depth_profile,
        n_particles=len(pos),
    )


def _particles(positions, cracked, threshold, opening, value, include):
    """Step 1 of :func:`crack_maps`: the particles' arrays, checked, ``include``d only:
    positions (n, 3), crack mask, colouring value (default the numeric ``cracked``
    field, or the mask as 0/1), opening (or None)."""
    pos = np.asarray(positions, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"positions must be an (N, 3) array, got shape {pos.shape}")
    n = len(pos)
    mask = cracked_mask(cracked, threshold)
    if mask.shape != (n,):
        raise ValueError(f"cracked must have shape ({n},), got {mask.shape}")
    if value is None:
        field = np.asarray(cracked)
        value = field.astype(float) if field.dtype != bool else mask.astype(float)
    value = np.asarray(value, dtype=float)
    if value.shape != (n,):
        raise ValueError(f"value must have shape ({n},), got {value.shape}")
    if opening is not None:
        opening = np.asarray(opening, dtype=float)
        if opening.shape != (n,):
            raise ValueError(f"opening must have shape ({n},), got {opening.shape}")
    if include is not None:
        include = np.asarray(include, dtype=bool)
        if include.shape != (n,):
            raise ValueError(f"include must have shape ({n},), got {include.shape}")
        pos, mask, value = pos[include], mask[include], value[include]
        opening = None if opening is None else opening[include]
    if len(pos) == 0:
        raise ValueError("no particles to map")
    if not np.all(np.isfinite(pos)):
        raise ValueError("positions contain NaN or inf")
    return pos, mask, value, opening


def _voxel_grid(pos, dx, footprint):
    """Step 2: the voxel grid -- centre of voxel (0, 0, 0) [m] and (nx, ny, nz); x and y
    over the footprint if given, else over the particles; z over the particles."""
    if footprint is None:
        x0, nx = _grid_axis(pos[:, 0], dx)
        y0, ny = _grid_axis(pos[:, 1], dx)
    else:
        xmin, xmax, ymin, ymax = footprint
        x0, nx = _grid_axis(pos[:, 0], dx, xmin, xmax)
        y0, ny = _grid_axis(pos[:, 1], dx, ymin, ymax)
    z0, nz = _grid_axis(pos[:, 2], dx)
    if nx * ny * nz > MAX_VOXELS:
        raise ValueError(
            f"the voxel grid would be {nx}x{ny}x{nz}; spacing={dx!r} m looks too small "
            "for these positions (lengths are in metres)"
        )
    return (x0, y0, z0), (nx, ny, nz)


def _bin(pos, mask, value, opening, origin, shape, dx):
    """Step 3: the particles in their voxels (nearest voxel centre; those beyond the
    grid in its edge voxels): occupied, cracked, the largest value and opening of
    each voxel (-inf where none) as (nx, ny, nz) arrays (opening None if not given)."""
    nx, ny, nz = shape
    idx = np.floor((pos - np.array(origin)) / dx + 0.5).astype(np.int64)
    np.clip(idx, 0, np.array([nx - 1, ny - 1, nz - 1]), out=idx)
    flat = np.ravel_multi_index(idx.T, shape)
    size = nx * ny * nz
    occ = np.zeros(size, dtype=bool)
    occ[flat] = True
    crk = np.zeros(size, dtype=bool)
    crk[flat[mask]] = True
    val = np.full(size, -np.inf)
    np.maximum.at(val, flat, np.where(np.isfinite(value), value, -np.inf))
    opn = None
    if opening is not None:
        opn = np.full(size, -np.inf)
        np.maximum.at(opn, flat, np.where(np.isfinite(opening), opening, -np.inf))
        opn = opn.reshape(shape)
    return occ.reshape(shape), crk.reshape(shape), val.reshape(shape), opn


def _columns(occ, crk, val, opn, top_layers, dx, z0):
    """Step 4: each column of voxels read from its top down. Returns the top map
    (cracked at the top), the largest value and opening over the top band, the crack
    depth from the top [m], the height of the top surface [m] (NaN where empty), and
    the columns holding particles.

    The crack's run starts at the first cracked voxel within the top band of
    ``top_layers`` voxels; below it, empty voxels (a packing's gaps) are passed over
    and the first intact particle ends the run."""
    nx, ny, nz = occ.shape
    has = occ.any(axis=2)
    # Highest occupied voxel of each column (-1 where empty).
    ktop = np.where(has, nz - 1 - np.argmax(occ[:, :, ::-1], axis=2), -1)
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    top_val = np.full((nx, ny), -np.inf)
    top_opn = None if opn is None else np.full((nx, ny), -np.inf)
    alive = has.copy()
    started = np.zeros((nx, ny), dtype=bool)
    klow = np.full((nx, ny), -1)
    for d in range(nz):
        k = ktop - d
        ok = alive & (k >= 0)
        if not ok.any():
            break
        kk = np.where(ok, k, 0)
        c = crk[ii, jj, kk] & ok
        o = occ[ii, jj, kk] & ok
        if d < top_layers:
            started |= c
            top_val = np.where(o, np.maximum(top_val, val[ii, jj, kk]), top_val)
            if top_opn is not None:
                top_opn = np.where(o, np.maximum(top_opn, opn[ii, jj, kk]), top_opn)
        klow = np.where(c & started, k, klow)
        alive &= ~(o & ~c & started)
        if d >= top_layers - 1:
            alive &= started
    depth = np.where(klow >= 0, (ktop - klow + 1) * dx, 0.0)
    top_h = np.where(has, z0 + (ktop + 0.5) * dx, np.nan)
    return started, top_val, top_opn, depth, top_h, has


def _fill_gaps(inside, has, top, top_val, top_opn, depth, top_h):
    """Step 5: empty pixels inside the sample (a packing's gaps) take the values of the
    nearest occupied column; outside the sample: not cracked, depth 0, NaN values."""
    gaps = inside & ~has
    if gaps.any():
        _, (gi, gj) = ndimage.distance_transform_edt(~has, return_indices=True)
        for arr in (top, top_val, depth, top_h) + ((top_opn,) if top_opn is not None else ()):
            arr[gaps] = arr[gi[gaps], gj[gaps]]
    top &= inside
    depth = np.where(top, depth, 0.0)
    top_val = np.where(inside & np.isfinite(top_val), top_val, np.nan)
    if top_opn is not None:
        top_opn = np.where(inside & np.isfinite(top_opn), top_opn, np.nan)
    top_h = np.where(inside, top_h, np.nan)
    return top, top_val, top_opn, depth, top_h


def _side_view(occ, crk, val):
    """Step 6: the side view across the width -- cracked anywhere, occupied, the
    cracked fraction of the occupied voxels and the mean value over them ((nx, nz),
    NaN where empty)."""
    side = crk.any(axis=1)
    side_inside = occ.any(axis=1)
    n_occ = occ.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        side_frac = np.where(side_inside, crk.sum(axis=1) / n_occ, np.nan)
        finite = occ & np.isfinite(val)
        side_val = np.where(
            finite.any(axis=1), np.where(finite, val, 0.0).sum(axis=1) / finite.sum(axis=1), np.nan
        )
    return side, side_inside, side_frac, side_val


def maps_for_sample(sample, cracked, **kwargs) -> CrackMaps:
    """:func:`crack_maps` for a :class:`hmsph.samples.Sample`: real particles only, the
    sample's spacing, and for a bar its rectangular footprint. ``cracked`` (and
    ``opening``/``value`` if given) may cover all particles or the real ones only."""
    real = ~np.asarray(sample.is_virtual)
    n_all, n_real = len(real), int(real.sum())
    pos = np.asarray(sample.positions)
    arrays = {k: kwargs.pop(k) for k in ("opening", "value") if kwargs.get(k) is not None}
    arrays["cracked"] = cracked
    for key, arr in arrays.items():
        arr = np.asarray(arr)
        if arr.shape == (n_all,):
            arrays[key] = arr[real]
        elif arr.shape != (n_real,):
            raise ValueError(
                f"{key} must have {n_all} (all) or {n_real} (real) entries, " f"got shape {arr.shape}"
            )
    kwargs.setdefault("spacing", sample.spacing)
    if sample.kind == "bar":
        kwargs.setdefault("footprint", sample.footprint)
    cracked = arrays.pop("cracked")
    return crack_maps(pos[real], cracked, **arrays, **kwargs)


def top_crack_map(positions, cracked, **kwargs):
    """The top-surface crack map: ``(top, inside)`` boolean (nx, ny) images
    (keywords as :func:`crack_maps`)."""
    maps = crack_maps(positions, cracked, **kwargs)
    return maps.top, maps.inside


def side_crack_map(positions, cracked, **kwargs):
    """The side view: ``(side, depth_profile)``, a boolean (nx, nz) image (cracked
    anywhere across the width) and the crack depth from the top at each x [m]
    (keywords as :func:`crack_maps`)."""
    maps = crack_maps(positions, cracked, **kwargs)
    return maps.side, maps.depth_profile
