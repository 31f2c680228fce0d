"""Benchmark: one Fracturing-SPH pair against one YADE DEM contact, per step.

Run inside YADE with the hmsph plugin (see bench/yade/README.md)::

    build/yade-hmsph -j1 -n -x bench/yade/bench_sph_vs_dem.py --particles 50000
    build/yade-hmsph -n -x bench/yade/bench_sph_vs_dem.py --particles 50000 --threads 1,2
    build/yade-hmsph -n -x bench/yade/bench_sph_vs_dem.py --quick

In one YADE session it builds, runs and times, one after the other:

- DEM: N spheres of diameter dx on a face-centred cubic lattice (the densest packing,
  12 contacts per interior sphere) in a box of the bar's proportions, radii enlarged by
  ``--dem-overlap`` so every lattice neighbour is a real contact (a small compression),
  bottom layer fixed, gravity on; FrictMat and YADE's usual engines ForceResetter,
  InsertionSortCollider([Bo1_Sphere_Aabb()]), InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
  [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
  NewtonIntegrator(damping=0.4, gravity); dt = 0.5 PWaveTimeStep().
- SPH: the Werribee bar (hmsph.samples.werribee_bar, L = 250 mm, b = 30 mm, h = 16 mm,
  three virtual base layers) with the spacing whose total body count (real + virtual)
  is the smallest >= N (at N = 272642 this is the paper's 0.8 mm model exactly), Werribee
  clay at GWC 80 %, ``hs.engines`` with an imposed shrinkage ramp (SphShrinkageEngine)
  and gravity.

For each: RSS before and after the first step (which creates the interactions), warm-up
steps, then ``--steps`` timed steps with O.timingEnabled (engine execTime) and the wall
clock. The figure of merit is the time per step of InteractionLoop (+ SphStressEngine for
SPH) divided by the number of real interactions; the ratio SPH/DEM is the issue's target
(<= 1). Results: JSON (``--json``, and on stdout between markers) and a Markdown table.

With ``--threads 1,2`` the session is only a driver: it runs one child YADE per thread
count (``yade -jT``), each doing both models, and merges their results.

Besides the load average, the benchmark measures the *foreign* CPU load during each timed
window: CPU time used on the machine (/proc/stat) minus this process's own, per second
of wall time. ``--max-foreign-load`` re-times a window (up to ``--retries`` times) when
others used more than that many cores during it; ``--wait-idle`` waits before timing
until they use less.
"""
import argparse
import ctypes
import datetime
import gc
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

from hmsph.framework import child
from hmsph.framework.memory import peak_rss_kb
from hmsph.framework.progress import say

# ------------------------------------------------------------------ options


def argument_parser():
    """The benchmark's options."""
    p = argparse.ArgumentParser(prog="bench_sph_vs_dem.py", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--particles",
        type=int,
        default=50000,
        help="bodies per model, virtual SPH particles included (default 50000)",
    )
    p.add_argument("--steps", type=int, default=30, help="timed steps per model (default 30)")
    p.add_argument("--warmup", type=int, default=10, help="warm-up steps after the first one (default 10)")
    p.add_argument(
        "--models", default="dem,sph", help="comma list of dem, sph, in run order (default dem,sph)"
    )
    p.add_argument(
        "--threads",
        default=None,
        help="comma list of OpenMP thread counts: run one child YADE per count (driver mode)",
    )
    p.add_argument(
        "--quick", action="store_true", help="smoke test: 4000 particles, 3 warm-up + 5 timed steps"
    )
    p.add_argument("--json", default=None, help="write the results to this file")
    p.add_argument("--markdown", default=None, help="write the Markdown table to this file")
    p.add_argument(
        "--dem-overlap",
        type=float,
        default=1e-2,
        help="relative radius enlargement of the DEM spheres (default 1e-2)",
    )
    p.add_argument(
        "--dem-verlet",
        default="-0.5",
        help="DEM collider verletDist; a comma list runs one DEM scene per value, named dem, dem2, ... "
        "(default -0.5, YADE's default; -0.1 is the SPH scene's); write a list as --dem-verlet=-0.5,-0.1",
    )
    p.add_argument(
        "--sph-verlet",
        type=float,
        default=-0.1,
        help="SPH collider verletDist (default -0.1, hs.engines' default)",
    )
    p.add_argument(
        "--shrinkage",
        type=float,
        default=-0.01,
        help="final volumetric shrinkage of the SPH ramp (default -0.01)",
    )
    p.add_argument(
        "--ramp-steps",
        type=float,
        default=2000,
        help="SPH shrinkage ramp duration in time steps (default 2000)",
    )
    p.add_argument(
        "--max-foreign-load",
        type=float,
        default=None,
        help="re-time a window when other processes used more than this many cores during it",
    )
    p.add_argument(
        "--retries", type=int, default=3, help="re-timings allowed by --max-foreign-load (default 3)"
    )
    p.add_argument(
        "--wait-idle",
        type=float,
        default=None,
        help="before timing, wait (up to --wait-max s) until other processes use fewer cores than this",
    )
    p.add_argument(
        "--wait-max", type=float, default=600, help="longest wait of --wait-idle [s] (default 600)"
    )
    p.add_argument(
        "--yade",
        default=None,
        help="YADE command for driver mode (default: $HMSPH_YADE, else the build tree's yade-hmsph, "
        "else Debian's yade)",
    )
    p.add_argument("--timing-stats", action="store_true", help="also print yade.timing.stats() of each model")
    p.add_argument(
        "--drying",
        action="store_true",
        help="SPH dries from the top (SphMoistureEngine, water-dependent clay) "
        "instead of the prescribed shrinkage",
    )
    p.add_argument(
        "--perf-ctl",
        default=None,
        help="control FIFO of `perf record --control fifo:CTL[,ACK] -D -1`: perf is enabled for the timed "
        "steps only (see README)",
    )
    p.add_argument("--perf-ack", default=None, help="the ack FIFO given to perf --control, if any")
    return p


def parse_args(argv):
    """The options, checked (argparse's error and exit status 2 on bad input); the
    model list expanded to (name, kind, DEM verletDist) and the thread list parsed."""
    p = argument_parser()
    a = p.parse_args(argv)
    if a.quick:
        a.particles, a.steps, a.warmup = min(a.particles, 4000), min(a.steps, 5), min(a.warmup, 3)
    if a.particles < 100:
        p.error("--particles must be >= 100")
    if a.steps < 1 or a.warmup < 0:
        p.error("--steps must be >= 1 and --warmup >= 0")
    try:
        a.dem_verlet = [float(v) for v in a.dem_verlet.split(",")]
    except ValueError:
        p.error("--dem-verlet takes a comma list of numbers")
    models = [m.strip().lower() for m in a.models.split(",") if m.strip()]
    if not models or any(m not in ("dem", "sph") for m in models):
        p.error("--models takes a comma list of dem, sph")
    a.models = []  # (name, kind, DEM verletDist)
    for m in models:
        if m == "sph":
            a.models.append(("sph", "sph", None))
        else:
            for k, v in enumerate(a.dem_verlet):
                a.models.append(("dem" if k == 0 else f"dem{k + 1}", "dem", v))
    if a.threads is not None:
        try:
            a.threads = [int(t) for t in a.threads.split(",")]
        except ValueError:
            p.error("--threads takes a comma list of integers")
        if not a.threads or min(a.threads) < 1:
            p.error("--threads must be >= 1")
    return a


# ------------------------------------------------------------------ machine probes


def status_kb(key):
    """A field of /proc/self/status in kB (VmRSS, VmHWM)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return -1


_libc = ctypes.CDLL("libc.so.6")


def trimmed_rss_kb():
    """VmRSS after a garbage collection and malloc_trim (freed heap given back)."""
    gc.collect()
    _libc.malloc_trim(0)
    return status_kb("VmRSS")


def reset_peak():
    """Resets VmHWM of this process (Linux >= 4.0), so a scene's peak can be read on its own."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


_TICK = os.sysconf("SC_CLK_TCK")


def cpu_snapshot():
    """(wall s, machine busy CPU s, this process's CPU s)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    busy = sum(v) - v[3] - (v[4] if len(v) > 4 else 0)  # all but idle and iowait
    t = os.times()
    return time.perf_counter(), busy / _TICK, t.user + t.system + t.children_user + t.children_system


def foreign_load(s0, s1):
    """Cores used by other processes between two cpu_snapshot()s."""
    dt = s1[0] - s0[0]
    if dt <= 0:
        return float("nan")
    return max(0.0, ((s1[1] - s0[1]) - (s1[2] - s0[2])) / dt)


def perf_control(args, cmd):
    """Sends 'enable'/'disable' to perf record's control FIFO (and waits for its ack)."""
    if not args.perf_ctl:
        return
    with open(args.perf_ctl, "w") as f:
        f.write(cmd + "\n")
    if args.perf_ack:
        with open(args.perf_ack) as f:
            f.readline()


def wait_idle(limit, longest, log):
    t_end = time.time() + longest
    while True:
        s0 = cpu_snapshot()
        time.sleep(3)
        fl = foreign_load(s0, cpu_snapshot())
        if fl < limit or time.time() > t_end:
            log(f"  foreign load {fl:.2f} cores (limit {limit}){'' if fl < limit else ' -- gave up waiting'}")
            return fl


def plugin_info():
    """Which libhmsph.so and hmsph package this session runs (YADE_PREFIX, PYTHONPATH)."""
    import hashlib

    prefix = os.environ.get("YADE_PREFIX", "/usr")
    lib = os.path.join(prefix, "lib/x86_64-linux-gnu/yade-double/libhmsph.so")
    info = {"YADE_PREFIX": prefix, "PYTHONPATH": os.environ.get("PYTHONPATH"), "libhmsph": lib}
    try:
        with open(lib, "rb") as f:
            info["libhmsph_sha256"] = hashlib.sha256(f.read()).hexdigest()[:16]
        info["libhmsph_mtime"] = datetime.datetime.fromtimestamp(os.path.getmtime(lib)).isoformat(
            timespec="seconds"
        )
    except OSError:
        pass
    try:
        import hmsph

        info["hmsph_py"] = os.path.dirname(hmsph.__file__)
    except ImportError:
        pass
    return info


def machine():
    model = ""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
        fam = [
            line.split(":", 1)[1].strip()
            for line in out.splitlines()
            if line.startswith(("CPU family:", "Model:"))
        ]
        if fam:
            model += " (family/model " + "/".join(fam) + ")"
    except OSError:
        pass
    mem_kb = 0
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemTotal:"):
                mem_kb = int(line.split()[1])
    return {
        "cpu": model,
        "cores": os.cpu_count(),
        "mem_GiB": round(mem_kb / 2**20, 1),
        "kernel": platform.release(),
        "python": platform.python_version(),
    }


# ------------------------------------------------------------------ scenes

BAR = dict(length=0.25, width=0.03, thickness=0.016)


def bar_count(spacing):
    import hmsph.samples as smp

    g = [smp.grid_count(BAR[k], spacing) for k in ("length", "width", "thickness")]
    return (
        g[0] * g[1] * g[2]
        + smp.boundary_count(BAR["length"], spacing)
        * smp.boundary_count(BAR["width"], spacing)
        * smp.BOUNDARY_LAYERS
    )


def bar_spacing_for(n):
    """Spacing (whole micrometres, 0.3-10 mm) of the bar with the fewest bodies >= n."""
    best = None
    for um in range(300, 10001):
        s = um * 1e-6
        if s > BAR["thickness"]:
            break
        c = bar_count(s)
        if c >= n and (best is None or c < best[1]):
            best = (s, c)
    if best is None:
        raise ValueError(f"no bar spacing gives >= {n} bodies")
    return best[0]


def fcc_positions(n, radius, aspect):
    """n centres of a face-centred cubic packing of spheres of the given radius (neighbours
    at 2 radius) in a box of proportions aspect = (Lx, Ly, Lz), bottom layers first."""
    a = 2 * math.sqrt(2) * radius  # cubic cell; 4 spheres each
    vol = n / 4 * a**3
    scale = (vol / (aspect[0] * aspect[1] * aspect[2])) ** (1 / 3)
    nc = [max(1, int(round(scale * x / a))) for x in aspect]
    while 4 * nc[0] * nc[1] * nc[2] < n:
        nc[2] += 1
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    i, j, k = np.meshgrid(np.arange(nc[0]), np.arange(nc[1]), np.arange(nc[2]), indexing="ij")
    cells = np.column_stack([i.ravel(), j.ravel(), k.ravel()]).astype(float)
    pts = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3) * a
    order = np.lexsort((pts[:, 0], pts[:, 1], pts[:, 2]))  # z slowest: a partial top layer
    return pts[order[:n]] + radius


def build_dem(n, spacing, verlet, args, log):
    from yade import O, utils
    from yade.wrapper import (
        Bo1_Sphere_Aabb,
        ForceResetter,
        FrictMat,
        InsertionSortCollider,
        InteractionLoop,
        Ip2_FrictMat_FrictMat_FrictPhys,
        Ig2_Sphere_Sphere_ScGeom,
        Law2_ScGeom_FrictPhys_CundallStrack,
        NewtonIntegrator,
    )
    import hmsph.materials as hm

    clay = hm.werribee_clay(80).as_dict()
    mat = O.materials.append(
        FrictMat(
            young=clay["young"],
            poisson=clay["poisson"],
            density=clay["density"] or 1540.0,
            frictionAngle=math.radians(30),
            label="demMat",
        )
    )
    r = spacing / 2
    pos = fcc_positions(n, r, (BAR["length"], BAR["width"], BAR["thickness"] + 3 * spacing))
    lo, hi = pos.min(0), pos.max(0)
    # The outer layer on all six faces is fixed: a rigid container that keeps the
    # compressed packing (and every lattice contact) in place; gravity moves the rest.
    # The top FCC layer may be partial: the two top layers are fixed, so that every free
    # sphere has its full, symmetric set of neighbours (no net force but gravity).
    shell = np.any((pos < lo + 0.1 * r) | (pos > hi - 0.1 * r), axis=1) | (
        pos[:, 2] > hi[2] - math.sqrt(2) * r - 0.1 * r
    )
    bodies = []
    for p, fixed in zip(pos, shell):
        b = utils.sphere(tuple(p), r * (1 + args.dem_overlap), material=mat, fixed=bool(fixed))
        bodies.append(b)
    O.bodies.append(bodies)
    del bodies
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=verlet, label="collider"),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom()],
            [Ip2_FrictMat_FrictMat_FrictPhys()],
            [Law2_ScGeom_FrictPhys_CundallStrack()],
            label="interactions",
        ),
        NewtonIntegrator(damping=0.4, gravity=(0, 0, -9.81), label="newton"),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    return {
        "packing": "FCC lattice, box %.0f x %.0f x %.1f mm, outer layer fixed"
        % tuple(1e3 * (hi - lo + spacing)),
        "n_fixed": int(shell.sum()),
        "overlap": args.dem_overlap,
        "radius_m": r * (1 + args.dem_overlap),
        "lattice_distance_m": 2 * r,
        "dt_s": O.dt,
        "verletDist": verlet,
    }


def build_sph(n, args, log):
    from yade import O
    from yade.wrapper import SphShrinkageEngine
    import hmsph.materials as hm
    import hmsph.samples as smp
    import hmsph.scene as hs

    spacing = bar_spacing_for(n)
    sample = smp.werribee_bar(BAR["length"], BAR["width"], BAR["thickness"], spacing)
    mat = hs.material(hm.werribee_clay(80), waterDependence=bool(args.drying))
    O.materials.append(mat)
    hs.add_sample(sample, mat, drying_surface="top" if args.drying else None)
    del sample
    if args.drying:  # the drying engine in place of the prescribed shrinkage
        from yade.wrapper import SphMoistureEngine

        moist = SphMoistureEngine(evaporationFlux=2.3e-5, timeScale=1e5, label="shrinkage")
        O.engines = hs.engines(damping=0.5, moisture=moist, gravity=(0, 0, -9.81), verlet=args.sph_verlet)
    else:
        shrink = SphShrinkageEngine(finalShrinkage=args.shrinkage, duration=1.0, label="shrinkage")
        O.engines = hs.engines(damping=0.5, shrinkage=shrink, gravity=(0, 0, -9.81), verlet=args.sph_verlet)
    g = smp.werribee_bar(BAR["length"], BAR["width"], BAR["thickness"], spacing)
    return {
        "sample": "Werribee bar 250 x 30 x 16 mm, spacing %.3f mm, grid %dx%dx%d + virtual %dx%dx%d"
        % ((1e3 * spacing, g.nx, g.ny, g.nz) + tuple(g.boundary_counts)),
        "spacing_m": spacing,
        "n_real": g.n_real,
        "n_virtual": g.n_virtual,
        "smoothing_length_m": mat.smoothingRatio * spacing,
        "kernel": mat.kernel,
    }


def engine_name(e):
    return e.label or type(e).__name__


def run_model(spec, args, log):
    """Build, step and time one model (spec = (name, kind, DEM verletDist)) in the
    current session; returns its results. The scene is cleared at the end."""
    from yade import O

    model, kind, verlet = spec
    O.reset()
    gc.collect()
    reset_peak()
    rss0 = trimmed_rss_kb()
    info, t_build = build_model(kind, verlet, args, log)
    nb = len(O.bodies)
    rss_bodies = trimmed_rss_kb()
    log(f"[{model}] {nb} bodies built in {t_build:.1f} s, RSS +{(rss_bodies - rss0) / 1024:.0f} MiB")
    first = first_step(kind, args)
    log(
        f"[{model}] first step {first['t_first']:.1f} s: {first['n_real']} real of {first['n_total']} "
        f"interactions, RSS +{(first['rss'] - rss_bodies) / 1024:.0f} MiB"
    )
    if args.warmup:
        O.run(args.warmup, True)
    attempts = timed_windows(model, args, log)
    best = min(attempts, key=lambda a: a["foreign_load"])
    if args.timing_stats:
        from yade import timing

        timing.stats()
    res = results(
        model,
        kind,
        info,
        nb,
        best,
        attempts,
        first,
        args,
        {"start": rss0, "bodies": rss_bodies, "interactions": first["rss"], "end": status_kb("VmRSS")},
        t_build,
    )
    if kind == "sph":
        se = O.engines[[engine_name(e) for e in O.engines].index("sphStress")]
        res["sph_state"] = {
            "nActiveCracks": se.nActiveCracks,
            "nCracked": se.nCracked,
            "maxDamage": se.maxDamage,
            "shrinkage_progress": getattr(
                O.engines[[engine_name(e) for e in O.engines].index("shrinkage")], "progress", None
            ),
        }
    # a check that the forces are not trivial
    f = [O.forces.f(b.id).norm() for b in list(O.bodies)[:: max(1, nb // 2000)]]
    res["mean_force_N"] = float(np.mean(f))
    del f
    res["rss_kB"]["after_clear"] = clear_scene()
    return res


def build_model(kind, verlet, args, log):
    """The scene of one model; returns (its description, build seconds)."""
    t0 = time.perf_counter()
    if kind == "dem":
        # The DEM spheres have the diameter of the SPH spacing for the same N.
        info = build_dem(args.particles, bar_spacing_for(args.particles), verlet, args, log)
    else:
        info = build_sph(args.particles, args, log)
    return info, time.perf_counter() - t0


def first_step(kind, args):
    """Step 1, untimed by the figure of merit: the collider finds the candidate pairs;
    Ig2/Ip2 make the real interactions. Returns its wall time, the RSS after it and
    the interactions it made."""
    from yade import O

    O.timingEnabled = True
    t0 = time.perf_counter()
    O.run(1, True)
    t_first = time.perf_counter() - t0
    rss = trimmed_rss_kb()
    if kind == "sph":
        O.engines[[engine_name(e) for e in O.engines].index("shrinkage")].duration = args.ramp_steps * O.dt
    return {
        "t_first": t_first,
        "rss": rss,
        "n_real": O.interactions.countReal(),
        "n_total": len(O.interactions),
    }


def timed_windows(model, args, log):
    """``--steps`` timed steps, again (up to ``--retries`` times) while other processes
    used more than ``--max-foreign-load`` cores. Returns every window's measures."""
    from yade import O, timing

    attempts = []
    for attempt in range(1 + (args.retries if args.max_foreign_load is not None else 0)):
        if args.wait_idle is not None:
            wait_idle(args.wait_idle, args.wait_max, log)
        n_real_a, n_tot_a = O.interactions.countReal(), len(O.interactions)
        load_before = os.getloadavg()
        timing.reset()
        perf_control(args, "enable")
        s0 = cpu_snapshot()
        O.run(args.steps, True)
        s1 = cpu_snapshot()
        perf_control(args, "disable")
        wall = s1[0] - s0[0]
        fl = foreign_load(s0, s1)
        n_real_b, n_tot_b = O.interactions.countReal(), len(O.interactions)
        eng = {}
        for e in O.engines:
            nm = engine_name(e)
            eng[nm] = {"class": type(e).__name__, "time_s": e.execTime * 1e-9, "count": e.execCount}
        attempts.append(
            dict(
                wall=wall,
                foreign_load=fl,
                load_before=load_before,
                load_after=os.getloadavg(),
                engines=eng,
                n_real=(n_real_a + n_real_b) / 2,
                n_real_range=(n_real_a, n_real_b),
                n_total=(n_tot_a + n_tot_b) / 2,
                self_cpu=s1[2] - s0[2],
            )
        )
        log(
            f"[{model}] timed {args.steps} steps: {wall / args.steps * 1e3:.1f} ms/step, "
            f"foreign load {fl:.2f} cores, "
            f"loadavg {load_before[0]:.2f} -> {attempts[-1]['load_after'][0]:.2f}"
        )
        if args.max_foreign_load is None or fl <= args.max_foreign_load:
            break
        log(f"[{model}] foreign load above {args.max_foreign_load}: timing again")
    return attempts


def results(model, kind, info, nb, best, attempts, first, args, rss, t_build):
    """The results of one model from its best timed window: per step, per body and per
    interaction costs, memory per body and per interaction, the machine's load."""
    from yade import O

    peak_scene = status_kb("VmHWM")
    steps = args.steps
    eng = best["engines"]
    il = eng["interactions"]["time_s"] / steps
    pair = il + (eng["sphStress"]["time_s"] / steps if kind == "sph" else 0.0)
    sph_stress = eng["sphStress"]["time_s"] / steps if kind == "sph" else None
    rss0, rss_bodies, rss_intr = rss["start"], rss["bodies"], rss["interactions"]
    n_real1, n_tot1 = first["n_real"], first["n_total"]
    return {
        "model": model,
        "kind": kind,
        "info": info,
        "bodies": nb,
        "interactions_real": best["n_real"],
        "interactions_real_range": best["n_real_range"],
        "interactions_total": best["n_total"],
        "real_per_body": best["n_real"] / nb,
        "total_per_body": best["n_total"] / nb,
        "steps": steps,
        "warmup": args.warmup,
        "dt_s": O.dt,
        "wall_per_step_s": best["wall"] / steps,
        "steps_per_s": steps / best["wall"],
        "engine_per_step_s": {k: v["time_s"] / steps for k, v in eng.items()},
        "engine_counts": {k: v["count"] for k, v in eng.items()},
        "interaction_loop_per_step_s": il,
        "stress_engine_per_step_s": sph_stress,
        "pair_per_step_s": pair,
        "pair_ns_per_real": pair / best["n_real"] * 1e9,
        "pair_ns_per_total": pair / best["n_total"] * 1e9,
        "interaction_loop_ns_per_real": il / best["n_real"] * 1e9,
        "stress_engine_ns_per_real": sph_stress / best["n_real"] * 1e9 if sph_stress is not None else None,
        "step_ns_per_body": best["wall"] / steps / nb * 1e9,
        "rss_kB": dict(rss),
        "bytes_per_body": (rss_bodies - rss0) * 1024 / nb,
        "bytes_per_interaction_real": (rss_intr - rss_bodies) * 1024 / n_real1,
        "bytes_per_interaction_total": (rss_intr - rss_bodies) * 1024 / n_tot1,
        "interactions_at_first_step": {"real": n_real1, "total": n_tot1},
        "peak_scene_kB": peak_scene,
        "peak_scene_increase_kB": peak_scene - rss0,
        "peak_process_kB": peak_rss_kb(),
        "first_step_s": first["t_first"],
        "build_s": t_build,
        "foreign_load_cores": best["foreign_load"],
        "loadavg_before": best["load_before"],
        "loadavg_after": best["load_after"],
        "self_cpu_s": best["self_cpu"],
        "attempts": [
            {"wall_per_step_s": a["wall"] / steps, "foreign_load": a["foreign_load"]} for a in attempts
        ],
    }


def clear_scene():
    """Free the scene; returns the RSS after it [kB]. O.reset() alone does not free
    the scene's interactions in YADE 2023.02a (the RSS stays): clear them and the
    bodies first, so the next scene starts from a clean heap."""
    from yade import O

    O.interactions.clear()
    O.bodies.clear()
    O.engines = []
    O.reset()
    gc.collect()
    return trimmed_rss_kb()


# ------------------------------------------------------------------ output


def fmt_mem(kb):
    return f"{kb / 2 ** 20:.2f} GiB" if kb >= 2**20 else f"{kb / 1024:.0f} MiB"


def markdown(runs):
    """runs: list of {particles, threads, results: {name: ..}}. On a DEM row, 'SPH/DEM' is the
    SPH pair's cost per real interaction over that DEM contact's."""
    out = []
    out.append(
        "| N | threads | model | bodies | real / total interactions | ms/step | steps/s | "
        "ns per real (per total) interaction | SPH/DEM | B per real (per total) interaction | "
        "peak RSS (scene's increase) | foreign load |"
    )
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for run in runs:
        for name, x in run["results"].items():
            pair = f"{x['pair_ns_per_real']:.0f} ({x['pair_ns_per_total']:.0f})"
            if x["kind"] == "sph":
                label = "SPH"
                pair += (
                    f" = IL {x['interaction_loop_ns_per_real']:.0f}"
                    f" + stress {x['stress_engine_ns_per_real']:.0f}"
                )
            else:
                label = f"DEM (verlet {x['info']['verletDist']:g})"
            ratio = x.get("ratio_sph_dem_per_real")
            out.append(
                f"| {run['particles']:,} | {run['threads']} | {label} | {x['bodies']:,} | "
                f"{x['interactions_real']:,.0f} / {x['interactions_total']:,.0f} | "
                f"{x['wall_per_step_s'] * 1e3:.1f} | "
                f"{x['steps_per_s']:.2f} | {pair} | {'' if ratio is None else '%.2f' % ratio} | "
                f"{x['bytes_per_interaction_real']:.0f} ({x['bytes_per_interaction_total']:.0f}) | "
                f"{fmt_mem(x['peak_scene_kB'])} (+{fmt_mem(x['peak_scene_increase_kB'])}) | "
                f"{x['foreign_load_cores']:.2f} |"
            )
    return "\n".join(out)


def emit(doc, args):
    text = json.dumps(doc, indent=1, default=float)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print("=== JSON ===")
    print(text)
    print("=== END JSON ===")
    md = markdown(doc["runs"])
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(md + "\n")
    print(md)
    sys.stdout.flush()


# ------------------------------------------------------------------ main


def session(args, log):
    from yade import O
    import yade.config

    results = {}
    for spec in args.models:
        results[spec[0]] = run_model(spec, args, log)
    ratio = None
    if "sph" in results:
        for name, r in results.items():
            if r["kind"] != "dem":
                continue
            q = results["sph"]["pair_ns_per_real"] / r["pair_ns_per_real"]
            ratio = q if ratio is None else ratio
            r["ratio_sph_dem_per_real"] = q
            r["ratio_sph_dem_per_total"] = results["sph"]["pair_ns_per_total"] / r["pair_ns_per_total"]
            log(
                f"SPH/{name} (verletDist {r['info']['verletDist']}) cost per real interaction: {q:.2f}; "
                f"memory per real interaction {results['sph']['bytes_per_interaction_real']:.0f} B vs "
                f"{r['bytes_per_interaction_real']:.0f} B"
            )
    return {
        "particles": args.particles,
        "threads": O.numThreads,
        "results": results,
        "ratio_sph_dem_per_real": ratio,
        "peak_process_kB": peak_rss_kb(),
        "yade": getattr(yade.config, "version", "?"),
        "omp_num_threads_env": os.environ.get("OMP_NUM_THREADS"),
        "plugin": plugin_info(),
    }


def driver(args, argv, log):
    """One child YADE per thread count (``yade -jT -n -x <this script> ...``, the yade of
    hmsph.framework.child.yade_command), each doing both models; their results merged."""
    yade = child.yade_command(args.yade)
    script = os.path.abspath(sys.argv[0])  # inside yade -x, __file__ is the yade launcher
    child_args = []
    skip = False
    for a in argv:  # drop --threads X, --json X, --markdown X
        if skip:
            skip = False
            continue
        if a in ("--threads", "--json", "--markdown"):
            skip = True
            continue
        if a.startswith(("--threads=", "--json=", "--markdown=")):
            continue
        child_args.append(a)
    runs = []
    for t in args.threads:
        with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
            out = f.name
        cmd = child.script_command(yade, script, child_args + ["--json", out], threads=t)
        log("running: " + " ".join(cmd))

        def relay(line, t=t):
            if line.startswith("[bench]"):
                log(f"  (j{t}) " + line[len("[bench] ") :].rstrip())

        ran = child.run(cmd, env=child.child_env({"OMP_NUM_THREADS": str(t)}), on_line=relay, tail_lines=200)
        if ran.returncode != 0 or not os.path.getsize(out):
            sys.stderr.write("".join(line + "\n" for line in ran.tail))
            raise SystemExit(f"child with {t} threads failed ({ran.reason})")
        with open(out) as f:
            runs.extend(json.load(f)["runs"])
        os.unlink(out)
    return runs


def main(argv):
    args = parse_args(argv)

    def log(msg):
        say("[bench] " + msg)

    doc = {
        "benchmark": "SPH pair vs DEM contact",
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": machine(),
        "command": " ".join(["yade", "-x", "bench_sph_vs_dem.py"] + argv),
        "settings": {k: v for k, v in vars(args).items() if k not in ("json", "markdown")},
    }
    if args.threads:
        doc["runs"] = driver(args, argv, log)
    else:
        doc["runs"] = [session(args, log)]
    emit(doc, args)


if __name__ == "__main__":
    main(sys.argv[1:])
