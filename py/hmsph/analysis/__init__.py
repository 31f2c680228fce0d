"""Crack maps and CIAS-style crack measures from particle data (doc/analysis.md).

Works on any particle set -- the SPH lattice, a DEM packing -- given particle centres
and a per-particle crack indicator. numpy, scipy.ndimage and scikit-image (connected
components and their regions); no YADE.

Pipeline:

1. :func:`crack_maps` (:mod:`~hmsph.analysis.maps`) bins the particles into voxels of
   the particle spacing dx and builds a :class:`CrackMaps`: the top-surface crack map
   (one pixel per particle column, True where the column's top particle is cracked),
   the depth the crack reaches from the top in each column, and a side view (cracked
   anywhere across the width) with the crack depth profile along x.
2. :func:`crack_measures` (:mod:`~hmsph.analysis.measures`) reads the top map the way
   CIAS (Liu et al. 2013) reads a laboratory photograph: crack intensity factor,
   skeleton (:func:`skeletonize`, :mod:`~hmsph.analysis.skeleton`), nodes and segments
   of the skeleton graph, total crack length, mean crack width, clods; plus crack
   depths and, for bars, transverse cracks and their spacing.
3. :func:`summarize` does both and returns a JSON-ready dict; :func:`save_summary`
   (:func:`hmsph.framework.summary.save`) writes it.

Every public name is importable from ``hmsph.analysis``.

Conventions: image arrays are indexed ``[i, j]`` with i along x and j along y (side
view: ``[i, k]``, k along z); all lengths in metres, areas in m^2.
"""

from __future__ import annotations

__all__ = [
    "MAX_VOXELS",
    "TRANSVERSE_RULES",
    "CrackMaps",
    "cracked_mask",
    "estimate_spacing",
    "crack_maps",
    "maps_for_sample",
    "top_crack_map",
    "side_crack_map",
    "skeletonize",
    "skeleton_graph",
    "count_clods",
    "transverse_cracks",
    "crack_measures",
    "summarize",
    "save_summary",
    "load_summary",
]

from .maps import (
    MAX_VOXELS,
    CrackMaps,
    crack_maps,
    cracked_mask,
    estimate_spacing,
    maps_for_sample,
    side_crack_map,
    top_crack_map,
)
from .skeleton import skeleton_graph, skeletonize
from .measures import TRANSVERSE_RULES, count_clods, crack_measures, summarize, transverse_cracks

# The summary's JSON I/O is the run framework's; these names stay for the callers of
# hmsph.analysis.
from hmsph.framework.summary import load as load_summary, save as save_summary
