"""The validation runner: runs the trend cases, asserts each trend with its tolerance, and
writes the tables and figures of doc/validation.md with the commit they came from.

    yade -n -x scripts/validate.py            # every case (hours on two cores)
    yade -n -x scripts/validate.py --quick    # coarse bars of 8, 12 and 16 mm (minutes)
    python3 scripts/validate.py --quick       # the same, without a yade of its own

Each case runs scripts/werribee.py or scripts/disc.py in a child YADE process (the build
tree's yade-hmsph, $HMSPH_YADE or --yade), one after the other; a case whose summary.json
exists is not run again (--redo runs it again). Then every trend whose cases all ran is
checked, and the run exits with 1 when one fails (2 when a case could not run).

The trends (the name, what is asserted, and its tolerance):

- ``bar-thickness``: thinner bars crack more densely: the transverse-crack count does not
  grow with the thickness (8 -> 12 -> 16 mm), falls from 8 to 16 mm, and the mean
  crack spacing grows from 8 to 16 mm; ``bar-thickness-ramp1.2`` the same at the bar's
  default ramp, 1.2 s (the others at 0.3 s);
- ``disc-thickness``: thinner discs crack more densely: the crack length per area and the
  crack intensity factor fall from 4 to 8 to 16 mm, and the top cracks at every thickness;
  ``disc-thickness-dx1`` the same at dx = 1 mm, and each disc's top a polygonal network: at
  least 3 clods, and at least half of the junctions of degree 3;
- ``disc-rate``: the discs of 4, 8 and 16 mm at dx = 2 mm with their ramp doubled
  (0.1 -> 0.2 s): each disc's crack length per area and CIF within 10 % (a top that stays
  whole at both ramps counts as unchanged);
- ``rate`` and ``rate-slower``: doubling the shrinkage ramp of the default bar (0.3 -> 0.6 s,
  0.6 -> 1.2 s) and ``rate-slowest`` (1.2 -> 2.4 s) moves its crack count and mean spacing,
  each the mean over the strength fields 1, 2 and 3, by at most 10 % (a single field's count
  scatters by some 1.5 cracks, which is more than 10 %);
- ``lattice``: the bar's lattice turned by 45 degrees changes the crack count and mean
  spacing by at most 15 %; the lattice adds no tilt: the mean absolute angle of the
  cracks from transverse differs by at most 5 degrees between the two lattices, and their
  mean signed angle is within 5 degrees of 0 at both (the strength field makes cracks
  meander, by some 10 degrees either way, whatever the lattice).

- ``rate-h16``: the 16 mm bar at dx = 1.4 mm, its ramp doubled (0.3 -> 0.6 s), on the
  strength fields 1, 2 and 3: the mean count and mean spacing over the fields within 10 %;
  ``rate-h16-slower`` the same from 0.6 to 1.2 s (the bar's default ramp);
  ``rate-h16-dx2``, ``rate-h16-dx2-slower`` and ``rate-h16-dx2-slowest`` the same at the
  bar's default spacing, dx = 2 mm, up to the 2.4 s ramp;
- ``sliding-h16-dx2``: why the 16 mm bar at dx = 2 mm loses cracks as its ramp slows: on
  each of the strength fields 1, 2 and 3 its top shortens more as a whole (slides more
  over its broken base; hmsph.analysis.delamination.contraction) at each doubling of the
  ramp, 0.3 -> 0.6 -> 1.2 -> 2.4 s, while its mean crack count does not grow, and its top shortens
  at least twice as much as its bottom layer (the slip is above the bottom layer);
- ``sliding-h16-hold``: the same bar at the 0.3 s ramp, then held 0.9 s at its final
  shrinkage, goes on sliding at that constant load, and then stops: its top's contraction
  at least doubles while it holds (read from the VTK frames of the hold), it moves by at
  most 0.005 between the last two frames, and the bar forms no new crack;
- ``spacing-h16``, ``spacing-h16-fine`` and ``spacing-h16-finest``: the 16 mm bar at dx = 2
  and 1.4 mm (the means over the strength fields 1, 2 and 3), at dx = 1.4 and 1.0 mm, and at
  dx = 1.0 and 0.8 mm (field 1): the crack count and the mean spacing differ by at most 15 %;
- ``rate-h16-dx2-wall-shear`` and ``rate-h16-dx2-wall-shear-slower``: the 16 mm bar at
  dx = 2 mm whose broken base keeps a shear strength of half the soil's cohesion
  (``--wall-shear 0.5``, SphWallShearEngine), its ramp doubled from 0.3 to 0.6 s and from
  0.6 to 1.2 s, as ``rate-h16-dx2``; ``bar-thickness-wall-shear`` the thickness trend of the
  bars of 8, 12 and 16 mm with it at the default ramp, 1.2 s (field 1), as ``bar-thickness``;
  ``disc-thickness-wall-shear`` the discs' thickness trend with it, as ``disc-thickness``;
- ``damping-lower`` and ``damping-higher``: at the converged ramp (1.2 s) NewtonIntegrator's
  damping 0.6 -> 0.3 and 0.6 -> 0.8 moves the count and the mean spacing, each the mean
  over the strength fields 1, 2 and 3, by at most 10 % (as for the rate trends).

The damping study at the default ramp (0.3 / 0.6 / 0.8, one strength field) and the seed
study (strength fields 1, 2, 3) are tabulated, not asserted.

A case that has no folder in --out but a row in --previous (a results.json of this
script, by default doc/data's latest) is taken from there, marked *, with the commit it
ran on, so that the study can be completed case by case.

Outputs in --out (default out/validate, or out/validate-quick): one folder per case,
``results.json`` (the rows, the trends with their verdicts, the commit),
``validation.md`` (the tables), ``thickness.png`` and, once the cases of
``sliding-h16-dx2`` have run, ``sliding.png``.
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import shlex
import sys
from pathlib import Path

# Under `yade -x` the script runs in yade's own namespace, where __file__ is yade's;
# sys.argv[0] is then the script.
_SELF = Path(__file__) if Path(__file__).name == "validate.py" else Path(sys.argv[0])
ROOT = _SELF.resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

from hmsph.framework import child  # noqa: E402
from hmsph.framework import summary as run_summary  # noqa: E402
from hmsph.framework.progress import say  # noqa: E402

_spec = importlib.util.spec_from_file_location("thickness_study", ROOT / "scripts" / "thickness_study.py")
study = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(study)

RATE_TOLERANCE = 0.10
PREVIOUS = ROOT / "doc" / "data" / "validate-2026-12-25-wall-shear.json"
LATTICE_TOLERANCE = 0.15
SPACING_TOLERANCE = 0.15  # the 16 mm bar at dx = 2 and 1.4 mm, 1.4 and 1 mm, and 1 and 0.8 mm
ANGLE_TOLERANCE_DEG = 5.0
# The ramp [s] of the bar cases that name none: the thickness, strength-field, damping,
# lattice, spacing and base studies ran at it, before the loading-rate study made 1.2 s,
# where doubling the ramp moves the pattern by less than 10 %, the bar's default.
FAST_RAMP = 0.3
HOLD_SLIDE_FACTOR = 2.0  # the 16 mm bar held at its final shrinkage slides at least this much further
HOLD_SETTLED = 0.005  # ... and then stops: its contraction moves by at most this between the last two frames
MIN_CLODS = 3  # a polygonal network: several clods ...
MIN_DEGREE3_FRACTION = 0.5  # ... bounded by cracks that meet mostly at T and Y junctions


def cases(quick: bool) -> dict:
    """name -> (kind, options of the script's command line, in its units: mm, s, degrees)."""
    if quick:
        # 3 mm: 3, 4 and 5 layers of the full bar
        base = {"spacing": 3, "vtk-frames": 0}
        return with_ramp({f"bar-h{h}": ("bar", dict(base, thickness=h)) for h in (9, 12, 15)})
    c = {f"bar-h{h}": ("bar", {"thickness": h}) for h in (8, 12, 16)}
    c.update({f"disc-h{h}": ("disc", {"thickness": h}) for h in (4, 8, 16)})
    c["bar-h8-ramp0.6"] = ("bar", {"thickness": 8, "duration": 0.6})
    c["bar-h8-ramp1.2"] = ("bar", {"thickness": 8, "duration": 1.2})
    c["bar-h8-ramp2.4"] = ("bar", {"thickness": 8, "duration": 2.4})
    # the same ramps on two more strength fields: the rate trends compare means over three
    c["bar-h8-seed2"] = ("bar", {"thickness": 8, "seed": 2})
    c["bar-h8-seed3"] = ("bar", {"thickness": 8, "seed": 3})
    for ramp in (0.6, 1.2, 2.4):
        for seed in (2, 3):
            c[f"bar-h8-ramp{ramp:g}-seed{seed}"] = ("bar", {"thickness": 8, "duration": ramp, "seed": seed})
    c["bar-h8-damping0.3"] = ("bar", {"thickness": 8, "damping": 0.3})
    c["bar-h8-damping0.8"] = ("bar", {"thickness": 8, "damping": 0.8})
    # the same at the converged ramp, on the strength fields 1, 2 and 3
    for damping in (0.3, 0.8):
        opts = {"thickness": 8, "duration": 1.2, "damping": damping}
        bar_on_fields(c, f"bar-h8-ramp1.2-damping{damping:g}", opts)
    c["bar-h8-lattice45"] = ("bar", {"thickness": 8, "lattice-angle": 45})
    # the 16 mm bar at dx = 1.4 mm at two ramps (and a row of the spacing study)
    c["bar-h16-dx1.4"] = ("bar", {"thickness": 16, "spacing": 1.4})
    c["bar-h16-dx1.4-ramp0.6"] = ("bar", {"thickness": 16, "spacing": 1.4, "duration": 0.6})
    # and on a second strength field
    c["bar-h16-dx1.4-seed2"] = ("bar", {"thickness": 16, "spacing": 1.4, "seed": 2})
    c["bar-h16-dx1.4-ramp0.6-seed2"] = ("bar", {"thickness": 16, "spacing": 1.4, "duration": 0.6, "seed": 2})
    c["bar-h16-dx1.4-ramp0.6-seed3"] = ("bar", {"thickness": 16, "spacing": 1.4, "duration": 0.6, "seed": 3})
    # and at the default ramp, 1.2 s (some 46 minutes of two threads per field)
    bar_on_fields(c, "bar-h16-dx1.4-ramp1.2", {"thickness": 16, "spacing": 1.4, "duration": 1.2})
    # the 16 mm bar at its default spacing, dx = 2 mm, at the ramps 0.6 and 1.2 s: whether the
    # 16 mm bar's ramp trend at dx = 1.4 mm is the thickness's or the spacing's
    for ramp in (0.6, 1.2, 2.4):
        bar_on_fields(c, f"bar-h16-ramp{ramp:g}", {"thickness": 16, "duration": ramp})
    # the thickness trend at the bar's default ramp, 1.2 s (with bar-h8-ramp1.2, bar-h16-ramp1.2)
    c["bar-h12-ramp1.2"] = ("bar", {"thickness": 12, "duration": 1.2})
    # the 16 mm bar at dx = 2 and 1.4 mm on the strength fields 2 and 3 (the spacing trend
    # compares means over three fields, as the rate trends do)
    c["bar-h16-seed2"] = ("bar", {"thickness": 16, "seed": 2})
    c["bar-h16-seed3"] = ("bar", {"thickness": 16, "seed": 3})
    c["bar-h16-dx1.4-seed3"] = ("bar", {"thickness": 16, "spacing": 1.4, "seed": 3})
    # the spacing study's finer rows (some 1 and 2 hours of two threads)
    c["bar-h16-dx1.0"] = ("bar", {"thickness": 16, "spacing": 1.0})
    c["bar-h16-dx0.8"] = ("bar", {"thickness": 16, "spacing": 0.8})
    # the base zone and the energy per crack area at two spacings, on a shorter bar
    c["bar-h8-L100"] = ("bar", {"thickness": 8, "length": 100})
    c["bar-h8-L100-dx1.4"] = ("bar", {"thickness": 8, "length": 100, "spacing": 1.4})
    # the 16 mm bar at the 0.3 s ramp, then held 0.9 s at its final shrinkage: whether it
    # goes on sliding at a constant load
    c["bar-h16-hold0.9"] = ("bar", {"thickness": 16, "hold": 0.9})
    # the 16 mm bar at dx = 2 mm whose broken base keeps a shear strength of half the soil's
    # cohesion (SphWallShearEngine), at the ramps 0.3, 0.6 and 1.2 s
    bar_on_fields(c, "bar-h16-wallshear0.5", {"thickness": 16, "wall-shear": 0.5})
    for ramp in (0.6, 1.2):
        opts = {"thickness": 16, "wall-shear": 0.5, "duration": ramp}
        bar_on_fields(c, f"bar-h16-wallshear0.5-ramp{ramp:g}", opts)
    # and at 2.4 s on field 1 (tabulated)
    c["bar-h16-wallshear0.5-ramp2.4"] = ("bar", {"thickness": 16, "wall-shear": 0.5, "duration": 2.4})
    # and the thickness trend with it at the default ramp, 1.2 s (field 1)
    for h in (8, 12):
        c[f"bar-h{h}-wallshear0.5-ramp1.2"] = ("bar", {"thickness": h, "wall-shear": 0.5, "duration": 1.2})
    # the discs whose broken base keeps that shear strength
    c.update({f"disc-h{h}-wallshear0.5": ("disc", {"thickness": h, "wall-shear": 0.5}) for h in (4, 8, 16)})
    # the discs at half the spacing (4, 8 and 16 layers)
    c.update({f"disc-h{h}-dx1": ("disc", {"thickness": h, "spacing": 1}) for h in (4, 8, 16)})
    # the discs at twice their ramp (0.1 -> 0.2 s)
    c.update({f"disc-h{h}-ramp0.2": ("disc", {"thickness": h, "duration": 0.2}) for h in (4, 8, 16)})
    return with_ramp(c)


def with_ramp(c: dict, ramp: float = FAST_RAMP) -> dict:
    """The cases c (name -> (kind, options)), each bar case that names no ramp given
    ``ramp`` (its options changed in place)."""
    for kind, opts in c.values():
        if kind == "bar":
            opts.setdefault("duration", ramp)
    return c


def strength_fields(name: str) -> list:
    """A case on the strength fields 1, 2 and 3 (the case names of cases())."""
    return [name, f"{name}-seed2", f"{name}-seed3"]


def bar_on_fields(c: dict, name: str, opts: dict) -> None:
    """Adds to c the bar case ``name`` with ``opts`` on the strength fields 1, 2 and 3
    (named by :func:`strength_fields`; field 1, the default seed, names no seed)."""
    for case, seed in zip(strength_fields(name), (1, 2, 3)):
        c[case] = ("bar", dict(opts, seed=seed) if seed > 1 else dict(opts))


def ramp_fields(ramp: str) -> list:
    """The default bar's cases at a ramp ("0.3", the default, "0.6", "1.2", "2.4") on the strength
    fields 1, 2 and 3."""
    return strength_fields("bar-h8" if ramp == "0.3" else f"bar-h8-ramp{ramp}")


def damping_fields(damping: str) -> list:
    """The default bar's cases at the converged ramp (1.2 s) and a damping ("0.6", the
    default, "0.3", "0.8") on the strength fields 1, 2 and 3."""
    return ramp_fields("1.2") if damping == "0.6" else strength_fields(f"bar-h8-ramp1.2-damping{damping}")


DISCS = ["disc-h4", "disc-h8", "disc-h16"]  # the discs of 4, 8 and 16 mm at dx = 2 mm


def trends(quick: bool) -> dict:
    """name -> the cases it needs."""
    if quick:
        return {"bar-thickness": ["bar-h9", "bar-h12", "bar-h15"]}
    return {
        "bar-thickness": ["bar-h8", "bar-h12", "bar-h16"],
        "bar-thickness-ramp1.2": ["bar-h8-ramp1.2", "bar-h12-ramp1.2", "bar-h16-ramp1.2"],
        "bar-thickness-wall-shear": [f"bar-h{h}-wallshear0.5-ramp1.2" for h in (8, 12, 16)],
        "disc-thickness": DISCS,
        "disc-thickness-dx1": ["disc-h4-dx1", "disc-h8-dx1", "disc-h16-dx1"],
        "disc-thickness-wall-shear": [f"disc-h{h}-wallshear0.5" for h in (4, 8, 16)],
        "disc-rate": DISCS + [f"{c}-ramp0.2" for c in DISCS],
        "rate": ramp_fields("0.3") + ramp_fields("0.6"),
        "rate-slower": ramp_fields("0.6") + ramp_fields("1.2"),
        "rate-slowest": ramp_fields("1.2") + ramp_fields("2.4"),
        "lattice": ["bar-h8", "bar-h8-lattice45"],
        "spacing-h16": strength_fields("bar-h16") + strength_fields("bar-h16-dx1.4"),
        "spacing-h16-fine": ["bar-h16-dx1.4", "bar-h16-dx1.0"],
        "spacing-h16-finest": ["bar-h16-dx1.0", "bar-h16-dx0.8"],
        "rate-h16": strength_fields("bar-h16-dx1.4") + strength_fields("bar-h16-dx1.4-ramp0.6"),
        "rate-h16-slower": strength_fields("bar-h16-dx1.4-ramp0.6")
        + strength_fields("bar-h16-dx1.4-ramp1.2"),
        "rate-h16-dx2": strength_fields("bar-h16") + strength_fields("bar-h16-ramp0.6"),
        "rate-h16-dx2-slower": strength_fields("bar-h16-ramp0.6") + strength_fields("bar-h16-ramp1.2"),
        "rate-h16-dx2-slowest": strength_fields("bar-h16-ramp1.2") + strength_fields("bar-h16-ramp2.4"),
        "sliding-h16-dx2": strength_fields("bar-h16")
        + strength_fields("bar-h16-ramp0.6")
        + strength_fields("bar-h16-ramp1.2")
        + strength_fields("bar-h16-ramp2.4"),
        "sliding-h16-hold": ["bar-h16", "bar-h16-hold0.9"],
        "rate-h16-dx2-wall-shear": strength_fields("bar-h16-wallshear0.5")
        + strength_fields("bar-h16-wallshear0.5-ramp0.6"),
        "rate-h16-dx2-wall-shear-slower": strength_fields("bar-h16-wallshear0.5-ramp0.6")
        + strength_fields("bar-h16-wallshear0.5-ramp1.2"),
        "damping-lower": damping_fields("0.6") + damping_fields("0.3"),
        "damping-higher": damping_fields("0.6") + damping_fields("0.8"),
    }


def base_zone(fields: dict, spacing: float, footprint_area: float, g_i: float) -> dict:
    """The broken zone at the base, from a run's fields.npz: the layers of real particles
    above the base, from the bottom up, of which at least half fractured fully; its
    thickness [mm], the energy its particles dissipated over G_I x the footprint
    (about 1 for one interface crack that dissipates G_I, whatever the spacing), and the
    bottom layer's full fractures per particle (a particle may fracture fully again after
    its reset)."""
    import numpy as np

    z = np.asarray(fields["refPos"])[:, 2]
    layer = np.round((z - z.min()) / spacing).astype(int)
    broken = np.asarray(fields["fullFractures"]) > 0
    n = 0
    while np.any(layer == n) and broken[layer == n].mean() >= 0.5:
        n += 1
    zone = layer < n
    out = {
        "base_zone_mm": 1e3 * n * spacing,
        "base_zone_energy_over_GI": None,
        # how often the bottom layer broke: its full fractures per particle
        "bottom_fractures_per_particle": float(np.mean(np.asarray(fields["fullFractures"])[layer == 0])),
    }
    if "dissipated" in fields and footprint_area > 0:
        out["base_zone_energy_over_GI"] = float(
            np.sum(np.asarray(fields["dissipated"])[zone]) / (g_i * footprint_area)
        )
    return out


def row(case, kind, opts, summ) -> dict:
    """The study's row of a case, with the crack angles and the lattice-axis fraction."""
    r = study.row(case, kind, float(opts["thickness"]), summ["parameters"]["spacing"] * 1e3, summ)
    m = summ["measures"]
    r["options"] = opts
    r["duration_s"] = summ["parameters"]["duration"]
    r["damping"] = summ["parameters"]["damping"]
    r["wall_shear"] = summ["parameters"].get("wall_shear", 0.0)
    r["lattice_angle_deg"] = summ["parameters"].get("lattice_angle", 0.0)
    r["angle_mean_deg"] = m.get("transverse_angle_mean_deg")
    r["angle_max_deg"] = m.get("transverse_angle_max_deg")
    r["angle_signed_deg"] = m.get("transverse_angle_signed_mean_deg")
    r["axis_fraction"] = (m.get("orientation") or {}).get("axis_fraction")
    r["length_per_area_per_m"] = m["total_crack_length_m"] / m["total_area_m2"] if m["total_area_m2"] else 0.0
    r["plugin"] = summ.get("sph", {}).get("plugin")
    r["crack_positions_mm"] = [1e3 * x for x in m.get("transverse_crack_positions_m") or []]
    r["junction_degrees"] = m.get("junction_degrees")
    r.update(energy_per_crack_area(summ))
    return r


def row_with_fields(case, kind, opts, folder: Path) -> dict:
    """:func:`row` of a finished case, with the base zone from its fields.npz."""
    import numpy as np

    from hmsph import runs

    # the measures again from the run's fields, with this checkout's analysis (the same
    # as the run's own unless the analysis changed since)
    summ = runs.reanalyse(folder, write=False) if (folder / "fields.npz").is_file() else None
    summ = summ or run_summary.load(folder / "summary.json")
    r = row(case, kind, opts, summ)
    r.update({"base_zone_mm": None, "base_zone_energy_over_GI": None, "bottom_fractures_per_particle": None})
    r.update({"contraction": None, "contraction_bottom": None})
    if (folder / "fields.npz").is_file() and kind == "bar":
        d = summ["sample"]["dims_m"]
        g = summ["parameters"]["material"]["G_I"]
        fields = dict(np.load(folder / "fields.npz"))
        r.update(base_zone(fields, summ["sample"]["spacing_m"], d["length"] * d["width"], g))
        r["contraction"] = bar_contraction(fields)
        r["contraction_bottom"] = bar_contraction(fields, layer=0)
        if summ["parameters"].get("hold", 0) > 0:
            r["hold_contraction"] = hold_contraction(folder, summ["parameters"]["duration"])
    return r


def hold_contraction(folder: Path, ramp_end: float) -> list:
    """The top's contraction (:func:`bar_contraction`) in each VTK frame of a bar run from
    the end of its ramp on, while it is held at its final shrinkage: [[time s, contraction]]."""
    import xml.etree.ElementTree as ET

    from hmsph.framework import outputs

    out = []
    for ds in ET.parse(folder / "sph-series.pvd").getroot().iter("DataSet"):
        t = float(ds.get("timestep"))
        if t < ramp_end:
            continue
        fields = outputs.read_vtk_frame(folder / ds.get("file"), ("shrinkage",))
        out.append([t, bar_contraction(fields)])
    return out


def bar_contraction(fields: dict, layer: int = -1):
    """How far a layer of a bar's real particles (by default the top, 0 the bottom)
    shortened as a whole over its free shrinkage, from its fields.npz
    (:func:`hmsph.analysis.delamination.contraction`): 0 on a base that holds, 1 for a bar
    that slid freely. None when the measure raises ValueError for these fields: a layer
    with no shrinkage imposed (a drying run read before it shrank), or fields that are
    not a bar's."""
    from hmsph.analysis import delamination

    try:
        return delamination.fields_contraction(fields, layer=layer)
    except ValueError:
        return None


def energy_per_crack_area(summ) -> dict:
    """The energy the cracks dissipated over G_I x the area of the macroscopic cracks:
    the transverse cracks (bar width x their mean depth) and the part of the base the
    soil parted from (the bottom layer's parted fraction x the footprint). About 1 when
    the cracks dissipate G_I per unit area and nothing else dissipates; more when damage
    spreads beyond them. None where the summary lacks what it needs (a disc, an older run)."""
    sph, m = summ.get("sph", {}), summ["measures"]
    e, bottom = sph.get("dissipated_energy_J"), sph.get("bottom_layer")
    cracks = m.get("transverse_cracks")
    none = {"dissipated_J": e, "crack_area_mm2": None, "energy_per_area_over_GI": None}
    if e is None or bottom is None or cracks is None:
        return dict(none, bottom_parted_fraction=None if bottom is None else bottom["parted_fraction"])
    dims = summ["sample"]["dims_m"]
    area = sum(dims["width"] * c["depth_mean"] for c in cracks)
    area += bottom["parted_fraction"] * dims["length"] * dims["width"]
    g = summ["parameters"]["material"]["G_I"]
    return {
        "dissipated_J": e,
        "crack_area_mm2": 1e6 * area,
        "energy_per_area_over_GI": e / (g * area) if area > 0 else None,
        "bottom_parted_fraction": bottom["parted_fraction"],
    }


def _within(a, b, tol) -> tuple:
    """Relative difference |a - b| / b and whether it is within tol (False if undefined)."""
    if a is None or b is None or b == 0:
        return None, False
    d = abs(a - b) / abs(b)
    return d, d <= tol


def _change(a, b):
    """|a - b| / b, 0 when both are 0 (a disc whose top stays whole at both ramps), None
    when only b is 0."""
    if a == 0 and b == 0:
        return 0.0
    return _within(a, b, 0)[0]


def _compare_halves(rows: dict, needed: list, tol: float):
    """The first half of the cases against the second (one strength field each): the half's
    size, the two lists of rows, their counts, mean counts and mean spacings, the relative
    changes of the two means, and whether both are within tol."""
    half = len(needed) // 2
    sides = [rows[c] for c in needed[:half]], [rows[c] for c in needed[half:]]
    n = [[x["transverse_cracks"] for x in side] for side in sides]
    s = [[x["transverse_spacing_mm"] for x in side] for side in sides]
    mean_n = [sum(v) / len(v) for v in n]
    mean_s = [None if None in v else sum(v) / len(v) for v in s]
    dn, okn = _within(mean_n[1], mean_n[0], tol)
    ds, oks = _within(mean_s[1], mean_s[0], tol)
    return half, sides, n, mean_n, mean_s, (dn, ds), okn and oks


def _counts(n: list) -> str:
    """One count as it is, several as the list and their mean."""
    return str(n[0]) if len(n) == 1 else f"{n} (mean {sum(n) / len(n):.2f})"


def check(name: str, rows: dict, needed: list) -> dict:
    """The verdict of one trend: {"trend", "passed", "what"} from the rows of its cases
    (``needed``, as :func:`trends` lists them)."""
    if name in ("bar-thickness", "bar-thickness-ramp1.2", "bar-thickness-wall-shear"):
        r = sorted((rows[c] for c in needed), key=lambda x: x["thickness_mm"])
        n = [x["transverse_cracks"] for x in r]
        s = [x["transverse_spacing_mm"] for x in r]
        ok = (
            all(a >= b for a, b in zip(n, n[1:]))
            and n[0] > n[-1]
            and None not in (s[0], s[-1])
            and s[-1] > s[0]
        )
        what = (
            f"transverse cracks {n} (non-increasing, first > last); mean spacing {_fmt(s)} mm (last > first)"
        )
    elif name in ("disc-thickness", "disc-thickness-dx1", "disc-thickness-wall-shear"):
        r = sorted((rows[c] for c in needed), key=lambda x: x["thickness_mm"])
        q = [x["length_per_area_per_m"] for x in r]
        cif = [x["cif"] for x in r]
        ok = all(a > b for a, b in zip(q, q[1:])) and all(a > b for a, b in zip(cif, cif[1:])) and min(q) > 0
        what = f"crack length per area {_fmt(q)} 1/m and CIF {_fmt(cif, 3)} (both falling, none zero)"
        if name == "disc-thickness-dx1":
            clods = [x["clods"] for x in r]
            y = [degree3_fraction(x.get("junction_degrees")) for x in r]
            ok = ok and min(clods) >= MIN_CLODS and None not in y and min(y) >= MIN_DEGREE3_FRACTION
            what += (
                f"; clods {clods} (each >= {MIN_CLODS}), junctions of degree 3 {_fmt(y, 2)} "
                f"(each >= {MIN_DEGREE3_FRACTION:g})"
            )
    elif name == "disc-rate":
        # each disc at its ramp, then as many at twice it, in the same order
        half = len(needed) // 2
        pairs = [(rows[a], rows[b]) for a, b in zip(needed[:half], needed[half:])]
        d = [[_change(s[key], f[key]) for f, s in pairs] for key in ("length_per_area_per_m", "cif")]
        ok = all(x is not None and x <= RATE_TOLERANCE for x in d[0] + d[1])
        what = (
            f"ramp {pairs[0][0]['duration_s']:g} -> {pairs[0][1]['duration_s']:g} s, discs of "
            f"{_fmt([f['thickness_mm'] for f, _ in pairs], 0)} mm: crack length per area "
            f"{_fmt([f['length_per_area_per_m'] for f, _ in pairs])} -> "
            f"{_fmt([s['length_per_area_per_m'] for _, s in pairs])} 1/m ({', '.join(map(_pct, d[0]))}), "
            f"CIF {_fmt([f['cif'] for f, _ in pairs], 3)} -> {_fmt([s['cif'] for _, s in pairs], 3)} "
            f"({', '.join(map(_pct, d[1]))}); tolerance {RATE_TOLERANCE:.0%} each"
        )
    elif name in (
        "rate",
        "rate-slower",
        "rate-slowest",
        "rate-h16",
        "rate-h16-slower",
        "rate-h16-dx2",
        "rate-h16-dx2-slower",
        "rate-h16-dx2-slowest",
        "rate-h16-dx2-wall-shear",
        "rate-h16-dx2-wall-shear-slower",
        "damping-lower",
        "damping-higher",
    ):
        half, (fast, slow), n, mean_n, mean_s, (dn, ds), ok = _compare_halves(rows, needed, RATE_TOLERANCE)
        if name.startswith("damping"):
            change = (
                f"damping {fast[0]['damping']:g} -> {slow[0]['damping']:g} at the "
                f"{fast[0]['duration_s']:g} s ramp"
            )
        else:
            change = f"ramp {fast[0]['duration_s']:g} -> {slow[0]['duration_s']:g} s"
        what = (
            f"{change}, {half} strength field{'s' if half > 1 else ''}: counts "
            f"{n[0]} -> {n[1]}, mean {_fmt(mean_n[:1], 2)} -> {_fmt(mean_n[1:], 2)} ({_pct(dn)}); "
            f"mean spacing {_fmt(mean_s[:1])} -> {_fmt(mean_s[1:])} mm ({_pct(ds)}); "
            f"tolerance {RATE_TOLERANCE:.0%}"
        )
    elif name in ("spacing-h16", "spacing-h16-fine", "spacing-h16-finest"):
        # the cases at the coarser spacing, then as many at the finer (one strength field each)
        compared = _compare_halves(rows, needed, SPACING_TOLERANCE)
        half, (coarse, fine), n, mean_n, mean_s, (dn, ds), ok = compared
        fields = f", {half} strength fields" if half > 1 else ""
        what = (
            f"dx {coarse[0]['spacing_mm']:g} -> {fine[0]['spacing_mm']:g} mm{fields}: "
            f"count {_counts(n[0])} -> {_counts(n[1])} ({_pct(dn)}), "
            f"mean spacing {_fmt(mean_s[:1])} -> {_fmt(mean_s[1:])} mm ({_pct(ds)}); "
            f"tolerance {SPACING_TOLERANCE:.0%}"
        )
    elif name == "sliding-h16-dx2":
        ramps = by_ramp(rows, needed)
        slid = [[r["contraction"] for r in fields] for fields in zip(*ramps)]  # per field, over the ramps
        counts = [[r["transverse_cracks"] for r in ramp] for ramp in ramps]
        mean_n = [sum(n) / len(n) for n in counts]
        # the slip is above the bottom layer: the top shortens at least twice as much
        above = [r.get("contraction_bottom") for ramp in ramps for r in ramp]
        tops = [r["contraction"] for ramp in ramps for r in ramp]
        ok = (
            all(None not in c and all(a < b for a, b in zip(c, c[1:])) for c in slid)
            and all(a >= b for a, b in zip(mean_n, mean_n[1:]))
            and None not in above + tops
            and all(t >= 2 * b for t, b in zip(tops, above))
        )
        durations = ", ".join(format(ramp[0]["duration_s"], "g") for ramp in ramps)
        what = (
            f"ramps {durations} s: the top's contraction over its free shrinkage on each of "
            f"{len(slid)} strength fields "
            + "; ".join(_fmt(c, 2) for c in slid)
            + f" (growing with the ramp on each); the bottom layer's {_fmt(above, 2)} (each at most half the "
            f"top's); mean count {_fmt(mean_n, 2)} (not growing)"
        )
    elif name == "sliding-h16-hold":
        # the bar at the end of its ramp, and the same bar held at its final shrinkage
        ramp, held = (rows[c] for c in needed)
        slid = [ramp["contraction"], held["contraction"]]
        counts = [ramp["transverse_cracks"], held["transverse_cracks"]]
        # the slide while it holds, and whether it stopped: the last two frames within HOLD_SETTLED
        history = held.get("hold_contraction") or []
        settled = len(history) >= 2 and abs(history[-1][1] - history[-2][1]) <= HOLD_SETTLED
        ok = (
            None not in slid and slid[1] >= HOLD_SLIDE_FACTOR * slid[0] and counts[0] == counts[1] and settled
        )
        what = (
            f"held {held['options'].get('hold', 0):g} s at its final shrinkage after the "
            f"{ramp['duration_s']:g} s ramp: the top's contraction {_fmt(slid[:1], 3)} -> "
            f"{_fmt(slid[1:], 3)} (at least {HOLD_SLIDE_FACTOR:g}x), transverse cracks {counts[0]} -> "
            f"{counts[1]} (the same); while held, at t = "
            + ", ".join(f"{t:.2f}" for t, _ in history[:: max(1, len(history) // 6)])
            + " s: "
            + _fmt([c for _, c in history[:: max(1, len(history) // 6)]], 3)
            + f", the last two frames {'within' if settled else 'not within'} {HOLD_SETTLED:g}"
            + (" (it stopped)" if settled else " (still sliding)")
        )
    elif name == "lattice":
        a, b = (rows[c] for c in needed)
        dn, okn = _within(b["transverse_cracks"], a["transverse_cracks"], LATTICE_TOLERANCE)
        ds, oks = _within(b["transverse_spacing_mm"], a["transverse_spacing_mm"], LATTICE_TOLERANCE)
        angles = [x["angle_mean_deg"] for x in (a, b)]
        signed = [x["angle_signed_deg"] for x in (a, b)]
        oka = (
            None not in angles + signed
            and abs(angles[1] - angles[0]) <= ANGLE_TOLERANCE_DEG
            and max(abs(v) for v in signed) <= ANGLE_TOLERANCE_DEG
        )
        ok = okn and oks and oka
        what = (
            f"lattice 0 -> 45 deg: count {a['transverse_cracks']} -> {b['transverse_cracks']} ({_pct(dn)}), "
            f"spacing ({_pct(ds)}), tolerance {LATTICE_TOLERANCE:.0%}; mean |crack angle| {_fmt(angles)} deg "
            f"(differing by <= {ANGLE_TOLERANCE_DEG:g}), mean signed angle {_fmt(signed)} deg "
            f"(within {ANGLE_TOLERANCE_DEG:g} of 0)"
        )
    else:
        raise ValueError(f"unknown trend {name!r}")
    return {"trend": name, "passed": bool(ok), "what": what}


def by_ramp(rows: dict, needed: list) -> list:
    """The rows of ``needed`` grouped by ramp, in their order: consecutive cases of one ramp
    form a group (the same strength fields in each group, in the same order)."""
    ramps = []
    for c in needed:
        if ramps and rows[c]["duration_s"] == ramps[-1][0]["duration_s"]:
            ramps[-1].append(rows[c])
        else:
            ramps.append([rows[c]])
    return ramps


def plot_sliding(rows: dict, needed: list, path: Path) -> bool:
    """The sliding trend's figure: per strength field, the top's and the bottom layer's
    contraction over their free shrinkage and the transverse-crack count against the ramp.
    False (and no file) when a case of the trend or its measure is missing."""
    if not all(c in rows and rows[c].get("contraction") is not None for c in needed):
        return False
    from matplotlib.figure import Figure

    ramps = by_ramp(rows, needed)
    fig = Figure(figsize=(10, 4), layout="constrained")
    a, b = fig.subplots(1, 2)
    for k, rs in enumerate(zip(*ramps)):
        field, colour = k + 1, f"C{k}"
        x = [r["duration_s"] for r in rs]
        a.plot(x, [r["contraction"] for r in rs], "o-", color=colour, label=f"field {field}: top layer")
        a.plot(
            x,
            [r["contraction_bottom"] for r in rs],
            "s--",
            color=colour,
            label=f"field {field}: bottom layer",
        )
        # the fields' counts are often equal: each drawn a little apart to show all three
        shift = 0.06 * (field - 2)
        b.plot(x, [r["transverse_cracks"] + shift for r in rs], "o-", color=colour, label=f"field {field}")
    durations = [ramp[0]["duration_s"] for ramp in ramps]
    for ax, ylabel in ((a, "contraction / free linear shrinkage"), (b, "transverse cracks")):
        ax.set_xscale("log", base=2)
        ax.set_xticks(durations, [f"{x:g}" for x in durations])
        ax.minorticks_off()
        ax.set_xlabel("ramp [s]")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    b.set_ylim(bottom=0)
    a.set_title("how far the bar shortened as a whole")
    b.set_title("cracks across the bar (fields 1, 3 drawn 0.06 off)")
    fig.suptitle(f"{rows[needed[0]]['thickness_mm']:g} mm bar at dx = {rows[needed[0]]['spacing_mm']:g} mm")
    fig.savefig(path, dpi=110)
    return True


def with_previous(rows: dict, all_cases: dict, path: Path, failed: list) -> dict:
    """rows, completed by the rows of an earlier results.json for the cases that have none
    (and did not fail now); each such row records the commit it came from (that of the
    study it was first run in, if that study's row said so already)."""
    if not path.is_file():
        return rows
    data = json.loads(path.read_text())
    earlier = {r["case"]: r for r in data["rows"]}
    out = {}
    for case in all_cases:
        if case in rows:
            out[case] = rows[case]
        elif case in earlier and case not in failed:
            first = earlier[case].get("from_results") or data.get("commit")
            out[case] = {**earlier[case], "from_results": first}
    return out


def degree3_fraction(degrees) -> float | None:
    """The share of junctions of degree 3 in a junction-degree histogram ({degree: count});
    None without junctions."""
    if not degrees:
        return None
    total = sum(degrees.values())
    return sum(v for k, v in degrees.items() if int(k) == 3) / total if total else None


def _fmt(values, digits=1):
    return "[" + ", ".join("-" if v is None else f"{v:.{digits}f}" for v in values) + "]"


def _pct(d):
    return "-" if d is None else f"{100 * d:.1f} %"


def commit() -> str:
    """The checkout's commit when the trends are checked, with '+changes' when the tree
    differs from it. A case read from an earlier run may have run on another commit: its
    summary.json names the plugin it ran with (``sph.plugin``)."""
    return run_summary.commit(ROOT)


def command(yade, kind, opts, folder, threads):
    script = ROOT / "scripts" / ("werribee.py" if kind == "bar" else "disc.py")
    args = []
    for k, v in opts.items():
        args += [f"--{k}", f"{v:g}" if isinstance(v, (int, float)) else str(v)]
    args += ["--out", str(folder), "--threads", str(threads), "--progress-period", "60"]
    return child.script_command(yade, script, args)


def markdown(rows: list, verdicts: list, head: str) -> str:
    lines = [f"Cases and trends of `scripts/validate.py`, commit {head}."]
    earlier = sorted({r["from_results"] for r in rows if r.get("from_results")})
    if earlier:
        lines[0] += f" The cases marked * are those of the earlier results of commit {', '.join(earlier)}."
    marked = [{**r, "case": r["case"] + ("*" if r.get("from_results") else "")} for r in rows]
    lines += ["", study.table(marked), ""]
    lines += [
        "| case | ramp [s] | damping | lattice [deg] | mean / max crack angle [deg] | lattice-axis fraction "
        "| bottom layer parted | dissipated / (G_I x crack area) | broken zone at the base [mm] "
        "| its energy / (G_I x footprint) | bottom layer's full fractures per particle "
        "| contraction / free shrinkage, top / bottom layer |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in marked:
        ang = "-" if r["angle_mean_deg"] is None else f"{r['angle_mean_deg']:.1f} / {r['angle_max_deg']:.1f}"
        ax = "-" if r["axis_fraction"] is None else f"{r['axis_fraction']:.2f}"
        ramp, lattice = r["duration_s"], r["lattice_angle_deg"]
        parted, ratio = r.get("bottom_parted_fraction"), r.get("energy_per_area_over_GI")
        parted = "-" if parted is None else f"{100 * parted:.0f} %"
        ratio = "-" if ratio is None else f"{ratio:.2f}"
        zone, ez = r.get("base_zone_mm"), r.get("base_zone_energy_over_GI")
        zone = "-" if zone is None else f"{zone:g}"
        ez = "-" if ez is None else f"{ez:.2f}"
        broken = (
            "-"
            if r.get("bottom_fractures_per_particle") is None
            else f"{r['bottom_fractures_per_particle']:.2f}"
        )
        slid = [r.get(k) for k in ("contraction", "contraction_bottom")]
        slid = " / ".join("-" if v is None else f"{v:.3f}" for v in slid)
        lines.append(
            f"| {r['case']} | {ramp:g} | {r['damping']:g} | {lattice:g} | {ang} | {ax} | {parted} | {ratio} "
            f"| {zone} | {ez} | {broken} | {slid} |"
        )
    lines += ["", "| trend | verdict | measured |", "|---|---|---|"]
    for v in verdicts:
        lines.append(f"| {v['trend']} | {'passed' if v['passed'] else 'FAILED'} | {v['what']} |")
    return "\n".join(lines) + "\n"


def argument_parser():
    p = argparse.ArgumentParser(prog="scripts/validate.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="coarse bars of 9, 12 and 15 mm only (minutes)")
    p.add_argument("--out", default=None, help="output folder (default out/validate or out/validate-quick)")
    p.add_argument("--cases", nargs="+", default=None, help="run only these cases (default: all)")
    p.add_argument(
        "--yade", default=None, help="YADE command of the cases (default: see hmsph.framework.child)"
    )
    p.add_argument("--threads", type=int, default=2, help="threads of each case (default 2)")
    p.add_argument("--redo", action="store_true", help="run cases whose summary.json exists again")
    p.add_argument("--dry-run", action="store_true", help="print the commands only")
    p.add_argument(
        "--previous",
        default=None,
        help="results.json whose rows stand in for cases without a folder (default "
        f"{PREVIOUS.relative_to(ROOT)}; none with --quick; 'none': none)",
    )
    return p


def run_cases(all_cases: dict, wanted: list, out: Path, make_command, read_row, *, redo: bool, dry_run: bool):
    """Runs the ``wanted`` cases of ``all_cases`` (name -> (kind, options)) in child YADE
    processes, each into out/<case>: those asked for first, in the order asked, each only
    if its summary.json is missing (or ``redo``); then reads every case that has one.
    make_command(kind, options, folder) is a case's command, read_row(case, kind,
    options, folder) its row. ``dry_run`` prints the commands only. Returns (rows in the
    cases' order, the cases that failed)."""
    rows, failed = {}, []
    for case in wanted + [c for c in all_cases if c not in wanted]:
        kind, opts = all_cases[case]
        folder = out / case
        cmd = make_command(kind, opts, folder)
        if dry_run:
            print(" ".join(shlex.quote(c) for c in cmd))
            continue
        if case in wanted and (redo or not (folder / "summary.json").is_file()):
            say(f"== {case}: {' '.join(shlex.quote(c) for c in cmd)}")
            ran = child.run(cmd, on_line=say, log=None)
            if ran.returncode != 0:
                print(f"== {case} failed ({ran.reason})", file=sys.stderr)
                failed.append(case)
                continue
            say(f"== {case} done in {ran.wall_s:.0f} s")
        if (folder / "summary.json").is_file():
            rows[case] = read_row(case, kind, opts, folder)
    return {c: rows[c] for c in all_cases if c in rows}, failed


def report(verdicts: list, failed: list) -> int:
    """Prints each trend's verdict and the cases that did not run; the exit code: 2 when a
    case did not run, else 1 when a trend failed, else 0."""
    for v in verdicts:
        print(f"{'passed' if v['passed'] else 'FAILED'}: {v['trend']}: {v['what']}")
    if failed:
        print(f"cases that did not run: {' '.join(failed)}", file=sys.stderr)
        return 2
    return 0 if all(v["passed"] for v in verdicts) else 1


def main(argv=None) -> int:
    a = argument_parser().parse_args(argv)
    all_cases = cases(a.quick)
    wanted = a.cases or list(all_cases)
    unknown = [c for c in wanted if c not in all_cases]
    if unknown:
        argument_parser().error(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(all_cases)}")
    out = Path(a.out or ("out/validate-quick" if a.quick else "out/validate"))
    yade = child.yade_command(a.yade)
    head = commit()
    rows, failed = run_cases(
        all_cases,
        wanted,
        out,
        lambda kind, opts, folder: command(yade, kind, opts, folder, a.threads),
        row_with_fields,
        redo=a.redo,
        dry_run=a.dry_run,
    )
    if a.dry_run:
        return 0
    previous = a.previous or ("none" if a.quick else str(PREVIOUS))
    if previous != "none":
        rows = with_previous(rows, all_cases, Path(previous), failed)
    verdicts = []
    for name, needed in trends(a.quick).items():
        if all(c in rows for c in needed):
            verdicts.append(check(name, rows, needed))
    out.mkdir(parents=True, exist_ok=True)
    result = {"commit": head, "quick": a.quick, "rows": list(rows.values()), "trends": verdicts}
    (out / "results.json").write_text(json.dumps(result, indent=2) + "\n")
    text = markdown(list(rows.values()), verdicts, head)
    (out / "validation.md").write_text(text)
    # the thickness figure of the dx = 2 mm trios (the trends' own cases, whatever else ran)
    trio = [c for t in ("bar-thickness", "disc-thickness") for c in trends(a.quick).get(t, []) if c in rows]
    study.plot([rows[c] for c in trio], out / "thickness.png")
    if not a.quick:
        plot_sliding(rows, trends(False)["sliding-h16-dx2"], out / "sliding.png")
    print(text)
    return report(verdicts, failed)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
