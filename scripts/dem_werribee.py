"""The drying Werribee bar with YADE's own DEM (bonded JCFpm spheres), for comparison
with the Fracturing SPH bar. Needs only Debian's YADE (no hmsph plugin).

    yade scripts/dem_werribee.py --thickness 8 --spacing 2 --shrinkage -0.02 --duration 1 --out out/dem
    yade -j2 -n -x scripts/dem_werribee.py --help

Lengths on the command line are in mm. Writes summary.json (the schema shared with the
SPH script), dem_crack_maps.png (top and side crack maps) and dem-spheres-*.vtk to --out.
Under yade-batch, the table's columns (option names, dashes as underscores) set the
defaults. The model, its calibration and its limits: doc/dem.md; the code: py/hmsph/dem/.
"""
import os
import sys

# Under `yade script.py`, __file__ is YADE's launcher; the script is sys.argv[0].
_script = next((f for f in (globals().get("__file__"), sys.argv[0] if sys.argv else None)
                if f and os.path.basename(f) == "dem_werribee.py"), None)
_here = os.path.dirname(os.path.abspath(_script)) if _script else os.getcwd()
_py = os.path.join(os.path.dirname(_here), "py")
if os.path.isdir(os.path.join(_py, "hmsph")) and _py not in sys.path:
    sys.path.insert(0, _py)

from hmsph import dem  # noqa: E402


def _threads_or_restart(opts):
    """YADE fixes its OpenMP thread count at start-up (``yade -jN``): fewer threads
    than that are set per engine; more need a restart of YADE with -jN."""
    n = opts.get("threads")
    if not n:
        return
    from yade import O
    if n <= O.numThreads:
        return
    argv = list(getattr(sys, "orig_argv", []))
    if os.environ.get("HMSPH_DEM_RESTARTED") or len(argv) < 2 or not argv[1].endswith("yade"):
        print(f"warning: --threads {n} but YADE runs with {O.numThreads} thread(s); "
              f"start it as `yade -j{n} ...`", flush=True)
        return
    print(f"restarting YADE with -j{n} (--threads {n})", flush=True)
    os.environ["HMSPH_DEM_RESTARTED"] = "1"
    os.execv(argv[0], argv[:2] + [f"-j{n}"] + argv[2:])


def _main():
    try:
        opts = dem.parse_options(sys.argv[1:], defaults=dem.table_defaults())
    except ValueError as e:
        print(f"dem_werribee.py: error: {e}", file=sys.stderr, flush=True)
        raise SystemExit(2)
    _threads_or_restart(opts)
    return dem.run(opts, progress=lambda line: print(line, flush=True))


dem_summary = _main()
