"""The command line of scripts/dem_werribee.py: options (mm), yade-batch table defaults,
and the whole run (layout, calibration, scene, drying, outputs)."""

from __future__ import annotations

import argparse
import math
import sys
import time

from hmsph.framework import batch, checks, outputs, threads
from hmsph.framework import summary as run_summary
from hmsph.framework.progress import say

from .calibration import calibrate
from .defaults import DEFAULTS
from .drying import crack_maps, crack_state, shrink, summary
from .scene import _yade, bar_layout, build_bar

#: The options given in mm on the command line (and in a yade-batch table).
_LENGTHS = ("thickness", "spacing", "length", "width")


def argument_parser(defaults: dict | None = None) -> argparse.ArgumentParser:
    """The command line of scripts/dem_werribee.py (lengths in mm). ``defaults``
    (SI, keys of :data:`DEFAULTS`) override the built-in defaults, e.g. from
    ``yade.params.table``."""
    d = dict(DEFAULTS)
    d.update(defaults or {})
    mm = 1e3
    p = argparse.ArgumentParser(
        prog="yade scripts/dem_werribee.py",
        description="The drying Werribee bar with YADE's DEM (bonded JCFpm spheres); "
        "writes summary.json, crack maps (PNG) and a VTK file to --out.",
    )
    p.add_argument(
        "--thickness",
        type=float,
        default=d["thickness"] * mm,
        help="bar thickness h [mm] (default %(default)g)",
    )
    p.add_argument(
        "--spacing",
        type=float,
        default=d["spacing"] * mm,
        help="sphere diameter = lattice spacing [mm] (default %(default)g)",
    )
    p.add_argument(
        "--length", type=float, default=d["length"] * mm, help="bar length L [mm] (default %(default)g)"
    )
    p.add_argument(
        "--width", type=float, default=d["width"] * mm, help="bar width b [mm] (default %(default)g)"
    )
    p.add_argument(
        "--shrinkage",
        type=float,
        default=d["shrinkage"],
        help="final volumetric shrinkage, negative (default %(default)g)",
    )
    p.add_argument(
        "--duration", type=float, default=d["duration"], help="ramp duration [s] (default %(default)g)"
    )
    p.add_argument(
        "--hold",
        type=float,
        default=d["hold"],
        help="time held at the final shrinkage [s] (default %(default)g)",
    )
    p.add_argument(
        "--gwc", type=float, default=d["gwc"], help="water content of the clay [%%] (default %(default)g)"
    )
    p.add_argument(
        "--damping", type=float, default=d["damping"], help="NewtonIntegrator damping (default %(default)g)"
    )
    p.add_argument(
        "--scatter",
        type=float,
        default=d["scatter"],
        help="relative std of the bond strengths (default %(default)g)",
    )
    p.add_argument(
        "--seed", type=int, default=d["seed"], help="seed of the strength scatter (default %(default)d)"
    )
    p.add_argument(
        "--density-scale",
        "--mass-scaling",
        dest="density_scale",
        type=float,
        default=d["density_scale"],
        help="mass scaling: density x k >= 1, time step x sqrt(k) (default %(default)g)",
    )
    p.add_argument(
        "--timestep-safety",
        type=float,
        default=d["timestep_safety"],
        help="fraction of the critical time step (default %(default)g)",
    )
    p.add_argument(
        "--modulus",
        choices=("biaxial", "young"),
        default=d["modulus"],
        help="lattice modulus E/(1-nu) or E (default %(default)s)",
    )
    p.add_argument(
        "--new-contacts",
        action=argparse.BooleanOptionalAction,
        default=bool(d["new_contacts"]),
        help="keep detecting new contacts after bonding (default %(default)s)",
    )
    p.add_argument("--threads", type=int, default=d["threads"], help="OpenMP threads (default: YADE's -j)")
    p.add_argument("--out", default=d["out"], help="output folder (default %(default)s)")
    p.add_argument(
        "--vtk",
        action=argparse.BooleanOptionalAction,
        default=bool(d["vtk"]),
        help="write a VTK file of the spheres (default %(default)s)",
    )
    p.add_argument(
        "--progress-period",
        type=float,
        default=d["progress_period"],
        help="wall seconds between progress lines (default %(default)g)",
    )
    return p


def parse_options(argv=None, defaults: dict | None = None) -> dict:
    """Parse and check the command line; returns the options in SI units (keys of
    :data:`DEFAULTS`). Raises ValueError naming the option on bad input (and before
    anything is built)."""
    ns = argument_parser(defaults).parse_args(argv)
    mm = 1e-3
    opts = {
        "thickness": ns.thickness * mm,
        "spacing": ns.spacing * mm,
        "length": ns.length * mm,
        "width": ns.width * mm,
        "shrinkage": ns.shrinkage,
        "duration": ns.duration,
        "hold": ns.hold,
        "gwc": ns.gwc,
        "damping": ns.damping,
        "scatter": ns.scatter,
        "seed": ns.seed,
        "density_scale": ns.density_scale,
        "timestep_safety": ns.timestep_safety,
        "modulus": ns.modulus,
        "new_contacts": ns.new_contacts,
        "threads": ns.threads,
        "out": ns.out,
        "vtk": ns.vtk,
        "progress_period": ns.progress_period,
        "shrink_every": DEFAULTS["shrink_every"],
    }
    for name in _LENGTHS:
        checks.positive(f"--{name}", getattr(ns, name), "mm")
    for name in ("thickness", "width", "length"):
        if ns.spacing > getattr(ns, name) * (1 + 1e-12):
            raise ValueError(
                f"--spacing {ns.spacing:g} mm is larger than --{name} "
                f"{getattr(ns, name):g} mm: the bar needs at least one "
                f"particle across its {name}"
            )
    checks.shrinkage("--shrinkage", ns.shrinkage)
    checks.positive("--duration", ns.duration, "s")
    checks.non_negative("--hold", ns.hold, "s")
    checks.in_range("--damping", ns.damping, 0, 1)
    checks.in_range("--scatter", ns.scatter, 0, 1, high_open=False)
    checks.in_range("--density-scale", ns.density_scale, 1, math.inf)
    checks.in_range("--timestep-safety", ns.timestep_safety, 0, 1, low_open=True, high_open=False)
    if ns.threads is not None:
        checks.integer("--threads", ns.threads, 1)
    checks.positive("--progress-period", ns.progress_period, "s")
    from hmsph import materials

    try:
        materials.werribee_clay(ns.gwc)
    except ValueError as e:
        raise ValueError(f"--gwc: {e}") from None
    return opts


def table_defaults() -> dict:
    """Defaults from ``yade.params.table`` (yade-batch), in SI units.

    Under yade-batch (YADE_BATCH set) the table line is read with
    ``utils.readParamsFromTable``; its columns may be any option name with dashes as
    underscores (lengths in mm, as on the command line). A table without an ``out``
    column writes each line to ``out/dem_werribee-<description>``
    (:func:`hmsph.framework.outputs.batch_folder`). Returns {} outside a batch."""
    out = batch.table_defaults(DEFAULTS, _LENGTHS, unknown_ok=False)
    if batch.in_batch() and "out" not in batch.table_columns():
        out["out"] = outputs.batch_folder(DEFAULTS["out"])
    return out


def run(opts: dict, *, progress=say) -> dict:
    """The whole DEM run: layout, calibration, scene, drying, crack maps, outputs.

    ``opts`` as returned by :func:`parse_options` (SI units). Resets the current
    scene. Writes to ``opts["out"]``: summary.json, dem_crack_maps.png (top and side
    view), dem_spheres-*.vtk (if ``opts["vtk"]``). Returns the summary dict.
    """
    from hmsph import analysis

    o = dict(DEFAULTS)
    o.update(opts)
    layout, mat, calib = _lattice(o)  # bad options raise before anything is written
    out = outputs.make(o["out"])
    scene, build_s = _scene(layout, mat, calib, o)
    if progress:
        progress(_describe(scene, o, build_s))
    result = shrink(
        scene,
        o["shrinkage"],
        o["duration"],
        hold=o["hold"],
        every=o["shrink_every"],
        progress=progress,
        progress_period=o["progress_period"],
    )
    state = crack_state(scene)
    maps = crack_maps(scene, state)
    measures = analysis.crack_measures(maps)
    summ = summary(scene, result, measures, state=state, extra={"build_time_s": build_s})
    _write_outputs(out, scene, maps, summ, vtk=o["vtk"])
    if progress:
        m = measures
        progress(
            f"done: {summ['broken_bonds']} broken bonds, first crack at shrinkage "
            f"{summ['first_crack_shrinkage']}, {m['n_transverse_cracks']} transverse cracks, "
            f"CIF {m['crack_intensity_factor']:.3f}, crack length "
            f"{m['total_crack_length_m']*1e3:.1f} mm; wall {summ['wall_time_s']:.1f} s; "
            f"outputs in {out}"
        )
    return summ


def _lattice(o: dict):
    """The layout, the clay and the calibration of the options ``o`` (SI)."""
    from hmsph import materials

    layout = bar_layout(o["thickness"], o["spacing"], length=o["length"], width=o["width"])
    mat = materials.werribee_clay(o["gwc"])
    calib = calibrate(
        mat,
        o["spacing"],
        modulus=o["modulus"],
        mass_scaling=o["density_scale"],
        timestep_safety=o["timestep_safety"],
    )
    return layout, mat, calib


def _scene(layout, mat, calib, o: dict):
    """The bonded bar in a reset scene, with the run's options ``o`` in its
    parameters; returns (the DemScene, build seconds)."""
    O, _, _ = _yade()
    O.reset()
    t_build = time.time()
    scene = build_bar(
        layout,
        calib,
        scatter=o["scatter"],
        seed=o["seed"],
        damping=o["damping"],
        new_contacts=o["new_contacts"],
        threads=o["threads"],
    )
    scene.parameters.update(
        {
            "shrinkage": o["shrinkage"],
            "duration_s": o["duration"],
            "hold_s": o["hold"],
            "gwc": o["gwc"],
            "density_scale": o["density_scale"],
            "modulus": o["modulus"],
            "timestep_safety": o["timestep_safety"],
            "shrink_every": o["shrink_every"],
            "material": mat.as_dict(),
            "base": "one layer of fixed spheres under the bar, unbreakable bonds",
            "free_faces": "sides and top",
        }
    )
    return scene, time.time() - t_build


def _describe(scene, o: dict, build_s: float) -> str:
    """The line that describes the built bar: size, spheres, bonds, dt, steps, threads."""
    O, _, _ = _yade()
    layout = scene.layout
    return (
        f"DEM bar {layout.dims['length']*1e3:g} x {layout.dims['width']*1e3:g} x "
        f"{layout.dims['thickness']*1e3:g} mm, spacing {layout.spacing*1e3:g} mm: "
        f"{layout.n_real} spheres + {layout.n_fixed} fixed, {scene.n_bonds} bonds, "
        f"dt {O.dt:.3e} s, {int(math.ceil((o['duration'] + o['hold']) / O.dt))} steps, "
        f"{O.numThreads} thread(s) (built in {build_s:.1f} s)"
    )


def _write_outputs(out, scene, maps, summ: dict, *, vtk: bool) -> None:
    """summary.json, dem_crack_maps.png and (``vtk``) dem-spheres-*.vtk in ``out``."""
    from hmsph import plots

    run_summary.save(summ, out / "summary.json")
    layout, measures = scene.layout, summ["measures"]
    title = (
        f"DEM (JCFpm), h = {layout.dims['thickness']*1e3:g} mm, dx = {layout.spacing*1e3:g} mm, "
        f"shrinkage {summ['final_shrinkage']:+.3f}: "
        f"{measures.get('n_transverse_cracks')} transverse cracks"
    )
    plots.save_crack_maps(
        maps, out / "dem_crack_maps.png", title=title, value_label="damage index (broken / initial bonds)"
    )
    if vtk:
        from yade import export

        exporter = export.VTKExporter(str(out / "dem"))
        exporter.exportSpheres(
            ids=[int(i) for i in scene.ids],
            what={
                "damage": "b.state.damageIndex",
                "brokenBonds": "b.state.nbBrokenBonds",
                "displacement": "b.state.pos - b.state.refPos",
            },
        )


def main(argv=None) -> dict:
    """The command line of ``scripts/dem_werribee.py``: options (yade-batch table
    defaults, then ``argv``, default sys.argv[1:]), checks (a one-line error and exit
    status 2 on bad input), YADE restarted with -jN when ``--threads`` asks for more
    threads than it has, then the run; returns the summary."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        opts = parse_options(argv, defaults=table_defaults())
    except ValueError as e:
        print(f"dem_werribee.py: error: {e}", file=sys.stderr, flush=True)
        raise SystemExit(2)
    if not threads.ensure(threads.requested(opts["threads"])):
        from yade import O

        print(
            f"warning: --threads {opts['threads']} but YADE runs with {O.numThreads} thread(s); "
            f"start it as `yade -j{opts['threads']} ...`",
            flush=True,
        )
    return run(opts)
