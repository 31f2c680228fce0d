"""How a sample on a fixed base gives way: per layer and radius, from one output frame.

A disc or bar whose base is fixed can fail in two ways: cracks that open at its top, or
a parting along the base (delamination), which frees the soil above from the restraint
that loads its top. :func:`frame_measures` reads the measures that tell the two apart
from one frame's particle fields of a disc (reference positions, stress, damage,
fractures) and :func:`history` lines them up over a run; :func:`contraction` says how
far a bar has shrunk as a whole over its base, which it can only do by sliding on it.
Pure numpy: the arrays come from the VTK output (scripts/disc_delamination.py reads
them), a run's fields.npz (scripts/validate.py) or a test.
"""

from __future__ import annotations

import numpy as np

__all__ = ["layers", "frame_measures", "history", "contraction", "fields_contraction"]


def layers(z: np.ndarray, tol: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The layers of a lattice: (their heights, ascending; each particle's layer index).
    Heights closer than ``tol`` [m] are one layer."""
    z = np.asarray(z, float)
    order = np.argsort(z)
    index = np.zeros(len(z), int)
    heights = []
    for rank, i in enumerate(order):
        if rank == 0 or z[i] - heights[-1] > tol:
            heights.append(z[i])
        index[i] = len(heights) - 1
    return np.array(heights), index


def frame_measures(
    ref: np.ndarray,
    stress: np.ndarray,
    max_damage: np.ndarray,
    full_fractures: np.ndarray,
    tensile_strength: float,
    crack_threshold: float = 0.2,
) -> dict:
    """The measures of one frame of a disc's real particles.

    ``ref``: (n, 3) reference positions [m]; ``stress``: (n, 3, 3) [Pa], tension positive;
    ``max_damage``, ``full_fractures``: (n,). Radii are measured from the disc's axis (the
    mean of the reference positions), in units of the largest radius R.

    Returns (stresses over ``tensile_strength``):

    - ``top_centre_stress``: the mean in-plane stress (sxx + syy) / 2 of the top layer
      within R / 2;
    - ``bottom_centre_stress``: the same for the bottom layer;
    - ``bottom_damaged_rim`` / ``bottom_damaged_centre``: the fraction of the bottom layer
      that took damage (max_damage > 0) beyond 0.8 R / within 0.4 R;
    - ``rim_shear``: the mean shear stress s_rz (radial, vertical) of the bottom layer
      beyond 0.8 R, in magnitude;
    - ``top_cracked``: the fraction of the top layer cracked by the crack maps' rule
      (max_damage > crack_threshold or a full fracture);
    - ``layer_fully_fractured``: per layer from the bottom, the fraction of it that
      fractured fully at least once.
    """
    ref = np.asarray(ref, float)
    stress = np.asarray(stress, float).reshape(-1, 3, 3)
    max_damage = np.asarray(max_damage, float)
    full_fractures = np.asarray(full_fractures)
    if not tensile_strength > 0:
        raise ValueError(f"tensile_strength must be positive, got {tensile_strength!r}")
    n = len(ref)
    if not (len(stress) == len(max_damage) == len(full_fractures) == n) or n == 0:
        raise ValueError(
            "ref, stress, max_damage and full_fractures must hold the same, non-zero number of particles"
        )
    _, layer = layers(ref[:, 2])
    top, bottom = layer == layer.max(), layer == 0
    d = ref[:, :2] - ref[:, :2].mean(axis=0)
    r = np.hypot(d[:, 0], d[:, 1])
    radius = r.max()
    rho = r / radius if radius > 0 else np.zeros(n)
    in_plane = 0.5 * (stress[:, 0, 0] + stress[:, 1, 1]) / tensile_strength
    with np.errstate(invalid="ignore", divide="ignore"):
        er = np.where(r[:, None] > 0, d / r[:, None], 0.0)
    shear = np.abs(np.einsum("ni,ni->n", er, stress[:, :2, 2])) / tensile_strength

    def mean(values, mask):
        return float(values[mask].mean()) if mask.any() else float("nan")

    cracked = (max_damage > crack_threshold) | (full_fractures > 0)
    return {
        "top_centre_stress": mean(in_plane, top & (rho <= 0.5)),
        "bottom_centre_stress": mean(in_plane, bottom & (rho <= 0.5)),
        "bottom_damaged_rim": mean((max_damage > 0).astype(float), bottom & (rho > 0.8)),
        "bottom_damaged_centre": mean((max_damage > 0).astype(float), bottom & (rho <= 0.4)),
        "rim_shear": mean(shear, bottom & (rho > 0.8)),
        "top_cracked": mean(cracked.astype(float), top),
        "layer_fully_fractured": [
            float((full_fractures[layer == k] > 0).mean()) for k in range(layer.max() + 1)
        ],
    }


def history(frames: list[dict]) -> dict:
    """What a run's frames (``frame_measures`` plus ``shrinkage``, the top layer's
    shrinkage, each; in time order) say:

    - ``peak_top_centre_stress`` and the ``shrinkage_at_peak``;
    - ``final_top_centre_stress``;
    - ``rim_first``: the bottom layer's rim had taken damage over half of it (at frame
      ``rim_frame``) before its centre did (``centre_frame``, None if never);
    - ``final_top_cracked``, ``final_layer_fully_fractured``.
    """
    if not frames:
        raise ValueError("history needs at least one frame")
    top = np.array([f["top_centre_stress"] for f in frames])
    peak = int(np.nanargmax(top))

    def first(key):
        hits = [i for i, f in enumerate(frames) if f[key] >= 0.5]
        return hits[0] if hits else None

    rim, centre = first("bottom_damaged_rim"), first("bottom_damaged_centre")
    return {
        "peak_top_centre_stress": float(top[peak]),
        "shrinkage_at_peak": float(frames[peak]["shrinkage"]),
        "final_top_centre_stress": float(top[-1]),
        "rim_frame": rim,
        "centre_frame": centre,
        "rim_first": rim is not None and (centre is None or rim < centre),
        "final_top_cracked": float(frames[-1]["top_cracked"]),
        "final_layer_fully_fractured": frames[-1]["layer_fully_fractured"],
    }


def contraction(
    ref: np.ndarray, pos: np.ndarray, shrinkage: np.ndarray, axis: int = 0, layer: int = -1
) -> float:
    """How far a layer of a bar on a fixed base, by default its top, has shrunk as a whole
    along its axis, as a fraction of its free shrinkage.

    ``ref``, ``pos``: (n, 3) reference and current positions of the bar's real particles
    [m]; ``shrinkage``: (n,) their volumetric shrinkage (negative); ``axis``: the bar's
    axis (0: x); ``layer``: the layer's index among the reference heights
    (:func:`layers`), from the bottom (0), or negative from the top (-1, the default).
    Returns the slope of the layer's displacement along ``axis`` against its reference
    position there (a least-squares line), over its free linear shrinkage, the mean of
    ``shrinkage`` / 3.

    0 when the layer keeps its length: its shrinkage is taken up by cracks that open and by
    elastic stretch, as on a base that holds. 1 when it shortens as a free bar would, which
    on a fixed base it can only do by sliding over it. A bar broken into n equal pieces,
    each shrinking freely about its own middle with its ends kept, gives 1 / n^2.
    """
    ref = np.asarray(ref, float)
    pos = np.asarray(pos, float)
    shrinkage = np.asarray(shrinkage, float)
    if ref.ndim != 2 or ref.shape[1] != 3 or pos.shape != ref.shape or shrinkage.shape != ref.shape[:1]:
        raise ValueError(
            f"ref and pos must be (n, 3) and shrinkage (n,), got {ref.shape}, {pos.shape}, {shrinkage.shape}"
        )
    if axis not in (0, 1, 2):
        raise ValueError(f"axis must be 0, 1 or 2, got {axis!r}")
    heights, index = layers(ref[:, 2])
    if not -len(heights) <= layer < len(heights):
        raise ValueError(f"layer must be an index among the bar's {len(heights)} layers, got {layer!r}")
    chosen = index == (layer % len(heights))
    x = ref[chosen, axis] - ref[chosen, axis].mean()
    free = shrinkage[chosen].mean() / 3.0
    if not free < 0:
        raise ValueError(f"the layer's mean shrinkage must be negative, got {3 * free!r}")
    if not np.any(x != 0):
        raise ValueError(f"the layer has no extent along axis {axis}")
    u = pos[chosen, axis] - ref[chosen, axis]
    slope = np.dot(x, u - u.mean()) / np.dot(x, x)
    return float(slope / free)


def fields_contraction(fields: dict, layer: int = -1) -> float:
    """:func:`contraction` of a bar's layer from its particle fields, as a run's fields.npz
    or :func:`hmsph.framework.outputs.read_vtk_frame` holds them (``refPos``, ``pos``,
    ``shrinkage``, ``isBoundary``): the virtual particles left out."""
    real = ~np.asarray(fields["isBoundary"], bool)
    ref, pos, shrinkage = (np.asarray(fields[k])[real] for k in ("refPos", "pos", "shrinkage"))
    return contraction(ref, pos, shrinkage, layer=layer)
