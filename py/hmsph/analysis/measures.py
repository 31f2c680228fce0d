"""CIAS-style measures of a crack map: crack intensity factor, length, width, segments,
nodes, clods, depths; for bars, the transverse cracks and their spacing."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy import ndimage

from .maps import CrackMaps, crack_maps
from skimage.measure import regionprops

from .skeleton import _EIGHT, components, skeleton_graph, skeletonize


def count_clods(top, inside, *, min_pixels=1):
    """Clods: connected regions of intact pixels, 4-connected (so a diagonal,
    8-connected crack line separates them). Returns (count, areas in pixels) of the
    regions with at least ``min_pixels`` pixels."""
    intact = np.asarray(inside, dtype=bool) & ~np.asarray(top, dtype=bool)
    labels, n = components(intact, connectivity=1)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)[1:]
    sizes = sizes[sizes >= min_pixels]
    return int(len(sizes)), sizes


def _bar_axis(inside, bar_axis):
    if bar_axis is None:
        return None
    if bar_axis == "auto":
        ii, jj = np.nonzero(inside)
        if len(ii) == 0:
            return None
        ex, ey = np.ptp(ii) + 1, np.ptp(jj) + 1
        if max(ex, ey) < 2 * min(ex, ey):
            return None  # not elongated: no transverse-crack measures
        return 0 if ex >= ey else 1
    if bar_axis not in (0, 1):
        raise ValueError(f"bar_axis must be 0, 1, 'auto' or None, got {bar_axis!r}")
    return bar_axis


def _run_lengths(img: np.ndarray, axis: int) -> np.ndarray:
    """Length of the run of True pixels along image ``axis`` that each pixel belongs
    to (0 where False)."""
    a = np.moveaxis(np.asarray(img, dtype=bool), axis, -1)
    m, n = a.shape
    if a.size == 0:
        return np.zeros(np.moveaxis(a, -1, axis).shape, dtype=int)
    start = a & ~np.concatenate([np.zeros((m, 1), dtype=bool), a[:, :-1]], axis=1)
    rid = np.where(a, np.cumsum(start.ravel()).reshape(m, n), 0)
    lengths = np.where(a, np.bincount(rid.ravel())[rid], 0)
    return np.moveaxis(lengths, -1, axis)


def _transverse_oriented(top: np.ndarray, axis: int) -> np.ndarray:
    """The crack pixels that run across the bar: those whose run of crack pixels along
    the bar is not longer than their run across it. A longitudinal crack (and the
    pixels where it crosses a transverse one) drops out; transverse, kinked, wide and
    45-degree cracks stay."""
    along = _run_lengths(top, axis)
    across = _run_lengths(top, 1 - axis)
    return top & (along <= across)


#: Transverse-crack rules of :func:`transverse_cracks`.
TRANSVERSE_RULES = ("oriented", "components")


def transverse_cracks(maps: CrackMaps, *, axis=0, min_span=0.8, rule="oriented", max_offset=3) -> list:
    """Transverse cracks of a bar whose length lies along image axis ``axis``.

    Span: the fraction of the width's pixel rows (rows across the bar that hold inside
    pixels) in which a set of crack pixels has a pixel.

    ``rule="oriented"`` (default; doc/analysis.md, "Transverse cracks"): a transverse
    crack is a connected crack path across ``min_span`` of the width within a narrow
    band of columns:

    1. the crack pixels whose run of crack pixels along the bar is longer than their
       run across it (longitudinal cracks, and where they cross transverse ones) are
       set aside (:func:`_transverse_oriented`);
    2. pieces: 8-connected components of the other crack pixels spanning at least
       ``min(0.2, min_span)`` (smaller ones are noise);
    3. groups: pieces whose column intervals along the bar overlap;
    4. a group is a transverse crack if the full top map restricted to its columns has
       an 8-connected component spanning ``min_span``; that component is reported;
    5. neighbouring groups that do not cross on their own, at most ``max_offset``
       columns apart, are tried together (the halves of a crack offset where a
       longitudinal crack cuts it);
    6. a crossing group holds several cracks when it has minimal crossing sub-bands
       (no smaller band inside them crosses) with a column between them that is not
       cracked across (cracked fraction below ``min_span``): cracks side by side
       joined by a blob or a short bridge. It is cut at the least cracked such column.

    So k transverse cracks joined by a longitudinal crack count k, a crack two pixels
    wide counts once, and a line of pixels with gaps (no connected path across) counts
    zero.

    ``rule="components"``: the earlier rule, an 8-connected component of the whole top
    map spanning ``min_span``; cracks joined by a longitudinal crack count once.

    Each crack is reported with its position along the bar (mean coordinate of its
    pixels, [m]), ``band`` (first and last pixel centre along the bar [m]), span
    fraction, area [m^2], mean width along the bar (area / (rows covered * dx), [m])
    and maximum and mean depth from the top [m]. Sorted by position.
    """
    if not 0 < min_span <= 1:
        raise ValueError(f"min_span must be in (0, 1], got {min_span!r}")
    if rule not in TRANSVERSE_RULES:
        raise ValueError(f"rule must be one of {TRANSVERSE_RULES}, got {rule!r}")
    if isinstance(max_offset, bool) or not isinstance(max_offset, (int, np.integer)) or max_offset < 0:
        raise ValueError(f"max_offset must be an integer >= 0, got {max_offset!r}")
    bar = _BarView(maps, axis, min_span)
    if bar.rows_total == 0 or not maps.top.any():
        return []
    if rule == "components":
        cracks = _spanning_components(bar)
    else:
        cracks = [
            c
            for lo, hi in _crossing_bands(bar, _groups(_piece_intervals(bar)), max_offset)
            for c in _split(bar, lo, hi)
            if c is not None
        ]
    return sorted((bar.describe(c) for c in cracks), key=lambda c: c["position"])


class _BarView:
    """The top map of a bar seen along its length (image axis ``axis``): the rows
    across the bar that hold inside pixels, the pixel coordinates along it [m], the
    map as ``[along, across]`` and its cracked fraction per column."""

    def __init__(self, maps: CrackMaps, axis: int, min_span: float):
        self.maps, self.axis, self.min_span = maps, axis, min_span
        self.rows_total = int(np.count_nonzero(maps.inside.any(axis=axis)))
        self.coords = maps.origin[axis] + maps.spacing * np.arange(maps.top.shape[axis])
        self.img = np.moveaxis(maps.top, axis, 0)  # [along, across]
        if self.rows_total:
            self.cracked_fraction = self.img.sum(axis=1) / self.rows_total

    def span(self, comp) -> float:
        """The fraction of the width's rows in which ``comp`` (a boolean image) has a
        pixel."""
        return int(np.count_nonzero(comp.any(axis=self.axis))) / self.rows_total

    def describe(self, comp) -> dict:
        """A crack's entry: position, band, span, area, width, depths."""
        dx = self.maps.spacing
        rows = int(np.count_nonzero(comp.any(axis=self.axis)))
        along = np.nonzero(comp)[self.axis]
        depth = self.maps.column_depth[comp]
        return {
            "position": float(self.coords[along].mean()),
            "angle_deg": crack_angle(comp, self.axis),
            "band": [float(self.coords[along.min()]), float(self.coords[along.max()])],
            "span": float(rows / self.rows_total),
            "area": float(comp.sum() * dx * dx),
            "width": float(comp.sum() / rows * dx),
            "depth_max": float(depth.max()),
            "depth_mean": float(depth.mean()),
        }

    def crossing(self, lo: int, hi: int):
        """Step 4: the 8-connected component of the whole top map restricted to the
        columns [lo, hi] with the most rows, if it spans ``min_span`` of the width (a
        boolean image of the map's shape), else None."""
        blab, bn = components(self.img[lo : hi + 1])
        if bn == 0:
            return None
        rows = np.zeros(bn + 1, dtype=int)
        for region in regionprops(blab):  # rows across the bar each component has
            rows[region.label] = np.unique(region.coords[:, 1]).size
        lab = int(np.argmax(rows))
        if rows[lab] / self.rows_total + 1e-12 < self.min_span:
            return None
        comp = np.zeros(self.img.shape, dtype=bool)
        comp[lo : hi + 1] = blab == lab
        return np.moveaxis(comp, 0, self.axis)


def crack_angle(comp, axis: int) -> float:
    """The angle [degrees] of a transverse crack (a boolean image) from the direction
    across the bar, whose length lies along image ``axis``: the slope of the least-squares
    line of the pixels' coordinate along the bar against their coordinate across it, in
    (-90, 90); 0 for a crack straight across, positive when it advances along the bar
    while crossing it."""
    ij = np.nonzero(comp)
    along, across = ij[axis].astype(float), ij[1 - axis].astype(float)
    a = across - across.mean()
    if not np.any(a):
        return 0.0
    slope = float(np.dot(a, along - along.mean()) / np.dot(a, a))
    return math.degrees(math.atan(slope))


def orientation_histogram(skel, *, bins=12, radius=2, reference_deg=0.0):
    """The orientations of a crack skeleton (boolean image): for every skeleton pixel, the
    principal direction of the skeleton pixels within ``radius`` pixels (a (2r+1)^2
    window), as an angle in [0, 180) degrees from image axis 0 towards axis 1, less
    ``reference_deg`` (the lattice's angle, so that 0 and 90 are its axes). Pixels whose
    window is not elongated (a junction, an isolated pixel: the two principal spreads
    within a factor 2) are left out.

    Returns ``counts`` (pixels per bin of 180/bins degrees, the first bin centred on 0),
    ``edges_deg`` and ``axis_fraction``: the fraction of the counted pixels within
    22.5/2 degrees of a lattice axis or diagonal (0, 45, 90, 135), which is 0.5 for
    orientations with no preference."""
    skel = np.asarray(skel, dtype=bool)
    pts = np.argwhere(skel)
    width = 180.0 / bins
    counts = np.zeros(bins, dtype=int)
    angles = []
    for i, j in pts:
        lo_i, lo_j = max(i - radius, 0), max(j - radius, 0)
        w = np.argwhere(skel[lo_i : i + radius + 1, lo_j : j + radius + 1]).astype(float)
        if len(w) < 3:
            continue
        w -= w.mean(axis=0)
        evals, evecs = np.linalg.eigh(w.T @ w)
        if evals[1] < 4.0 * max(evals[0], 1e-12):
            continue
        v = evecs[:, 1]
        angles.append((math.degrees(math.atan2(v[1], v[0])) - reference_deg) % 180.0)
    a = np.array(angles)
    if len(a):
        counts = np.bincount(((a + width / 2) // width).astype(int) % bins, minlength=bins)
        near = np.minimum(a % 45.0, 45.0 - a % 45.0) <= 45.0 / 4
        axis_fraction = float(near.mean())
    else:
        axis_fraction = None
    edges = [(k - 0.5) * width for k in range(bins + 1)]
    return {"counts": [int(c) for c in counts], "edges_deg": edges, "axis_fraction": axis_fraction}


def _spanning_components(bar: _BarView) -> list:
    """``rule="components"``: the 8-connected components of the whole top map that
    span ``min_span`` of the width, in label order."""
    labels, n = components(bar.maps.top)
    comps = (labels == lab for lab in range(1, n + 1))
    return [comp for comp in comps if bar.span(comp) + 1e-12 >= bar.min_span]


def _piece_intervals(bar: _BarView) -> list:
    """Steps 1-2: the column intervals (first, last) along the bar of the pieces of
    crack running across it -- 8-connected components of the oriented crack pixels
    (:func:`_transverse_oriented`) spanning at least ``min(0.2, min_span)``."""
    labels, _ = components(_transverse_oriented(bar.maps.top, bar.axis))
    piece_span = min(0.2, bar.min_span)
    intervals = []
    for region in regionprops(labels):
        rows = np.unique(region.coords[:, 1 - bar.axis]).size  # rows across the bar it covers
        if rows / bar.rows_total + 1e-12 >= piece_span:
            along = region.coords[:, bar.axis]
            intervals.append((int(along.min()), int(along.max())))
    return intervals


def _groups(intervals) -> list:
    """Step 3: the pieces whose column intervals overlap, merged: [lo, hi] lists."""
    groups = []
    for lo, hi in sorted(intervals):
        if groups and lo <= groups[-1][1]:
            groups[-1][1] = max(groups[-1][1], hi)
        else:
            groups.append([lo, hi])
    return groups


def _crossing_bands(bar: _BarView, groups, max_offset) -> list:
    """Steps 4-5: the bands of columns holding a connected path across the width: the
    groups that cross on their own, and neighbouring groups that do not (pieces of
    one crack offset where a longitudinal crack cuts it), joined when at most
    ``max_offset`` columns apart and crossing together."""
    bands, pending = [], None
    for lo, hi in groups:
        if bar.crossing(lo, hi) is not None:
            bands.append((lo, hi))
            pending = None
        elif pending is not None and lo - pending[1] - 1 <= max_offset:
            if bar.crossing(pending[0], hi) is not None:
                bands.append((pending[0], hi))
                pending = None
            else:
                pending = [pending[0], hi]
        else:
            pending = [lo, hi]
    return bands


def _split(bar: _BarView, lo: int, hi: int) -> list:
    """Step 6: the cracks of a crossing band [lo, hi]. It may hold several side by
    side (joined by a blob or a short bridge): its minimal crossing sub-bands (no
    smaller band inside crosses) are picked from the left, each separated from the
    last one picked by a column that is not cracked across (cracked fraction below
    min_span); the band is cut at the least cracked such column between two picked
    sub-bands. Returns the cracks' images (None for a part that does not cross)."""
    minimal = []
    for b in range(lo, hi + 1):
        a = b
        while a >= lo and bar.crossing(a, b) is None:
            a -= 1
        if a >= lo and (a == b or bar.crossing(a, b - 1) is None):
            minimal.append((a, b))
    frac = bar.cracked_fraction
    picked = []
    for a, b in minimal:  # sorted by their right end
        if not picked or (frac[picked[-1][1] + 1 : a] + 1e-12 < bar.min_span).any():
            picked.append((a, b))
    if len(picked) < 2:
        return [bar.crossing(lo, hi)]
    cuts = [p[1] + 1 + int(np.argmin(frac[p[1] + 1 : q[0]])) for p, q in zip(picked, picked[1:])]
    edges = [lo - 1] + cuts + [hi + 1]
    return [bar.crossing(x + 1, y - 1) for x, y in zip(edges, edges[1:])]


# ------------------------------------------------------------------- measures


def crack_measures(
    maps: CrackMaps,
    *,
    bar_axis="auto",
    min_span=0.8,
    spur_length=2,
    min_clod_pixels=1,
    close_gaps=0,
    transverse_rule="oriented",
    lattice_angle=0.0,
) -> dict:
    """CIAS-style measures of a :class:`CrackMaps` (definitions in doc/analysis.md).

    Args:
        maps: from :func:`crack_maps`.
        bar_axis: image axis along the bar (0 = x, 1 = y) for the transverse-crack
            measures; ``"auto"``: the longer axis of the sample if it is at least twice
            the shorter, else none; ``None``: none.
        min_span: fraction of the width a transverse crack must span.
        transverse_rule: how transverse cracks are told apart (:func:`transverse_cracks`):
            ``"oriented"`` (default) counts the cracks across the bar even when a
            longitudinal crack joins them; ``"components"`` counts connected
            components of the whole map (the rule before).
        spur_length: skeleton end branches of at most this many pixels hanging off a
            junction are removed before counting (thinning artefacts); 0 keeps all.
        min_clod_pixels: clods smaller than this many pixels are not counted.
        close_gaps: morphological closing (3x3, this many iterations) of the top map
            before measuring, to bridge one-pixel gaps in cracks mapped from an
            irregular packing (like CIAS's crack bridging); 0 (default) measures the
            map as it is. The closed map is used for every measure.
        lattice_angle: angle of the particle lattice from image axis 0 [degrees]: the
            skeleton's orientation histogram (``orientation``,
            :func:`orientation_histogram`) is taken from it.

    Returns:
        A dict of plain floats, ints, lists and None (JSON-ready). Lengths in m, areas
        in m^2. Undefined values (e.g. the spacing of fewer than two cracks) are None.
    """
    if int(close_gaps) < 0:
        raise ValueError(f"close_gaps must be >= 0, got {close_gaps!r}")
    if transverse_rule not in TRANSVERSE_RULES:
        raise ValueError(f"transverse_rule must be one of {TRANSVERSE_RULES}, got {transverse_rule!r}")
    if close_gaps:
        maps = _closed(maps, int(close_gaps))
    out = _map_measures(maps, spur_length, min_clod_pixels)
    out["orientation"] = orientation_histogram(
        skeletonize(maps.top, maps.inside), reference_deg=lattice_angle
    )
    axis = _bar_axis(maps.inside, bar_axis)
    out["bar_axis"] = axis
    out.update(_bar_measures(maps, axis, min_span, transverse_rule))
    out["parameters"] = {
        "min_span": float(min_span),
        "transverse_rule": str(transverse_rule),
        "spur_length": int(spur_length),
        "min_clod_pixels": int(min_clod_pixels),
        "close_gaps": int(close_gaps),
        "lattice_angle_deg": float(lattice_angle),
        "crack_connectivity": 8,
        "clod_connectivity": 4,
    }
    return out


def _closed(maps: CrackMaps, iterations: int) -> CrackMaps:
    """The maps with the top map closed (3x3, ``iterations`` times; the image reflected
    at its edges first), inside the sample; the column depths kept where it is
    cracked."""
    padded = np.pad(maps.top, iterations, mode="reflect")
    closed = ndimage.binary_closing(padded, structure=_EIGHT, iterations=iterations)
    c = iterations
    top = closed[c:-c, c:-c] & maps.inside
    return replace(maps, top=top, column_depth=np.where(top, maps.column_depth, 0.0))


def _map_measures(maps: CrackMaps, spur_length, min_clod_pixels) -> dict:
    """The measures of the top map as an image: areas, crack intensity factor, the
    skeleton's length, segments and nodes, clods, depths, openings."""
    dx = maps.spacing
    px = dx * dx
    top, inside = maps.top, maps.inside
    n_inside = int(inside.sum())
    n_crack = int(top.sum())
    skel = skeletonize(top, inside)
    graph = skeleton_graph(skel, inside, dx, image=top, spur_length=spur_length)
    length = graph["length"]
    n_clods, clod_sizes = count_clods(top, inside, min_pixels=min_clod_pixels)
    depth = maps.column_depth[top]
    out = {
        "spacing_m": float(dx),
        "image_shape": [int(s) for s in top.shape],
        "n_particles": int(maps.n_particles),
        "total_area_m2": n_inside * px,
        "crack_area_m2": n_crack * px,
        "crack_intensity_factor": n_crack / n_inside if n_inside else 0.0,
        "n_crack_pixels": n_crack,
        "total_crack_length_m": length,
        "mean_crack_width_m": (n_crack * px / length) if length > 0 else 0.0,
        "n_segments": graph["n_segments"],
        "mean_segment_length_m": (length / graph["n_segments"]) if graph["n_segments"] else 0.0,
        "n_nodes": graph["n_nodes"],
        "n_junctions": graph["n_junctions"],
        "n_ends": graph["n_ends"],
        "n_boundary_ends": graph["n_boundary_ends"],
        "junction_degrees": graph["junction_degrees"],
        "n_clods": n_clods,
        "mean_clod_area_m2": float(clod_sizes.mean() * px) if n_clods else 0.0,
        "crack_depth_max_m": float(depth.max()) if n_crack else 0.0,
        "crack_depth_mean_m": float(depth.mean()) if n_crack else 0.0,
        "mean_opening_m": None,
        "max_opening_m": None,
    }
    if maps.top_opening is not None and n_crack:
        o = maps.top_opening[top]
        o = o[np.isfinite(o)]
        if len(o):
            out["mean_opening_m"] = float(o.mean())
            out["max_opening_m"] = float(o.max())
    return out


def _bar_measures(maps: CrackMaps, axis, min_span, rule) -> dict:
    """The transverse cracks of a bar along image ``axis`` (all None when ``axis`` is
    None): count, positions, spacings, the bar's length, the cracks."""
    if axis is None:
        return {
            "n_transverse_cracks": None,
            "transverse_angle_mean_deg": None,
            "transverse_angle_signed_mean_deg": None,
            "transverse_angle_max_deg": None,
            "transverse_crack_positions_m": None,
            "transverse_spacing_mean_m": None,
            "transverse_spacing_ends_m": None,
            "bar_length_m": None,
            "transverse_cracks": None,
        }
    cracks = transverse_cracks(maps, axis=axis, min_span=min_span, rule=rule)
    cols = np.nonzero(maps.inside.any(axis=1 - axis))[0]
    bar_length = float((cols.max() - cols.min() + 1) * maps.spacing) if len(cols) else 0.0
    positions = [c["position"] for c in cracks]
    angles = [abs(c["angle_deg"]) for c in cracks]
    n = len(cracks)
    return {
        "n_transverse_cracks": n,
        "transverse_angle_mean_deg": float(np.mean(angles)) if n else None,
        "transverse_angle_signed_mean_deg": float(np.mean([c["angle_deg"] for c in cracks])) if n else None,
        "transverse_angle_max_deg": float(np.max(angles)) if n else None,
        "transverse_crack_positions_m": positions,
        "transverse_spacing_mean_m": float(np.mean(np.diff(positions))) if n >= 2 else None,
        "transverse_spacing_ends_m": bar_length / (n + 1),
        "bar_length_m": bar_length,
        "transverse_cracks": cracks,
    }


def summarize(positions, cracked, *, measures=None, **map_kwargs) -> dict:
    """:func:`crack_maps` then :func:`crack_measures`; returns the measures dict.

    ``measures`` is a dict of keywords for :func:`crack_measures`; the other keywords go
    to :func:`crack_maps`.
    """
    maps = crack_maps(positions, cracked, **map_kwargs)
    return crack_measures(maps, **(measures or {}))
