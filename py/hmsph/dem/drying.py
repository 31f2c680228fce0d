"""The drying run of a bonded bar (radii shrunk with the eigenstrain ramp), its crack
state, crack maps and summary."""

from __future__ import annotations

import math
import time

import numpy as np

from hmsph.framework import checks
from hmsph.framework import summary as run_summary
from hmsph.framework.progress import Clock, eta_s, say

from .defaults import DEFAULTS
from .scene import DemScene, _yade, run_with


class _Shrinkage:
    """Called by a PyRunner every few iterations: sets the radii of the free spheres
    to R0 (1 + eps_v(t)/3) (utils.growParticles), records the first broken bond and a
    short history, prints the progress line, stops the run at the end time."""

    def __init__(self, scene, shrinkage, duration, t_end, progress, progress_period):
        from yade import O, utils

        self.O, self.utils = O, utils
        self.scene, self.shrinkage, self.duration, self.t_end = scene, shrinkage, duration, t_end
        self.t0 = O.time
        self.factor = 1.0
        self.eps = 0.0
        self.first_crack = None
        self.first_crack_time = None
        self.first_top_crack = None
        self.calls = 0
        nz = scene.layout.grid[2]
        self.top_ids = [int(i) for i in scene.ids[scene.layout.layer == nz - 1]]
        self.history = []
        self.progress = progress
        self.clock = Clock(progress_period)
        self.next_record = 0.0

    def eps_at(self, t):
        return self.shrinkage * min(max((t - self.t0) / self.duration, 0.0), 1.0)

    def line(self):
        O = self.O
        t = O.time - self.t0
        wall = self.clock.wall_s()
        eta = eta_s(wall, t / self.t_end if self.t_end > 0 else 1.0)
        return (
            f"iter {O.iter:7d}  t {t:8.4f}/{self.t_end:.4f} s  shrinkage {self.eps:+.5f}"
            f"/{self.shrinkage:+.5f}  broken bonds {self.scene.broken_bonds():6d}  "
            f"wall {wall:7.1f} s  ETA {eta:6.1f} s"
        )

    def check_top(self):
        """Record the shrinkage when a top-layer sphere first lost a bond."""
        bodies = self.O.bodies
        if any(bodies[i].state.nbBrokenBonds > 0 for i in self.top_ids):
            self.first_top_crack = self.eps

    def __call__(self):
        O = self.O
        nb = self.scene.broken_bonds()
        if nb > 0 and self.first_crack is None:
            self.first_crack = self.eps  # the shrinkage imposed while it broke
            self.first_crack_time = O.time - self.t0
        self.calls += 1
        if nb > 0 and self.first_top_crack is None and self.calls % 20 == 0:
            self.check_top()
        t = O.time - self.t0
        eps = self.eps_at(O.time)
        f = 1.0 + eps / 3.0
        if f != self.factor:
            self.utils.growParticles(f / self.factor, updateMass=False, dynamicOnly=True)
            self.factor, self.eps = f, eps
        if t >= self.next_record:
            self.history.append([float(t), float(self.eps), int(nb)])
            self.next_record += self.t_end / 100.0
        if self.progress is not None and self.clock.due():
            self.progress(self.line())

    def finish(self) -> int:
        """After the run: the radii at the ramp's value of the end time (the last
        update may lag by < ``every`` steps), the first cracks if they came in those
        steps, the last history row. Returns the broken bonds."""
        O = self.O
        eps_end = self.eps_at(O.time)
        f_end = 1.0 + eps_end / 3.0
        if f_end != self.factor:
            self.utils.growParticles(f_end / self.factor, updateMass=False, dynamicOnly=True)
            self.factor, self.eps = f_end, eps_end
        nb = self.scene.broken_bonds()
        if nb > 0 and self.first_crack is None:
            self.first_crack, self.first_crack_time = self.eps, O.time - self.t0
        if nb > 0 and self.first_top_crack is None:
            self.check_top()
        self.history.append([float(O.time - self.t0), float(self.eps), int(nb)])
        return nb


def shrink(
    scene: DemScene,
    shrinkage: float = DEFAULTS["shrinkage"],
    duration: float = DEFAULTS["duration"],
    *,
    hold: float = 0.0,
    every: int = DEFAULTS["shrink_every"],
    progress=say,
    progress_period: float = DEFAULTS["progress_period"],
) -> dict:
    """Dry the bar: ramp the volumetric shrinkage linearly from 0 to ``shrinkage`` over
    ``duration`` seconds (then hold it ``hold`` seconds), by shrinking the free spheres'
    radii to R0 (1 + eps_v/3) every ``every`` iterations (a PyRunner calling
    ``utils.growParticles(..., updateMass=False, dynamicOnly=True)``; the fixed base
    keeps its size). Runs ``ceil((duration + hold)/dt)`` steps and blocks.

    ``progress`` receives a progress line (iteration, simulated time, shrinkage, broken
    bonds, wall time, ETA) every ``progress_period`` seconds of wall time; None for
    silence.

    Returns a dict: time_steps, dt_s, simulated_time_s, wall_time_s,
    first_crack_shrinkage (shrinkage imposed when the first bond broke, to within
    ``every`` steps; None if none broke), first_crack_time_s,
    first_top_crack_shrinkage (when a sphere of the top layer first lost a bond, to
    within 20 ``every`` steps), final_shrinkage, broken_bonds, tensile_breaks,
    shear_breaks, history ([t, shrinkage, broken bonds] about every 1 % of the run).
    """
    O, _, _ = _yade()
    if not isinstance(scene, DemScene):
        raise ValueError(f"scene must be a DemScene (from build_bar), got {type(scene).__name__}")
    shrinkage = checks.shrinkage("shrinkage", shrinkage)
    duration = checks.positive("duration", duration, "s")
    hold = checks.non_negative("hold", hold, "s")
    every = checks.integer("every", every, 1)
    period = checks.positive("progress_period", progress_period, "s")
    t_end = duration + hold
    dt = O.dt
    n_steps = int(math.ceil(t_end / dt - 1e-9))
    ctl = _Shrinkage(scene, shrinkage, duration, t_end, progress, period)
    it0 = O.iter
    wall0 = time.time()
    # Before the NewtonIntegrator: radii change between force evaluations.
    run_with("demShrinkage", ctl, n_steps, every)
    wall = time.time() - wall0
    nb = ctl.finish()
    if progress is not None:
        progress(ctl.line())
    return {
        "time_steps": int(O.iter - it0),
        "dt_s": float(dt),
        "simulated_time_s": float(O.time - ctl.t0),
        "wall_time_s": float(wall),
        "first_crack_shrinkage": None if ctl.first_crack is None else float(ctl.first_crack),
        "first_crack_time_s": None if ctl.first_crack_time is None else float(ctl.first_crack_time),
        "first_top_crack_shrinkage": None if ctl.first_top_crack is None else float(ctl.first_top_crack),
        "final_shrinkage": float(ctl.eps),
        "broken_bonds": int(nb),
        "tensile_breaks": int(scene.law.nbTensCracks),
        "shear_breaks": int(scene.law.nbShearCracks),
        "history": ctl.history,
    }


# ---------------------------------------------------------------------- results


def crack_state(scene: DemScene) -> dict:
    """Per real sphere (order of ``scene.ids``): ``ref_positions`` (n, 3) [m],
    ``positions`` (current, n x 3), ``broken`` (bonds lost, JCFpmState.nbBrokenBonds),
    ``bonds`` (initial bonds, nbInitBonds), ``damage`` (damageIndex, broken/initial),
    ``cracked`` (bool: lost at least one bond -- the DEM counterpart of the SPH rule
    "damage > 0 or fully fractured")."""
    O, _, _ = _yade()
    n = len(scene.ids)
    pos = np.empty((n, 3))
    broken = np.empty(n, dtype=np.int64)
    bonds = np.empty(n, dtype=np.int64)
    damage = np.empty(n)
    for k, i in enumerate(scene.ids):
        st = O.bodies[int(i)].state
        pos[k] = tuple(st.pos)
        broken[k] = st.nbBrokenBonds
        bonds[k] = st.nbInitBonds
        damage[k] = st.damageIndex
    return {
        "ref_positions": scene.ref_positions,
        "positions": pos,
        "broken": broken,
        "bonds": bonds,
        "damage": np.clip(damage, 0.0, 1.0),
        "cracked": cracked(broken),
    }


#: The DEM's crack rule, in words (the summary states it).
CRACK_RULE = "a sphere is cracked when it lost at least one bond"


def cracked(broken) -> np.ndarray:
    """The crack rule (:data:`CRACK_RULE`): True for the spheres that lost at least one
    bond (``broken``: bonds lost per sphere, JCFpmState.nbBrokenBonds)."""
    return np.asarray(broken) > 0


def maps_from(ref_positions, broken, damage, spacing: float, footprint):
    """The top/side crack maps of :mod:`hmsph.analysis` of a DEM bar from per-sphere
    arrays: reference positions [m], bonds lost (the rule of :func:`cracked`), the
    damage index (fraction of bonds lost, clipped to [0, 1]) as colour, voxel =
    ``spacing`` [m], the bar's rectangular ``footprint`` (xmin, xmax, ymin, ymax) [m]."""
    from hmsph import analysis

    return analysis.crack_maps(
        np.asarray(ref_positions, dtype=float),
        cracked(broken),
        value=np.clip(np.asarray(damage, dtype=float), 0.0, 1.0),
        spacing=float(spacing),
        footprint=tuple(footprint),
    )


def crack_maps(scene: DemScene, state: dict | None = None):
    """The top/side crack maps of :mod:`hmsph.analysis` for the DEM bar
    (:func:`maps_from`): reference positions of the real spheres, cracked = lost a bond,
    coloured by the damage index, voxel = dx, the bar's rectangular footprint."""
    st = crack_state(scene) if state is None else state
    return maps_from(
        st["ref_positions"], st["broken"], st["damage"], scene.layout.spacing, scene.layout.footprint
    )


def summary(
    scene: DemScene, result: dict, measures: dict, *, state: dict | None = None, extra: dict | None = None
) -> dict:
    """The run's summary in the schema shared with the SPH script
    (:data:`hmsph.framework.summary.SCHEMA`, doc/dem.md): model, sample, particles,
    fixed_particles, interactions, time_steps, dt_s, simulated_time_s, wall_time_s,
    peak_memory_mb, first_crack_shrinkage, final_shrinkage; then broken_bonds,
    measures and the DEM details (bonds, calibration, parameters, history, cracked
    spheres per layer)."""
    O, _, _ = _yade()
    st = crack_state(scene) if state is None else state
    layers = scene.layout.layer
    per_layer = [int(st["cracked"][layers == k].sum()) for k in range(scene.layout.grid[2])]
    out = run_summary.shared(
        model="DEM",
        sample=scene.layout.sample_summary(),
        particles=len(scene.ids),
        fixed_particles=len(scene.base_ids),
        interactions=O.interactions.countReal(),
        time_steps=result["time_steps"],
        dt_s=result["dt_s"],
        simulated_time_s=result["simulated_time_s"],
        wall_time_s=result["wall_time_s"],
        first_crack_shrinkage=result["first_crack_shrinkage"],
        final_shrinkage=result["final_shrinkage"],
    )
    out.update(
        {
            "broken_bonds": int(result["broken_bonds"]),
            "measures": measures,
            "dem": {
                "law": "JCFpm (Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM)",
                "bonds_initial": int(scene.n_bonds),
                "base_bonds": int(scene.n_base_bonds),
                "tensile_breaks": int(result.get("tensile_breaks", 0)),
                "shear_breaks": int(result.get("shear_breaks", 0)),
                "first_crack_time_s": result.get("first_crack_time_s"),
                "first_top_crack_shrinkage": result.get("first_top_crack_shrinkage"),
                "crack_rule": CRACK_RULE,
                "cracked_particles": int(st["cracked"].sum()),
                "cracked_particles_per_layer": per_layer,
                "threads": int(O.numThreads),
                "calibration": scene.calib.as_dict(),
                "parameters": dict(scene.parameters),
                "history": result.get("history", []),
            },
        }
    )
    if extra:
        out["dem"].update(extra)
    return out
