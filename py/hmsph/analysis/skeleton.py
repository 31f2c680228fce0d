"""The skeleton of a crack map (one pixel wide) and its graph: nodes, segments, length."""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from skimage.measure import label as _label

#: The 3 x 3 structuring element: the 8-neighbourhood of a pixel.
_EIGHT = ndimage.generate_binary_structure(2, 2)


def components(image, connectivity: int = 2):
    """Connected components of a boolean image (scikit-image's ``measure.label``):
    ``(labels, n)``, labels 1..n numbered in raster order, 0 outside; connectivity 1
    links 4-neighbours, 2 (default) 8-neighbours."""
    labels, n = _label(
        np.asarray(image, dtype=bool), connectivity=connectivity, background=0, return_num=True
    )
    return labels, int(n)


def _zhang_suen(img: np.ndarray) -> np.ndarray:
    """Zhang & Suen (1984) thinning of a boolean image (8-connected result).

    Ours, not ``skimage.morphology.skeletonize``: scikit-image's thinning (0.19, its
    Zhang and its Lee method) keeps the end pixels of a band (a band 2 pixels wide and
    10 long thins to 10 pixels there, to 8 here), thins a band 3 or 4 pixels wide to
    a line that steps between two rows, and leaves 2 pixels of a 2 x 2 blob (0 here, then
    one from :func:`_keep_lost_components`). The skeleton's length and the tip
    correction of :func:`skeleton_graph` rest on this thinning: with scikit-image's,
    the measures of the tests' known fields change (total_crack_length of a
    longitudinal crack, 226 mm, becomes 230.8 mm) and a small blob's skeleton is no
    longer one pixel."""
    p = np.pad(img.astype(np.uint8), 1)
    while True:
        changed = False
        for step in (0, 1):
            c = p[1:-1, 1:-1]
            p2, p3, p4 = p[:-2, 1:-1], p[:-2, 2:], p[1:-1, 2:]
            p5, p6, p7 = p[2:, 2:], p[2:, 1:-1], p[2:, :-2]
            p8, p9 = p[1:-1, :-2], p[:-2, :-2]
            ring = (p2, p3, p4, p5, p6, p7, p8, p9, p2)
            b = p2.astype(np.int16) + p3 + p4 + p5 + p6 + p7 + p8 + p9
            a = sum(((ring[t] == 0) & (ring[t + 1] == 1)).astype(np.int16) for t in range(8))
            if step == 0:
                cond = (p2 * p4 * p6 == 0) & (p4 * p6 * p8 == 0)
            else:
                cond = (p2 * p4 * p8 == 0) & (p2 * p6 * p8 == 0)
            delete = (c == 1) & (b >= 2) & (b <= 6) & (a == 1) & cond
            if delete.any():
                c[delete] = 0
                changed = True
        if not changed:
            return p[1:-1, 1:-1].astype(bool)


def _remove_corners(skel: np.ndarray) -> np.ndarray:
    """Delete the redundant corner pixels Zhang-Suen leaves on staircases.

    A pixel goes if it has two perpendicular 4-neighbours (an L corner) and deleting
    it keeps its neighbours 8-connected (Yokoi's 8-connectivity number is 1), so the
    path takes the diagonal step. Deleted in four interleaved subfields (pixels of one
    (i % 2, j % 2) class are never 8-adjacent), so no two neighbours go at once.
    """
    p = np.pad(skel.astype(np.uint8), 1)
    nx, ny = skel.shape
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    while True:
        changed = False
        for pi_, pj_ in ((0, 0), (0, 1), (1, 0), (1, 1)):
            c = p[1:-1, 1:-1]
            x = [
                p[1:-1, 2:],
                p[:-2, 2:],
                p[:-2, 1:-1],
                p[:-2, :-2],  # E NE N NW
                p[1:-1, :-2],
                p[2:, :-2],
                p[2:, 1:-1],
                p[2:, 2:],
            ]  # W SW S SE
            xb = [1 - v for v in x] + [1 - x[0]]
            yokoi = sum(xb[k] - xb[k] * xb[k + 1] * xb[k + 2] for k in (0, 2, 4, 6))
            e, n_, w, s = x[0], x[2], x[4], x[6]
            corner = (n_ & e) | (e & s) | (s & w) | (w & n_)
            delete = (c == 1) & (yokoi == 1) & (corner == 1) & (ii % 2 == pi_) & (jj % 2 == pj_)
            if delete.any():
                c[delete] = 0
                changed = True
        if not changed:
            return p[1:-1, 1:-1].astype(bool)


def skeletonize(image, inside=None) -> np.ndarray:
    """One-pixel-wide skeleton (medial line) of a boolean crack image.

    Zhang-Suen thinning, with two additions:

    - cracks are continued across the sample boundary by reflecting the image about it
      (pixels outside the sample, within a margin, copy the pixel mirrored through the
      nearest inside pixel), so a crack that reaches the edge keeps a skeleton that
      reaches the edge, and a crack lying along the edge keeps its skeleton on the edge
      row;
    - a crack component that thinning would erase (a 2x2 blob) keeps its most interior
      pixel.

    Args:
        image: (nx, ny) bool crack map.
        inside: (nx, ny) bool sample mask (default: the whole image).
    """
    img = np.asarray(image, dtype=bool)
    inside = np.ones_like(img) if inside is None else np.asarray(inside, dtype=bool)
    img = img & inside
    if not img.any():
        return np.zeros_like(img)
    half_width = ndimage.distance_transform_edt(img).max()
    margin = int(math.ceil(2 * half_width)) + 2
    big = np.pad(img, margin)
    big_in = np.pad(inside, margin)
    # Reflect through the nearest inside pixel: p' = 2 q - p.
    dist, (qi, qj) = ndimage.distance_transform_edt(~big_in, return_indices=True)
    out = (~big_in) & (dist <= margin)
    pi, pj = np.nonzero(out)
    ri, rj = 2 * qi[out] - pi, 2 * qj[out] - pj
    ok = (ri >= 0) & (ri < big.shape[0]) & (rj >= 0) & (rj < big.shape[1])
    ok[ok] &= big_in[ri[ok], rj[ok]]
    src = np.where(
        ok, big[np.clip(ri, 0, big.shape[0] - 1), np.clip(rj, 0, big.shape[1] - 1)], big[qi[out], qj[out]]
    )
    ext = big.copy()
    ext[pi, pj] = src
    skel = _remove_corners(_zhang_suen(ext))
    _keep_lost_components(skel, ext)  # components that thinning erased
    skel = skel[margin:-margin, margin:-margin] & inside
    _keep_lost_components(skel, img)  # cracks cut off from their skeleton by the crop
    return skel


def _keep_lost_components(skel, image) -> None:
    """Give each 8-connected crack of ``image`` that has no skeleton pixel in ``skel``
    its most interior pixel (largest distance to the crack's edge), in place."""
    labels, n = components(image)
    if not n:
        return
    kept = np.bincount(labels[skel], minlength=n + 1)
    lost = np.nonzero(kept[1:] == 0)[0] + 1
    if len(lost):
        edt = ndimage.distance_transform_edt(image)
        for pos in ndimage.maximum_position(edt, labels, lost):
            skel[pos] = True


_STEPS4 = ((0, 1), (1, 0))  # E, S: each 4-edge once
_STEPS_DIAG = ((1, 1), (1, -1))  # SE, SW: each diagonal edge once


def _skeleton_edges(skel: np.ndarray):
    """Edges of the skeleton's pixel graph: 4-neighbours, and diagonal neighbours that
    do not share a 4-neighbour in the skeleton (so an L corner is one path, not a
    triangle). Returns (a, b, is_diagonal) with a, b flat pixel indices."""
    nx, ny = skel.shape
    p = np.pad(skel, 1)
    flat = np.arange(nx * ny).reshape(nx, ny)
    fp = np.pad(flat, 1, constant_values=-1)
    A, B, D = [], [], []
    c = p[1:-1, 1:-1]
    for di, dj in _STEPS4 + _STEPS_DIAG:
        nb = p[1 + di : 1 + di + nx, 1 + dj : 1 + dj + ny]
        e = c & nb
        diag = di != 0 and dj != 0
        if diag:
            # Common 4-neighbours of (i, j) and (i+di, j+dj): (i+di, j) and (i, j+dj).
            n1 = p[1 + di : 1 + di + nx, 1 : 1 + ny]
            n2 = p[1 : 1 + nx, 1 + dj : 1 + dj + ny]
            e &= ~(n1 | n2)
        a = flat[e]
        b = fp[1 + di : 1 + di + nx, 1 + dj : 1 + dj + ny][e]
        A.append(a)
        B.append(b)
        D.append(np.full(len(a), diag))
    return np.concatenate(A), np.concatenate(B), np.concatenate(D)


def _graph(skel, inside):
    nx, ny = skel.shape
    a, b, diag = _skeleton_edges(skel)
    deg = np.bincount(a, minlength=nx * ny) + np.bincount(b, minlength=nx * ny)
    deg = deg.reshape(nx, ny)
    junction = skel & (deg >= 3)
    end = skel & (deg == 1)
    isolated = skel & (deg == 0)
    jlab, n_junctions = components(junction)

    # Segments: connected components of the non-junction skeleton pixels, connected
    # through the graph's edges (not plain 8-connectivity, which would join two arms
    # of a cross diagonally around a removed junction pixel).
    seg_pix = (skel & ~junction).ravel()
    ids = np.flatnonzero(seg_pix)
    local = np.full(nx * ny, -1)
    local[ids] = np.arange(len(ids))
    keep = seg_pix[a] & seg_pix[b]
    m = len(ids)
    if m:
        g = coo_matrix((np.ones(int(keep.sum())), (local[a[keep]], local[b[keep]])), shape=(m, m))
        n_segments, seg_label = connected_components(g, directed=False)
    else:
        n_segments, seg_label = 0, np.zeros(0, dtype=int)
    seg_image = np.full(nx * ny, -1)
    seg_image[ids] = seg_label
    seg_image = seg_image.reshape(nx, ny)

    # Junction degree: distinct segments touching each junction cluster.
    jl = jlab.ravel()
    touch = set()
    for u, v in ((a, b), (b, a)):
        sel = (jl[u] > 0) & seg_pix[v]
        touch.update(zip(jl[u][sel].tolist(), seg_image.ravel()[v][sel].tolist()))
    jdeg = np.zeros(n_junctions + 1, dtype=int)
    for jc, _ in touch:
        jdeg[jc] += 1

    # Ends on the sample boundary: next to an outside pixel or the image edge.
    outside = np.pad(~inside, 1, constant_values=True)
    near_out = ndimage.binary_dilation(outside, structure=_EIGHT)[1:-1, 1:-1]
    return {
        "edges": (a, b, diag),
        "degree": deg,
        "junction": junction,
        "end": end,
        "isolated": isolated,
        "junction_labels": jlab,
        "n_junctions": n_junctions,
        "junction_degree": jdeg[1:],
        "segment_labels": seg_image,
        "n_segments": int(n_segments),
        "boundary_end": end & near_out,
    }


def _prune_spurs(skel, inside, spur_length):
    """Remove end branches of at most ``spur_length`` pixels that hang off a junction
    and end inside the sample (thinning artefacts at crack corners and tips)."""
    skel = skel.copy()
    for _ in range(4):
        g = _graph(skel, inside)
        if g["n_junctions"] == 0:
            return skel
        seg = g["segment_labels"]
        n_seg = g["n_segments"]
        if n_seg == 0:
            return skel
        size = np.bincount(seg[seg >= 0], minlength=n_seg)
        free_end = g["end"] & ~g["boundary_end"]
        has_free_end = np.zeros(n_seg, dtype=bool)
        has_free_end[seg[free_end]] = True
        # Segments touching a junction cluster.
        a, b, _ = g["edges"]
        jflat = g["junction"].ravel()
        sflat = seg.ravel()
        touches = np.zeros(n_seg, dtype=bool)
        for u, v in ((a, b), (b, a)):
            sel = jflat[u] & (sflat[v] >= 0)
            touches[sflat[v][sel]] = True
        spur = has_free_end & touches & (size <= spur_length)
        if not spur.any():
            return skel
        skel &= ~((seg >= 0) & spur[np.maximum(seg, 0)])
    return skel


def skeleton_graph(skel, inside=None, spacing=1.0, *, image=None, spur_length=0) -> dict:
    """Nodes, segments and length of a skeleton (from :func:`skeletonize`).

    Definitions (doc/analysis.md):

    - pixel graph: 8-neighbouring skeleton pixels are linked, except diagonal pairs
      that share a 4-neighbour in the skeleton;
    - junction node: a cluster of 8-adjacent pixels of degree >= 3; its degree is the
      number of segments touching it;
    - end node: a pixel of degree 1; an isolated pixel (degree 0) has two ends;
    - node: a junction node or an end node (CIAS counts intersections and end points);
    - segment: a connected run of non-junction pixels -- a crack between two nodes, or
      a closed loop;
    - length: 4-links count dx, diagonal links sqrt(2) dx, plus dx/2 beyond each end
      node (a skeleton pixel stands for a crack of length dx); with ``image``, an end
      inside the sample (a crack tip) also gets back what thinning took off a blunt
      tip: (r - 1) dx, r the distance from the end pixel to the crack's edge (so a tip
      of a band of width w, w odd, gains (w - 1)/2 pixels).

    Args:
        skel: (nx, ny) bool skeleton.
        inside: (nx, ny) bool sample mask, to tell ends on the boundary.
        spacing: pixel size [m].
        image: the crack image the skeleton came from (for the tip correction).
        spur_length: first remove end branches of at most this many pixels hanging off
            a junction with a free (not boundary) end.
    """
    skel = np.asarray(skel, dtype=bool)
    inside = np.ones_like(skel) if inside is None else np.asarray(inside, dtype=bool)
    if spur_length > 0:
        skel = _prune_spurs(skel, inside, spur_length)
    g = _graph(skel, inside)
    _, _, diag = g["edges"]
    n_end = int(g["end"].sum())
    n_iso = int(g["isolated"].sum())
    tips = 0.0
    if image is not None:
        edt = ndimage.distance_transform_edt(np.asarray(image, dtype=bool) & inside)
        free = g["end"] & ~g["boundary_end"]
        tips = float(
            np.maximum(edt[free] - 1.0, 0.0).sum() + 2.0 * np.maximum(edt[g["isolated"]] - 1.0, 0.0).sum()
        )
    length = spacing * (
        np.count_nonzero(~diag) + math.sqrt(2.0) * np.count_nonzero(diag) + 0.5 * n_end + 1.0 * n_iso + tips
    )
    degrees = {}
    for d in g["junction_degree"].tolist():
        degrees[str(d)] = degrees.get(str(d), 0) + 1
    return {
        "skeleton": skel,
        "n_junctions": int(g["n_junctions"]),
        "junction_degrees": dict(sorted(degrees.items(), key=lambda kv: int(kv[0]))),
        "n_ends": n_end + 2 * n_iso,
        "n_boundary_ends": int(g["boundary_end"].sum()),
        "n_nodes": int(g["n_junctions"]) + n_end + 2 * n_iso,
        "n_segments": int(g["n_segments"]),
        "length": float(length),
    }
