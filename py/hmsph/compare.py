"""DEM versus SPH on the same drying bar (``scripts/compare.py``; doc/validation.md,
section "DEM versus SPH").

:func:`main` runs both models on the same Werribee bar with the same options, each in
its own child YADE process (``yade -jN -n -x scripts/werribee.py ...`` and ``yade -jN
-n -x scripts/dem_werribee.py ...``; which yade: ``--yade``, else $HMSPH_YADE, else the
build tree's yade-hmsph, else Debian's yade, see :mod:`hmsph.framework.child`), so that
the wall time and the peak memory of each are its own; their progress lines are passed
through, prefixed by the model. ``--from-outputs SPH_DIR DEM_DIR``
reads saved outputs instead. Either way, the crack maps of both models are rebuilt
from their outputs (SPH: ``fields.npz``; DEM: the ``dem-spheres-*.vtk`` file) and
measured again with the same :func:`hmsph.analysis.crack_measures`, so that the two
columns use one definition of every measure. Writes ``comparison.md``,
``comparison.json`` and ``comparison.png`` (the two crack maps,
:func:`hmsph.plots.save_comparison`) to ``--out``.

A run that fails (non-zero exit status, killed, timed out, or no summary.json) is
reported on stderr and in the table (status row); the other model's results are still
shown, and the exit status is 1.

No YADE import at module level: the comparison itself needs only numpy, scipy and
matplotlib; YADE runs in the child processes.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import shlex
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hmsph import dem, runs
from hmsph.framework import checks, child, outputs
from hmsph.framework import summary as run_summary
from hmsph.framework.child import yade_command

__all__ = [
    "MODELS",
    "DEFAULTS",
    "ROWS",
    "ModelResult",
    "argument_parser",
    "parse_options",
    "SHARED",
    "child_arguments",
    "check_child_arguments",
    "yade_command",
    "run_child",
    "read_outputs",
    "sph_maps",
    "dem_maps",
    "read_vtk_spheres",
    "table_rows",
    "markdown",
    "write_outputs",
    "compare",
    "main",
]

#: The two models, in the order of the table's columns.
MODELS = ("SPH", "DEM")
_SCRIPTS = {"SPH": "werribee.py", "DEM": "dem_werribee.py"}
_SUBDIR = {"SPH": "sph", "DEM": "dem"}
_LABEL = {"SPH": "Fracturing SPH (hmsph)", "DEM": "DEM (YADE JCFpm)"}

#: The options both scripts take, under the same name (lengths in mm on the command
#: line), in the order of the DEM's options: those of :data:`hmsph.dem.DEFAULTS` that
#: :data:`hmsph.runs.DEFAULTS` ["bar"] has too, but the output folder.
#: ``seed`` is left out: the DEM's draws its packing, the SPH's its strength field, so
#: each goes to its own model (``--dem-args``, ``--sph-args``).
SHARED = tuple(k for k in dem.DEFAULTS if k in runs.DEFAULTS["bar"] and k not in ("out", "seed"))

#: Defaults (SI), given to both models: the SPH bar's (doc/werribee.md), except that
#: each run gets 2 threads and prints a progress line every 10 s.
DEFAULTS = dict({k: runs.DEFAULTS["bar"][k] for k in SHARED}, threads=2, progress_period=10.0)
_LENGTHS = ("length", "width", "thickness", "spacing")


# ------------------------------------------------------------------ command line


def argument_parser() -> argparse.ArgumentParser:
    mm = 1e3
    d = DEFAULTS
    p = argparse.ArgumentParser(
        prog="yade scripts/compare.py",
        description="DEM versus SPH on the same drying Werribee bar: runs scripts/werribee.py "
        "and scripts/dem_werribee.py with the same options (each in its own YADE "
        "process), or reads their saved outputs, and writes a side-by-side table "
        "(comparison.md, comparison.json) and the two crack maps (comparison.png).",
        epilog="Lengths are in mm. Model-specific options go through --sph-args and --dem-args, "
        "e.g. --sph-args='--crack-threshold 0.3' --dem-args='--scatter 0.05'.",
    )
    a = p.add_argument
    a(
        "--thickness",
        type=float,
        default=d["thickness"] * mm,
        help="bar thickness h [mm] (default %(default)g)",
    )
    a(
        "--spacing",
        type=float,
        default=d["spacing"] * mm,
        help="particle spacing = sphere diameter [mm] (default %(default)g)",
    )
    a("--length", type=float, default=d["length"] * mm, help="bar length L [mm] (default %(default)g)")
    a("--width", type=float, default=d["width"] * mm, help="bar width b [mm] (default %(default)g)")
    a(
        "--shrinkage",
        type=float,
        default=d["shrinkage"],
        help="final volumetric shrinkage, negative (default %(default)g)",
    )
    a("--duration", type=float, default=d["duration"], help="ramp time [s] (default %(default)g)")
    a(
        "--hold",
        type=float,
        default=d["hold"],
        help="time held at the final shrinkage [s] (default %(default)g)",
    )
    a(
        "--gwc",
        type=float,
        default=d["gwc"],
        help="water content of the Werribee clay [%%] (default %(default)g)",
    )
    a(
        "--damping",
        type=float,
        default=d["damping"],
        help="NewtonIntegrator local damping (default %(default)g)",
    )
    a(
        "--density-scale",
        type=float,
        default=d["density_scale"],
        help="mass scaling: density x k, time step x sqrt(k) (default %(default)g)",
    )
    a("--threads", type=int, default=d["threads"], help="OpenMP threads of each run (default %(default)d)")
    a(
        "--progress-period",
        type=float,
        default=d["progress_period"],
        help="wall seconds between the runs' progress lines (default %(default)g)",
    )
    a(
        "--sph-args",
        action="append",
        default=[],
        metavar="ARGS",
        help="more options for scripts/werribee.py (one string, split like a shell; repeatable)",
    )
    a(
        "--dem-args",
        action="append",
        default=[],
        metavar="ARGS",
        help="more options for scripts/dem_werribee.py (one string, split like a shell; repeatable)",
    )
    a(
        "--from-outputs",
        nargs=2,
        metavar=("SPH_DIR", "DEM_DIR"),
        help="compare saved outputs (the --out folders of the two scripts) instead of running",
    )
    a(
        "--yade",
        help="the yade command of the child runs (default: $HMSPH_YADE, else the build tree's "
        "yade-hmsph, else Debian's yade)",
    )
    a("--timeout", type=float, default=None, help="wall seconds after which a run is stopped (default: none)")
    a("--out", default=None, help="output folder (default out/compare-h<h>-dx<dx>)")
    return p


def parse_options(argv=None) -> dict:
    """The command line in SI units, checked (ValueError naming the option).

    Keys: those of :data:`DEFAULTS`, ``sph_args``, ``dem_args`` (lists of strings),
    ``from_outputs`` (None or two paths), ``yade``, ``timeout``, ``out`` (resolved)."""
    ns = argument_parser().parse_args(argv)
    o = {}
    for key in SHARED:
        v = getattr(ns, key)
        o[key] = v * 1e-3 if key in _LENGTHS else v
    for key in ("length", "width", "thickness", "spacing", "duration", "progress_period"):
        checks.positive(f"--{key.replace('_', '-')}", getattr(ns, key), "mm" if key in _LENGTHS else "s")
    checks.non_negative("--hold", ns.hold, "s")
    checks.integer("--threads", ns.threads, 1)
    if ns.timeout is not None:
        checks.positive("--timeout", ns.timeout, "s")
    o["sph_args"] = [t for s in ns.sph_args for t in shlex.split(s)]
    o["dem_args"] = [t for s in ns.dem_args for t in shlex.split(s)]
    for model, extra in (("SPH", o["sph_args"]), ("DEM", o["dem_args"])):
        for t in extra:
            if t.split("=", 1)[0] in ("--out",):
                raise ValueError(f"--{model.lower()}-args: {t} is set by compare.py (use --out)")
    o["from_outputs"] = [str(Path(p)) for p in ns.from_outputs] if ns.from_outputs else None
    o["yade"] = ns.yade
    o["timeout"] = ns.timeout
    o["out"] = (
        str(Path(ns.out))
        if ns.out is not None
        else outputs.run_folder("compare", o["thickness"], o["spacing"])
    )
    return o


def _num(v) -> str:
    return f"{v:.10g}"


def child_arguments(model: str, opts: dict) -> list:
    """Script arguments of one model's run: the shared options (lengths in mm), then
    ``--sph-args`` / ``--dem-args``, then ``--out <out>/sph`` or ``<out>/dem``."""
    args = []
    for key in SHARED:
        v = opts[key]
        args += [f"--{key.replace('_', '-')}", _num(v * 1e3 if key in _LENGTHS else v)]
    args += opts["sph_args"] if model == "SPH" else opts["dem_args"]
    args += ["--out", str(Path(opts["out"]).resolve() / _SUBDIR[model])]
    return args


def check_child_arguments(opts: dict) -> None:
    """Parse and check both runs' options the way the scripts will (pure Python, no
    YADE), so that bad input stops before anything runs. Raises ValueError."""
    for model in MODELS:
        argv = child_arguments(model, opts)
        try:
            if model == "SPH":
                runs.prepare("bar", runs.parse_options("bar", argv), draw_strength=False)
            else:
                dem.parse_options(argv)
        except SystemExit as e:  # argparse printed its message
            raise ValueError(f"bad options for the {model} run: {' '.join(argv)}") from e
        except ValueError as e:
            raise ValueError(f"{model} run: {e}") from None


def _scripts_dir() -> Path:
    """The folder of scripts/werribee.py and scripts/dem_werribee.py: that of the
    running compare.py, else the source tree of this module, else ./scripts."""
    candidates = []
    if sys.argv and os.path.basename(sys.argv[0]) == "compare.py":
        candidates.append(Path(sys.argv[0]).resolve().parent)
    candidates += [Path(__file__).resolve().parents[2] / "scripts", Path.cwd() / "scripts"]
    for c in candidates:
        if all((c / s).is_file() for s in _SCRIPTS.values()):
            return c
    raise RuntimeError(
        "cannot find scripts/werribee.py and scripts/dem_werribee.py "
        f"(looked in {', '.join(str(c) for c in candidates)})"
    )


# ------------------------------------------------------------------ child runs


@dataclass
class ModelResult:
    """One model's side of the comparison."""

    model: str
    out: Path
    status: str = "ok"  # "ok" or "failed"
    reason: str | None = None  # why it failed
    error_lines: list = field(default_factory=list)
    command: list | None = None
    exit_status: int | None = None
    process_wall_time_s: float | None = None
    process_cpu_time_s: float | None = None
    process_peak_memory_mb: float | None = None
    load_average: list | None = None  # 1-minute load average at the start and the end
    started: float | None = None  # time.time() when the child run started
    log: Path | None = None
    summary: dict | None = None
    maps: object = None
    measures: dict | None = None
    maps_source: str | None = None
    measures_match_saved: bool | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def run_child(model: str, opts: dict, *, yade=None, echo=print) -> ModelResult:
    """Run one model in a child YADE process and wait for it.

    The command is ``<yade> -jN -n -x scripts/<script> <child_arguments>``
    (:func:`hmsph.framework.child.script_command`; ``yade`` default
    :func:`hmsph.framework.child.yade_command` of ``opts["yade"]``); stdout and stderr
    are merged, written to ``<out>/<model>.log`` and passed to ``echo`` line by line,
    prefixed by ``[<model>]``. The child runs in its own process group (stopped as a
    whole after ``opts["timeout"]`` seconds). Wall time and peak memory (ru_maxrss of
    the child, from wait4), CPU time and the machine's load average at the start and
    the end are measured here (:func:`hmsph.framework.child.run`)."""
    out = outputs.make(Path(opts["out"]).resolve())
    res = ModelResult(model=model, out=out / _SUBDIR[model])
    yade = yade_command(opts.get("yade")) if yade is None else list(yade)
    cmd = child.script_command(
        yade, _scripts_dir() / _SCRIPTS[model], child_arguments(model, opts), threads=int(opts["threads"])
    )
    res.command = cmd
    res.log = out / f"{_SUBDIR[model]}.log"
    echo(f"[{model}] {' '.join(shlex.quote(c) for c in cmd)}")
    res.started = time.time()
    ran = child.run(
        cmd, on_line=lambda line: echo(f"[{model}] {line}"), log=res.log, timeout=opts.get("timeout")
    )
    res.process_wall_time_s = ran.wall_s
    res.process_cpu_time_s = ran.cpu_s
    res.process_peak_memory_mb = ran.peak_memory_mb
    res.load_average = ran.load_average
    res.exit_status = ran.returncode
    if ran.timed_out:
        res.status, res.reason = "failed", f"timed out after {opts['timeout']:g} s ({ran.reason})"
    elif ran.returncode != 0:
        res.status, res.reason = "failed", ran.reason
    if not res.ok:
        errs = [line for line in ran.tail if "error" in line.lower() or "Traceback" in line]
        res.error_lines = (errs or ran.tail)[-6:]
    return res


# ------------------------------------------------------------------ outputs


def read_vtk_spheres(path) -> dict:
    """Read a legacy ASCII VTK file written by YADE's ``export.VTKExporter.exportSpheres``:
    ``{"points": (n, 3), <scalar name>: (n,), <vector name>: (n, 3)}``."""
    lines = Path(path).read_text().split("\n")
    data, i, n = {}, 0, None
    while i < len(lines):
        words = lines[i].split()
        i += 1
        if not words:
            continue
        head = words[0].upper()
        if head == "POINTS":
            n = int(words[1])
            data["points"] = np.loadtxt(lines[i : i + n], ndmin=2).reshape(n, 3)
            i += n
        elif head == "SCALARS":
            name = words[1]
            if i < len(lines) and lines[i].split()[:1] == ["LOOKUP_TABLE"]:
                i += 1
            data[name] = np.loadtxt(lines[i : i + n], ndmin=1).reshape(n)
            i += n
        elif head == "VECTORS":
            name = words[1]
            data[name] = np.loadtxt(lines[i : i + n], ndmin=2).reshape(n, 3)
            i += n
    if "points" not in data:
        raise ValueError(f"{path}: no POINTS in the VTK file")
    return data


def sph_maps(out_dir, summary: dict):
    """The SPH run's crack maps from ``fields.npz``, by the SPH runs' own rule and
    settings (:func:`hmsph.runs.maps_from_outputs`: reference positions, maxDamage >
    crack_threshold or fully fractured, coloured by maxDamage)."""
    return runs.maps_from_outputs(dict(np.load(Path(out_dir) / "fields.npz")), summary)


def dem_maps(out_dir, summary: dict):
    """The DEM run's crack maps from its spheres file (``dem-spheres-*.vtk``, the last
    one), by the DEM's own rule (:func:`hmsph.dem.maps_from`): reference position =
    position - displacement, cracked = lost a bond (brokenBonds > 0), coloured by the
    damage index."""
    files = sorted(Path(out_dir).glob("dem-spheres-*.vtk"))
    if not files:
        raise FileNotFoundError(f"{out_dir}: no dem-spheres-*.vtk (was the DEM run made with --no-vtk?)")
    v = read_vtk_spheres(files[-1])
    for key in ("displacement", "brokenBonds", "damage"):
        if key not in v:
            raise ValueError(f"{files[-1]}: no '{key}' field")
    s = summary["sample"]
    return dem.maps_from(
        v["points"] - v["displacement"], v["brokenBonds"], v["damage"], s["spacing_m"], s["footprint_m"]
    )


def read_outputs(res: ModelResult) -> ModelResult:
    """Fill ``res`` from its output folder: summary.json, the crack maps rebuilt from
    the outputs, and the measures of those maps (:func:`hmsph.analysis.crack_measures`
    with its defaults). A missing or unreadable output makes the result failed."""
    from hmsph import analysis

    if not res.ok:
        return res  # a failed run's folder may hold an earlier run's outputs
    path = res.out / "summary.json"
    if not path.is_file():
        res.status, res.reason = "failed", f"no summary.json in {res.out}"
        return res
    if res.started is not None and path.stat().st_mtime < res.started - 1.0:
        res.status, res.reason = "failed", f"{path} is from an earlier run (not rewritten)"
        return res
    try:
        res.summary = run_summary.load(path)
    except (OSError, ValueError) as e:
        res.status, res.reason = "failed", f"unreadable {path}: {e}"
        return res
    if res.summary.get("model") != res.model:
        res.status = "failed"
        res.reason = f"{path} is a {res.summary.get('model')!r} run, not {res.model}"
        res.summary = None
        return res
    try:
        res.maps = (sph_maps if res.model == "SPH" else dem_maps)(res.out, res.summary)
        res.measures = analysis.crack_measures(res.maps)
        res.maps_source = "fields.npz" if res.model == "SPH" else "dem-spheres VTK"
        saved = res.summary.get("measures") or {}
        res.measures_match_saved = all(
            saved.get(k) == res.measures.get(k)
            for k in ("n_crack_pixels", "n_transverse_cracks", "n_segments", "n_clods")
        )
    except (OSError, ValueError, KeyError) as e:
        # No maps: the saved measures only, and no figure.
        res.maps = None
        res.measures = res.summary.get("measures")
        res.maps_source = f"none ({e}); measures from summary.json"
    return res


# ------------------------------------------------------------------ the table


def _get(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def _summary_value(*keys):
    return lambda r: _get(r.summary, *keys)


def _measure(key, scale=1.0):
    def f(r):
        v = _get(r.measures, key)
        return None if v is None else v * scale

    return f


def _cracked_particles(r):
    if r.model == "SPH":
        return _get(r.summary, "sph", "cracked_particles_rule")
    return _get(r.summary, "dem", "cracked_particles")


#: Rows of the table: (key, label, unit, value of a ModelResult, format). A value is
#: None when a model does not have it.
ROWS = [
    ("particles", "particles (free / real)", "", _summary_value("particles"), "d"),
    ("fixed_particles", "fixed particles (base)", "", _summary_value("fixed_particles"), "d"),
    ("interactions", "interactions at the end", "", _summary_value("interactions"), "d"),
    ("time_steps", "time steps", "", _summary_value("time_steps"), "d"),
    ("dt_s", "time step (mean)", "s", _summary_value("dt_s"), ".3e"),
    ("simulated_time_s", "simulated time", "s", _summary_value("simulated_time_s"), ".4g"),
    ("wall_time_s", "wall time of the run loop", "s", _summary_value("wall_time_s"), ".1f"),
    ("process_wall_time_s", "wall time of the process", "s", lambda r: r.process_wall_time_s, ".1f"),
    ("process_cpu_time_s", "CPU time of the process", "s", lambda r: r.process_cpu_time_s, ".1f"),
    ("peak_memory_mb", "peak memory", "MB", _summary_value("peak_memory_mb"), ".0f"),
    ("first_crack_shrinkage", "first crack at shrinkage", "", _summary_value("first_crack_shrinkage"), ".5f"),
    ("final_shrinkage", "final shrinkage", "", _summary_value("final_shrinkage"), ".4f"),
    ("cracked_particles", "cracked particles (crack rule)", "", _cracked_particles, "d"),
    ("n_transverse_cracks", "transverse cracks", "", _measure("n_transverse_cracks"), "d"),
    (
        "transverse_spacing_mean_mm",
        "mean crack spacing",
        "mm",
        _measure("transverse_spacing_mean_m", 1e3),
        ".1f",
    ),
    (
        "transverse_spacing_ends_mm",
        "mean fragment length L/(n+1)",
        "mm",
        _measure("transverse_spacing_ends_m", 1e3),
        ".1f",
    ),
    ("crack_intensity_factor", "crack intensity factor (CIF)", "", _measure("crack_intensity_factor"), ".3f"),
    ("total_crack_length_mm", "total crack length", "mm", _measure("total_crack_length_m", 1e3), ".0f"),
    ("mean_crack_width_mm", "mean crack width (map)", "mm", _measure("mean_crack_width_m", 1e3), ".2f"),
    ("n_segments", "crack segments", "", _measure("n_segments"), "d"),
    ("n_junctions", "crack junctions", "", _measure("n_junctions"), "d"),
    ("n_clods", "clods", "", _measure("n_clods"), "d"),
    (
        "crack_depth_mean_mm",
        "mean crack depth from the top",
        "mm",
        _measure("crack_depth_mean_m", 1e3),
        ".1f",
    ),
    ("crack_depth_max_mm", "max crack depth from the top", "mm", _measure("crack_depth_max_m", 1e3), ".1f"),
]
_LIVE_ONLY = {"process_wall_time_s", "process_cpu_time_s"}


def table_rows(results: dict, *, live: bool = True) -> list:
    """The table: a list of {key, label, unit, format, SPH, DEM}, values plain (None
    where a model failed or lacks the value). The first row is the status."""
    rows = [
        {
            "key": "status",
            "label": "status",
            "unit": "",
            "format": "s",
            **{m: ("ok" if results[m].ok else f"FAILED ({results[m].reason})") for m in MODELS},
        }
    ]
    for key, label, unit, get, fmt in ROWS:
        if key in _LIVE_ONLY and not live:
            continue
        row = {"key": key, "label": label, "unit": unit, "format": fmt}
        for m in MODELS:
            r = results[m]
            v = None
            if r.summary is not None:
                try:
                    v = get(r)
                except (KeyError, TypeError):
                    v = None
            if isinstance(v, (np.integer, np.floating)):
                v = v.item()
            if isinstance(v, float) and not math.isfinite(v):
                v = None
            row[m] = v
        rows.append(row)
    return rows


def _fmt(v, fmt) -> str:
    if v is None:
        return "–"
    if fmt == "s":
        return str(v)
    if fmt == "d":
        return f"{int(v):,}".replace(",", " ")
    return format(v, fmt)


def markdown(rows: list, results: dict, opts: dict, *, live: bool) -> str:
    """The comparison as Markdown: the options, the table, per-model notes."""
    o = opts
    lines = ["# DEM versus SPH", ""]
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    if live:
        lines.append(
            f"Werribee bar {o['length']*1e3:g} x {o['width']*1e3:g} x {o['thickness']*1e3:g} mm, "
            f"spacing {o['spacing']*1e3:g} mm, GWC {o['gwc']:g} %, shrinkage {o['shrinkage']:g} over "
            f"{o['duration']:g} s (+{o['hold']:g} s hold), density x {o['density_scale']:g}, damping "
            f"{o['damping']:g}, {o['threads']} thread(s) each, one run after the other ({when})."
        )
        for m in MODELS:
            extra = o["sph_args"] if m == "SPH" else o["dem_args"]
            if extra:
                lines.append(f"{m} options added: `{' '.join(extra)}`.")
    else:
        lines.append(f"From saved outputs: SPH `{results['SPH'].out}`, DEM `{results['DEM'].out}` ({when}).")
    lines += ["", f"| | {_LABEL['SPH']} | {_LABEL['DEM']} |", "|---|---|---|"]
    for r in rows:
        label = r["label"] + (f" [{r['unit']}]" if r["unit"] else "")
        lines.append(f"| {label} | {_fmt(r['SPH'], r['format'])} | {_fmt(r['DEM'], r['format'])} |")
    lines += ["", "Notes:"] + _notes(results, live)
    lines.append("")
    return "\n".join(lines)


def _notes(results: dict, live: bool) -> list:
    """The notes under the table: how the maps were measured, the crack rules, the
    machine's load, each model's cracks and counts, failures."""
    lines = []
    lines.append(
        "- Crack maps rebuilt from each run's outputs and measured with the same "
        "`hmsph.analysis.crack_measures` (doc/analysis.md). Crack rules: SPH "
        + _crack_rule_text(results["SPH"])
        + "; DEM: "
        + dem.CRACK_RULE
        + "."
    )
    lines.append(
        "- First crack: SPH, the first particle with damage > 0; DEM, the first broken bond "
        "(both: the tensile strength reached somewhere)."
    )
    if live:
        loads = "; ".join(
            f"{m} {results[m].load_average[0]:.1f} to {results[m].load_average[1]:.1f}"
            for m in MODELS
            if results[m].load_average
        )
        lines.append(
            f"- Machine: {os.cpu_count()} cores; 1-minute load average at the start and the end "
            f"of each run: {loads}. Wall times include waiting for cores that other jobs use."
        )
    for m in MODELS:
        r = results[m]
        if r.ok and r.measures:
            pos = r.measures.get("transverse_crack_positions_m") or []
            lines.append(
                f"- {m} transverse cracks at x = "
                + (", ".join(f"{p*1e3:.0f}" for p in pos) if pos else "(none)")
                + " mm."
            )
        if r.ok and r.summary:
            if m == "SPH":
                lines.append(
                    f"- SPH: {_get(r.summary, 'full_fractures')} particles fully fractured; "
                    "first full fracture at shrinkage "
                    f"{_fmt(_get(r.summary, 'sph', 'first_full_fracture_shrinkage'), '.5f')}."
                )
            else:
                lines.append(
                    f"- DEM: {_get(r.summary, 'broken_bonds')} broken bonds of "
                    f"{_get(r.summary, 'dem', 'bonds_initial')}; first top-layer crack at shrinkage "
                    f"{_fmt(_get(r.summary, 'dem', 'first_top_crack_shrinkage'), '.5f')}; "
                    "bond fracture energy "
                    f"{_fmt(_get(r.summary, 'dem', 'calibration', 'bond_fracture_energy'), '.3g')} N/m."
                )
        if not r.ok:
            lines.append(
                f"- **{m} run failed: {r.reason}.**"
                + (f" Last lines: `{' / '.join(x.strip() for x in r.error_lines)}`" if r.error_lines else "")
                + (f" Log: `{r.log}`." if r.log else "")
            )
        elif r.maps is None:
            lines.append(f"- {m}: no crack maps ({r.maps_source}).")
        elif r.measures_match_saved is False:
            lines.append(
                f"- {m}: the measures above differ from those in the run's own summary.json "
                "(written by another version of hmsph.analysis)."
            )
    return lines


def _crack_rule_text(r: ModelResult) -> str:
    rule = _get(r.summary, "parameters", "crack_rule")
    return rule if rule else "maxDamage > crack_threshold or fully fractured"


def write_outputs(results: dict, opts: dict, *, live: bool) -> dict:
    """Write comparison.md, comparison.json and comparison.png to ``opts["out"]``;
    returns the JSON document."""
    from hmsph import plots

    out = outputs.make(opts["out"])
    rows = table_rows(results, live=live)
    md = markdown(rows, results, opts, live=live)
    (out / "comparison.md").write_text(md)
    figure = None
    ok_maps = [m for m in MODELS if results[m].maps is not None]
    o = opts
    title_geo = (
        (
            f"Werribee bar {o['length']*1e3:g} x {o['width']*1e3:g} x {o['thickness']*1e3:g} mm, "
            f"dx {o['spacing']*1e3:g} mm, shrinkage {o['shrinkage']:g}"
        )
        if live
        else "DEM versus SPH"
    )
    counts = ", ".join(f"{m} {results[m].measures.get('n_transverse_cracks')}" for m in ok_maps)
    if len(ok_maps) == 2:
        figure = plots.save_comparison(
            results["SPH"].maps,
            results["DEM"].maps,
            out / "comparison.png",
            labels=("SPH", "DEM"),
            title=f"{title_geo}: transverse cracks {counts}",
            value_label="SPH: max damage; DEM: broken / initial bonds (black: cracked)",
            figsize=(10.0, 6.5),
        )
    elif len(ok_maps) == 1:
        m = ok_maps[0]
        other = [x for x in MODELS if x != m][0]
        figure = plots.save_crack_maps(
            results[m].maps,
            out / "comparison.png",
            title=f"{title_geo}: {m} only ({other} {results[other].reason or 'has no maps'})",
            value_label="max damage" if m == "SPH" else "broken / initial bonds",
        )
    doc = {
        "mode": "runs" if live else "from_outputs",
        "options": {k: v for k, v in opts.items()},
        "figure": None if figure is None else str(figure),
        "rows": rows,
        "models": {},
    }
    for m in MODELS:
        r = results[m]
        doc["models"][m] = {
            "status": r.status,
            "reason": r.reason,
            "error_lines": r.error_lines,
            "command": r.command,
            "exit_status": r.exit_status,
            "out": str(r.out),
            "log": None if r.log is None else str(r.log),
            "process_wall_time_s": r.process_wall_time_s,
            "process_cpu_time_s": r.process_cpu_time_s,
            "process_peak_memory_mb": r.process_peak_memory_mb,
            "load_average": r.load_average,
            "maps_source": r.maps_source,
            "measures_match_saved": r.measures_match_saved,
            "measures": r.measures,
        }
    run_summary.save(doc, out / "comparison.json")
    return doc


# ------------------------------------------------------------------ the whole thing


def compare(opts: dict, *, echo=print) -> dict:
    """Run both models (or read ``opts["from_outputs"]``), write the comparison,
    print the table; returns {"doc": JSON document, "results": {model: ModelResult}}."""
    live = not opts.get("from_outputs")
    results = {}
    if live:
        yade = yade_command(opts.get("yade"))
        for m in ("DEM", "SPH"):  # the short run first
            results[m] = run_child(m, opts, yade=yade, echo=echo)
            read_outputs(results[m])
            r = results[m]
            if r.ok:
                echo(f"compare: {m} run done in {r.process_wall_time_s:.1f} s")
            else:
                _report_failure(r)
    else:
        dirs = [Path(p) for p in opts["from_outputs"]]
        models = []
        for d in dirs:
            try:
                models.append(run_summary.load(d / "summary.json").get("model"))
            except (OSError, ValueError):
                models.append(None)
        if models == ["DEM", "SPH"]:
            dirs = dirs[::-1]
            echo("compare: the folders were given DEM first; taking them as DEM and SPH")
        for m, d in zip(MODELS, dirs):
            results[m] = read_outputs(ModelResult(model=m, out=d.resolve()))
            if not results[m].ok:
                _report_failure(results[m])
    doc = write_outputs(results, opts, live=live)
    rows = doc["rows"]
    w = max(len(r["label"]) + (len(r["unit"]) + 3 if r["unit"] else 0) for r in rows)
    echo("")
    echo(f"{'':{w}}  {'SPH':>18}  {'DEM':>18}")
    for r in rows:
        label = r["label"] + (f" [{r['unit']}]" if r["unit"] else "")
        a, b = _fmt(r["SPH"], r["format"]), _fmt(r["DEM"], r["format"])
        echo(f"{label:{w}}  {a:>18}  {b:>18}")
    out = Path(opts["out"])
    echo(
        f"compare: wrote {out / 'comparison.md'}, {out / 'comparison.json'}"
        + (f", {doc['figure']}" if doc["figure"] else " (no figure: no crack maps)")
    )
    return {"doc": doc, "results": results}


def _report_failure(r: ModelResult) -> None:
    msg = f"compare: the {r.model} run FAILED: {r.reason}"
    if r.log:
        msg += f" (log: {r.log})"
    print(msg, file=sys.stderr, flush=True)
    for line in r.error_lines:
        print(f"compare:   {r.model}: {line}", file=sys.stderr, flush=True)


def main(argv=None) -> dict:
    """The command line: parse and check (one line on stderr and exit status 2 on bad
    input, before anything runs), compare, exit status 1 if a model failed."""
    argv = sys.argv[1:] if argv is None else list(argv)
    prog = "yade scripts/compare.py"
    try:
        opts = parse_options(argv)
        if not opts["from_outputs"]:
            check_child_arguments(opts)
        else:
            for d in opts["from_outputs"]:
                if not Path(d).is_dir():
                    raise ValueError(f"--from-outputs: {d} is not a folder")
    except ValueError as e:
        print(f"{prog}: error: {e}", file=sys.stderr, flush=True)
        sys.exit(2)
    try:
        result = compare(opts, echo=lambda line: print(line, flush=True))
    except RuntimeError as e:
        print(f"{prog}: error: {e}", file=sys.stderr, flush=True)
        sys.exit(1)
    if not all(r.ok for r in result["results"].values()):
        sys.exit(1)
    return result
