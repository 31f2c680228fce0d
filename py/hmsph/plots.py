"""PNG figures of crack maps (matplotlib).

Figures are drawn on matplotlib's Agg canvas directly (``matplotlib.figure.Figure``),
never through pyplot, so they work without a display and do not touch the backend of
an interactive YADE session. Axes are in millimetres. Saved images are exactly
``figsize * dpi`` pixels (no tight bounding box).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

__all__ = ["draw_top", "draw_side", "save_crack_maps", "save_comparison", "save_drying_curves"]

_MM = 1e3
_CRACK = ListedColormap(["black"])


def _extent_mm(extent):
    return [v * _MM for v in extent]


def _overlay(ax, mask, extent):
    if mask.any():
        ax.imshow(
            np.ma.masked_where(~mask.T, np.ones(mask.T.shape)),
            origin="lower",
            extent=_extent_mm(extent),
            cmap=_CRACK,
            interpolation="nearest",
            aspect="equal",
            vmin=0,
            vmax=1,
        )


def draw_top(ax, maps, *, cmap="copper_r", vmin=0.0, vmax=1.0, mark_cracks=True, title=None):
    """Top view on ``ax``: the top particle of each column coloured by the maps'
    value field (e.g. damage), cracked pixels in black. Returns the image artist."""
    im = ax.imshow(
        maps.top_value.T,
        origin="lower",
        extent=_extent_mm(maps.extent),
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        interpolation="nearest",
        aspect="equal",
    )
    if mark_cracks:
        _overlay(ax, maps.top, maps.extent)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    if title:
        ax.set_title(title)
    return im


def draw_side(ax, maps, *, cmap="copper_r", vmin=0.0, vmax=1.0, mark_cracks=False, title=None):
    """Side view on ``ax``: each (x, z) cell coloured by the mean of the value field
    across the width, so a crack through the whole width is dark and a crack along the
    line of sight is faint; with ``mark_cracks``, cells holding any cracked particle
    in black. Returns the image artist."""
    im = ax.imshow(
        maps.side_value.T,
        origin="lower",
        extent=_extent_mm(maps.side_extent),
        cmap=cmap,
        vmin=vmin,
        vmax=vmax,
        interpolation="nearest",
        aspect="equal",
    )
    if mark_cracks:
        _overlay(ax, maps.side, maps.side_extent)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    if title:
        ax.set_title(title)
    return im


def _save(fig, path, dpi):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi, format="png")
    return path


def _elongated(maps):
    nx, ny = maps.top.shape
    return max(nx, ny) > 2.5 * min(nx, ny)


def save_crack_maps(
    maps,
    path,
    *,
    title=None,
    value_label="damage",
    figsize=(10.0, 4.0),
    dpi=100,
    vmin=0.0,
    vmax=1.0,
    cmap="copper_r",
    layout="auto",
) -> Path:
    """Write a PNG with the top view and the side view of one crack map.

    Args:
        maps: a :class:`hmsph.analysis.CrackMaps`.
        path: output file (``.png``); parent folders are created.
        title: figure title.
        value_label: colour bar label (what the maps' value field is).
        figsize: inches; with ``dpi`` it fixes the image size in pixels.
        layout: ``"rows"`` (top view above side view), ``"columns"`` (side by side), or
            ``"auto"``: rows when the top map is more than 2.5 times longer than wide.
    """
    if layout == "auto":
        layout = "rows" if _elongated(maps) else "columns"
    if layout not in ("rows", "columns"):
        raise ValueError(f"layout must be 'auto', 'rows' or 'columns', got {layout!r}")
    fig = Figure(figsize=figsize, layout="constrained")
    ax_top, ax_side = fig.subplots(2, 1) if layout == "rows" else fig.subplots(1, 2)
    im = draw_top(ax_top, maps, cmap=cmap, vmin=vmin, vmax=vmax, title="top view")
    draw_side(ax_side, maps, cmap=cmap, vmin=vmin, vmax=vmax, title="side view")
    fig.colorbar(im, ax=[ax_top, ax_side], label=value_label, shrink=0.8)
    if title:
        fig.suptitle(title)
    return _save(fig, path, dpi)


def save_comparison(
    maps_a,
    maps_b,
    path,
    *,
    labels=("model A", "model B"),
    title=None,
    value_label="damage",
    figsize=(10.0, 6.0),
    dpi=100,
    layout="auto",
    vmin=0.0,
    vmax=1.0,
    cmap="copper_r",
) -> Path:
    """Write a PNG with two models' crack maps side by side (e.g. DEM and SPH).

    ``layout="columns"`` puts model A in the left column and B in the right (top view
    above side view in each); ``"rows"`` stacks A's top, B's top, A's side, B's side,
    which suits long bars; ``"auto"`` picks rows when the top map is more than 2.5 times
    longer than wide.
    """
    if layout == "auto":
        layout = "rows" if _elongated(maps_a) else "columns"
    if layout not in ("rows", "columns"):
        raise ValueError(f"layout must be 'auto', 'rows' or 'columns', got {layout!r}")
    fig = Figure(figsize=figsize, layout="constrained")
    if layout == "columns":
        axes = fig.subplots(2, 2)
        top_axes, side_axes = axes[0], axes[1]
    else:
        axes = fig.subplots(4, 1)
        top_axes, side_axes = axes[:2], axes[2:]
    im = None
    for maps, label, at, aside in zip((maps_a, maps_b), labels, top_axes, side_axes):
        im = draw_top(at, maps, cmap=cmap, vmin=vmin, vmax=vmax, title=f"{label}: top view")
        draw_side(aside, maps, cmap=cmap, vmin=vmin, vmax=vmax, title=f"{label}: side view")
    fig.colorbar(im, ax=list(np.ravel(axes)), label=value_label, shrink=0.6)
    if title:
        fig.suptitle(title)
    return _save(fig, path, dpi)


def save_drying_curves(history, columns, path, *, title=None):
    """The drying curve and the crack development of a drying run, from its history
    (rows of ``columns``, which hold ``drying_time_h``, ``mean_gwc_pct``, ``cracked`` and
    ``crack_depth_mm``): mean water content against drying time (left); cracked particles
    and crack depth against drying time (right). Writes a PNG; returns the path."""
    h = np.asarray(history, dtype=float)
    if h.ndim != 2 or h.shape[0] == 0:
        raise ValueError("history must hold at least one row")
    col = {name: k for k, name in enumerate(columns)}
    for name in ("drying_time_h", "mean_gwc_pct", "cracked", "crack_depth_mm"):
        if name not in col:
            raise ValueError(f"history columns must include {name!r}, got {list(columns)}")
    t = h[:, col["drying_time_h"]]
    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    a, b = fig.subplots(1, 2)
    a.plot(t, h[:, col["mean_gwc_pct"]], "b-")
    a.set_xlabel("drying time [h]")
    a.set_ylabel("mean water content [%]")
    a.set_title("drying curve")
    a.grid(alpha=0.3)
    b.plot(t, h[:, col["cracked"]], "k-", label="cracked particles")
    b.set_xlabel("drying time [h]")
    b.set_ylabel("cracked particles")
    b.grid(alpha=0.3)
    c = b.twinx()
    c.plot(t, h[:, col["crack_depth_mm"]], "r--", label="crack depth")
    c.set_ylabel("crack depth from the top [mm]", color="r")
    b.set_title("crack development")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return Path(path)
