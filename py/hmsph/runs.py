"""The desiccation runs of ``scripts/werribee.py`` (bar) and ``scripts/disc.py`` (disc).

A run is: options -> :func:`prepare` (pure Python: checks every option, builds the
sample and the material, estimates the time step; raises ValueError naming the option
before anything is built) -> :func:`build` (the YADE scene: bodies, engines, a VTK
recorder and the run controller) -> :func:`start` (blocking, or in the background in an
interactive session) -> :func:`finish` (crack maps, PNG, ``fields.npz``,
``summary.json``). :func:`run` does all of it; :func:`main` is the command line
(``yade-batch`` table defaults, one-line errors, re-exec of YADE for more threads).

Loading (the method: doc/physics.md; the runs: doc/werribee.md): the real particles
take an imposed volumetric eigenstrain ramped linearly in time from 0 over
``duration`` (then held for ``hold``), through :class:`SphShrinkageEngine` --
``uniform`` at ``shrinkage`` for the bar, ``linear`` over height from
``top_shrinkage`` at the top layer to ``bottom_shrinkage`` at the bottom layer for the
disc. The base is fixed by three layers of virtual particles; all other faces are
free. With ``drying``, the shrinkage comes from drying instead (:class:`SphMoistureEngine`):
the particles start at the material's water content, the top evaporates
``evaporation_flux`` for ``drying_hours``, the water diffuses through the particles with
``diffusivity``, crack faces dry too (``crack_drying``), and each particle's shrinkage
eigenstrain follows its water content; the drying clock runs ``drying_hours`` / ``duration``
times faster than the mechanical one, so that ``duration`` keeps its meaning (the
mechanical time over which the load is applied). Local (Cundall) damping in
NewtonIntegrator makes the run quasi-static;
``density_scale`` multiplies the density (mass scaling, stated in the summary): dt
grows by its square root, and so does every simulated time.

Crack rule of the maps and measures: a particle is *cracked* when its largest damage so
far exceeds ``crack_threshold`` or it fractured fully at least once
(``maxDamage > crack_threshold or fullFractures > 0``), on the particles' reference
positions; the maps are coloured by maxDamage.

Units: SI in every function; the command line takes millimetres for lengths.
YADE is imported only inside the functions that need it (hmsph stays importable
without YADE).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from hmsph.framework import batch, callbacks, checks, outputs, threads
from hmsph.framework import summary as run_summary
from hmsph.framework.memory import peak_memory_mb, resident_mb
from hmsph.framework.progress import Clock, eta_s, say

__all__ = [
    "DEFAULTS",
    "KINDS",
    "Setup",
    "Run",
    "Controller",
    "prepare",
    "build",
    "start",
    "finish",
    "run",
    "crack_fields",
    "cracked",
    "crack_maps",
    "maps_from_outputs",
    "summary",
    "reanalyse",
    "peak_memory_mb",
    "say",
    "argument_parser",
    "parse_options",
    "table_defaults",
    "default_out",
    "main",
]

KINDS = ("bar", "disc")
# The loading-rate study (doc/validation.md): the bar thickness [m] whose crack count and
# spacing are converged at the default ramp, and the slowest ramp [s] the 16 mm bar ran at.
RATE_CONVERGED_THICKNESS = 0.008
RATE_STUDIED_RAMP = 2.4
SHRINKAGE_FORMS = ("eigenstrain", "stress")  # SphShrinkageEngine.form

_COMMON = {
    "spacing": 0.002,  # m, particle spacing dx
    "gwc": 80.0,  # % water content (Werribee clay; density of the disc)
    "hold": 0.0,  # s, held at the final shrinkage afterwards
    "damping": 0.6,  # NewtonIntegrator local damping
    "density_scale": 4.0,  # mass scaling: density x k, dt x sqrt(k)
    "courant": 0.3,  # CFL number of SphTimeStepper
    "threads": None,  # OpenMP threads; None: YADE's -j if given, else 2
    "vtk_every": None,  # iterations between VTK frames; None: about vtk_frames
    "vtk_frames": 20,  # frames of the VTK series when vtk_every is None
    "strength_scatter": 0.1,  # coefficient of variation of the particles' strengths (Weibull)
    "correlation_length": 0.004,  # m, correlation length of that scatter (0: per particle)
    "seed": 1,  # seed of the strength field
    "lattice_angle": 0.0,  # degrees, the particle lattice turned about the vertical
    "wall_shear": 0.0,  # SphWallShearEngine.residualShear: the broken base's shear strength / C; 0: none
    "shrinkage_form": "eigenstrain",  # SphShrinkageEngine.form: 'eigenstrain' or 'stress'
    "crack_threshold": 0.2,  # cracked = maxDamage > threshold or fully fractured
    "drying": False,  # shrinkage from drying (SphMoistureEngine) instead of the ramp
    "drying_hours": 4.0,  # h, drying time, mapped onto `duration` of mechanical time
    "evaporation_flux": 2.3e-5,  # kg/(m^2 s) at the top (2 mm of water a day)
    "diffusivity": 1e-8,  # m^2/s, moisture diffusivity (constant law)
    "crack_drying": 1.0,  # evaporation through crack faces, x that of the top
    "progress_period": 5.0,  # wall seconds between progress lines
    "out": None,  # output folder; None: default_out()
}

#: Defaults of the command line and of :func:`run`, per kind (SI units).
DEFAULTS = {
    # duration: the ramp time of the shrinkage [s] (simulated, mass-scaled). The bar's is the
    # ramp at which doubling it moves its mean crack count and spacing by less than 10 %
    # (41 p-wave transits along the bar, doc/validation.md "Loading rate").
    "bar": dict(_COMMON, length=0.25, width=0.03, thickness=0.008, shrinkage=-0.05, duration=1.2),
    "disc": dict(
        _COMMON,
        diameter=0.064,
        thickness=0.008,
        top_shrinkage=-0.02,
        bottom_shrinkage=-0.01,
        duration=0.1,
        shrinkage_form="stress",
    ),
}

_LENGTHS = ("length", "width", "thickness", "diameter", "spacing", "correlation_length")
_PROG = {"bar": "yade scripts/werribee.py", "disc": "yade scripts/disc.py"}


# ------------------------------------------------------------------------- setup


@dataclass
class Setup:
    """Everything a run needs, checked, before YADE is touched.

    Attributes:
        kind: ``"bar"`` or ``"disc"``.
        opts: the options (SI units), defaults filled in, ``out`` resolved.
        sample: the :class:`hmsph.samples.Sample`.
        material: the :class:`hmsph.materials.Material` as simulated (density scaled).
        base_material: the same before mass scaling.
        dt_estimate: courant h / c_p [s] (what SphTimeStepper sets at rest).
        t_end: duration + hold [s].
        steps_estimate: t_end / dt_estimate.
        vtk_every: iterations between VTK frames (0: final state only).
        shrinkage_top, shrinkage_bottom: final volumetric shrinkage of the top and the
            bottom layer (equal for the bar).
        strength: the real particles' strength factors (None: no scatter, or not drawn
            yet, see :func:`with_strength`).
    """

    kind: str
    opts: dict
    sample: object
    material: object
    base_material: object
    dt_estimate: float
    t_end: float
    steps_estimate: int
    vtk_every: int
    shrinkage_top: float
    shrinkage_bottom: float
    strength: np.ndarray | None = None

    @property
    def out(self) -> Path:
        return Path(self.opts["out"])

    @property
    def z_bottom(self) -> float:
        """Height of the bottom layer of real particles [m]."""
        return 0.5 * self.sample.spacing

    @property
    def z_top(self) -> float:
        """Height of the top layer of real particles [m]."""
        return (self.sample.nz - 0.5) * self.sample.spacing

    def describe(self) -> str:
        s, m, o = self.sample, self.material, self.opts
        d = s.dims
        if self.kind == "bar":
            geo = f"bar {d['length']*1e3:g} x {d['width']*1e3:g} x {d['thickness']*1e3:g} mm"
            load = f"shrinkage {self.shrinkage_top:+.4g}"
        else:
            geo = f"disc D {d['diameter']*1e3:g} mm x {d['thickness']*1e3:g} mm"
            load = f"shrinkage {self.shrinkage_top:+.4g} (top) to {self.shrinkage_bottom:+.4g} (bottom)"
        if o["shrinkage_form"] == "stress":
            load += " as shrinkage stress E x strain"
        if o["drying"]:
            load = (
                f"drying from the top for {o['drying_hours']:g} h ({o['evaporation_flux']:g} kg/(m^2 s), "
                f"D {o['diffusivity']:g} m^2/s)"
                + (", E and strengths following the water content" if self.kind == "bar" else "")
            )
        return (
            f"{geo}, spacing {s.spacing*1e3:g} mm: {s.n_real} particles + {s.n_virtual} virtual "
            f"({s.nx} x {s.ny} x {s.nz}); {m.name}, E {m.young/1e6:.4g} MPa, sig_t "
            f"{m.tensile_strength/1e3:.4g} kPa, G_I {m.G_I:.4g} N/m, density "
            f"{m.density:.5g} kg/m^3 (x{o['density_scale']:g} mass scaling); {load} "
            f"over {o['duration']:g} s (+{o['hold']:g} s hold), damping {o['damping']:g}, "
            + (
                f"the broken base keeps a shear strength of {o['wall_shear']:g} C, "
                if o["wall_shear"] > 0
                else ""
            )
            + f"dt ~{self.dt_estimate:.3e} s, ~{self.steps_estimate} steps"
        )

    def rate_note(self) -> str | None:
        """A note for a shrinking bar thicker than the one whose crack pattern the
        loading-rate study found converged at the default ramp (doc/validation.md,
        "Loading rate"), else None."""
        o = self.opts
        if self.kind != "bar" or o["drying"] or o["thickness"] <= RATE_CONVERGED_THICKNESS * (1 + 1e-9):
            return None
        if o["wall_shear"] > 0:  # the bar no longer slides: the note's reason does not hold
            return None
        return (
            f"note: a bar thicker than {RATE_CONVERGED_THICKNESS * 1e3:g} mm may form fewer cracks at a "
            f"slower ramp: the {RATE_CONVERGED_THICKNESS * 1e3:g} mm bar's crack count is converged in "
            f"the loading rate from the {DEFAULTS['bar']['duration']:g} s ramp on, the 16 mm bar's fell "
            f"at each doubling of the ramp up to {RATE_STUDIED_RAMP:g} s, as it slid further on its broken "
            f"bottom layer (doc/validation.md, Loading rate); this run's ramp is {o['duration']:g} s "
            f"(--duration). With --wall-shear 0.5 (the broken base keeps a shear strength of half the "
            f"soil's cohesion) the 16 mm bar did not slide, and kept its count from the 0.6 to the 1.2 s ramp"
        )


def default_out(kind: str, opts: dict) -> str:
    """``out/werribee-h<h>-dx<dx>`` or ``out/disc-h<h>-dx<dx>`` (mm); under yade-batch
    the line's description is appended (:func:`hmsph.framework.outputs.run_folder`)."""
    return outputs.run_folder("werribee" if kind == "bar" else "disc", opts["thickness"], opts["spacing"])


def prepare(kind: str, opts: dict | None = None, *, draw_strength: bool = True) -> Setup:
    """Check the options and build the sample and the material (numpy only, no YADE).

    ``opts``: keys of :data:`DEFAULTS` [kind] (SI units); missing keys take the defaults.
    Raises ValueError naming the option for any bad value, before anything is built.
    ``draw_strength=False`` leaves the strength field out (``strength`` None), for a
    check of the options that is followed by :func:`with_strength` (the field of the
    0.8 mm bar takes some 90 s to draw).
    """
    from hmsph import materials, samples

    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    o = dict(DEFAULTS[kind])
    unknown = set(opts or {}) - set(o)
    if unknown:
        raise ValueError(f"unknown option(s) for a {kind} run: {', '.join(sorted(unknown))}")
    o.update({k: v for k, v in (opts or {}).items()})

    for name in ("spacing", "thickness") + (("length", "width") if kind == "bar" else ("diameter",)):
        checks.positive(name, o[name], "m")
    for name in ("duration", "density_scale", "progress_period"):
        checks.positive(name, o[name])
    checks.non_negative("hold", o["hold"], "s")
    checks.in_range("damping", o["damping"], 0, 1)
    checks.in_range("courant", o["courant"], 0, 1, low_open=True, high_open=False)
    checks.in_range("crack_threshold", o["crack_threshold"], 0, 1)
    if o["strength_scatter"] != 0:
        checks.in_range("strength_scatter", o["strength_scatter"], 0.01, 1.0, low_open=False, high_open=False)
    checks.non_negative("correlation_length", o["correlation_length"], "m")
    checks.integer("seed", o["seed"], 0)
    checks.number("lattice_angle", o["lattice_angle"])
    checks.non_negative("wall_shear", o["wall_shear"])
    if o["shrinkage_form"] not in SHRINKAGE_FORMS:
        raise ValueError(f"shrinkage_form must be one of {SHRINKAGE_FORMS}, got {o['shrinkage_form']!r}")
    if not isinstance(o["drying"], bool):
        raise ValueError(f"drying must be True or False, got {o['drying']!r}")
    checks.positive("drying_hours", o["drying_hours"], "h")
    checks.non_negative("evaporation_flux", o["evaporation_flux"], "kg/(m^2 s)")
    checks.positive("diffusivity", o["diffusivity"], "m^2/s")
    checks.in_range("crack_drying", o["crack_drying"], 0, 1, high_open=False)
    if o["drying"] and o["evaporation_flux"] == 0:
        raise ValueError("evaporation_flux must be positive in a drying run (nothing would dry)")
    for name, minimum in (("threads", 1), ("vtk_every", 0), ("vtk_frames", 0)):
        if o[name] is not None or name == "vtk_frames":
            checks.integer(name, o[name], minimum)

    if kind == "bar":
        top = bottom = checks.shrinkage("shrinkage", o["shrinkage"])
        mat0 = materials.werribee_clay(checks.number("gwc", o["gwc"]))
        sample = samples.werribee_bar(
            o["length"], o["width"], o["thickness"], o["spacing"], lattice_angle=o["lattice_angle"]
        )
    else:
        top = checks.shrinkage("top_shrinkage", o["top_shrinkage"])
        bottom = checks.shrinkage("bottom_shrinkage", o["bottom_shrinkage"])
        mat0 = materials.disc_material(gwc_for_density=checks.number("gwc", o["gwc"]))
        materials._check_gwc(o["gwc"])
        sample = samples.disc(o["diameter"], o["thickness"], o["spacing"], lattice_angle=o["lattice_angle"])
    mat = mat0.with_density(mat0.density * o["density_scale"])
    strength = _strength_field(sample, o) if draw_strength else None

    h = materials.SMOOTHING_RATIO * sample.spacing  # FracturingSphMat.smoothingRatio's default
    dt = o["courant"] * h / mat.p_wave_speed
    t_end = o["duration"] + o["hold"]
    steps = int(math.ceil(t_end / dt))
    vtk_every = o["vtk_every"]
    if vtk_every is None:
        vtk_every = max(1, int(round(steps / o["vtk_frames"]))) if o["vtk_frames"] > 0 else 0
    if o["out"] is None:
        o["out"] = default_out(kind, o)
    o["out"] = str(o["out"])
    return Setup(
        kind=kind,
        opts=o,
        sample=sample,
        material=mat,
        base_material=mat0,
        dt_estimate=dt,
        t_end=t_end,
        steps_estimate=steps,
        vtk_every=int(vtk_every),
        shrinkage_top=top,
        shrinkage_bottom=bottom,
        strength=strength,
    )


def _strength_field(sample, o: dict):
    """The particles' strength factors of the options o (None without scatter)."""
    from hmsph import materials

    if o["strength_scatter"] <= 0:
        return None
    return materials.strength_field(
        sample.real_positions,
        o["strength_scatter"],
        correlation_length=o["correlation_length"],
        seed=o["seed"],
    )


def with_strength(setup: Setup) -> Setup:
    """``setup`` with its strength field, drawn if ``prepare(..., draw_strength=False)``
    left it out; the same field :func:`prepare` draws."""
    if setup.strength is not None:
        return setup
    return replace(setup, strength=_strength_field(setup.sample, setup.opts))


# ---------------------------------------------------------------------- the run


class Controller:
    """Called every iteration by a PyRunner: records the shrinkage at the first crack
    and a history (about every 1 % of the run), prints the progress line every
    ``progress_period`` wall seconds, and stops the run at ``t_end`` (once the final
    shrinkage is applied); in a background run it then calls :func:`finish`."""

    def __init__(self, run_, progress, progress_period, background):
        from yade import O

        self.O = O
        self.run = run_
        self.progress = progress
        self.clock = Clock(progress_period)
        self.background = background
        self.t0 = O.time
        self.it0 = O.iter
        self.first_crack = None
        self.first_crack_time = None
        self.first_full = None
        self.history = []
        self.next_record = 0.0
        self.done = False
        self.applied = 0.0  # ramp fraction the particles carry after this step
        self._set = 0.0  # ramp fraction set for the next step
        self.applied_shrinkage = 0.0  # drying: the mean eigenstrain the particles carry
        self._set_shrinkage = 0.0
        self.first_crack_gwc = None  # drying: mean water content [%] and drying time [h]
        self.first_crack_hours = None
        self.first_crack_depth = None  # drying: depth of the first crack below the top [m]
        self.wall_end = None
        self.end_iter = self.end_time = None
        self.error = None

    def shrinkage(self) -> float:
        """Volumetric shrinkage imposed so far on the top layer (all of the bar): the
        ramp's value the stress engine applied in this step, i.e. the one the shrinkage
        engine (after it in the engine list) set in the previous step. In a drying run:
        the mean eigenstrain of the real particles, from their mean water content."""
        if self.run.setup.opts["drying"]:
            return self.applied_shrinkage
        return self.applied * self.run.setup.shrinkage_top

    def _loading(self):
        """(fraction of the loading done, mean eigenstrain set for the next step)."""
        e = self.run.shrink
        if not self.run.setup.opts["drying"]:
            return float(e.progress), 0.0
        m = self.run.material
        w = max(e.meanWaterContent, m.shrinkageLimit)
        hours = e.dryingTime / 3600.0
        mean = m.shrinkageCoefficient * (w - m.referenceWaterContent)
        return hours / self.run.setup.opts["drying_hours"], mean

    def drying_text(self) -> str:
        if not self.run.setup.opts["drying"]:
            return ""
        e = self.run.shrink
        return f"  GWC {100 * e.meanWaterContent:6.2f} %  drying {e.dryingTime / 3600:6.2f} h"

    def line(self) -> str:
        O, st, s = self.O, self.run.stress, self.run.setup
        t = O.time - self.t0
        wall = self.clock.wall_s()
        eta = eta_s(wall, t / s.t_end if s.t_end > 0 else 1.0)
        target = "" if s.opts["drying"] else f"/{s.shrinkage_top:+.4f}"
        return (
            f"iter {O.iter:7d}  t {t:.4f}/{s.t_end:.4g} s  shrinkage {self.shrinkage():+.5f}"
            f"{target}  cracked {st.nCracked:6d}  active {st.nActiveCracks:6d}  "
            f"full fractures {st.nFullyFractured:6d}{self.drying_text()}  "
            f"memory {_gib(resident_mb())}  wall {wall:7.1f} s  ETA {eta:6.1f} s"
        )

    def record(self):
        O, st = self.O, self.run.stress
        row = [
            float(O.time - self.t0),
            float(self.shrinkage()),
            int(st.nCracked),
            int(st.nActiveCracks),
            int(st.nFullyFractured),
            float(st.maxDamage),
            resident_mb(),
        ]
        if self.run.setup.opts["drying"]:
            e = self.run.shrink
            row += [float(100 * e.meanWaterContent), float(e.dryingTime / 3600)]
            row.append(float(1e3 * self.crack_depth()))
        self.history.append(row)

    def _cracked_real(self):
        """Whether each real particle (order of the sample's real positions) is cracked by
        the run's crack rule, read from the bodies."""
        O, s = self.O, self.run.setup
        thr = s.opts["crack_threshold"]
        states = [O.bodies[i].state for i, v in zip(self.run.ids, s.sample.is_virtual) if not v]
        return np.array([st.maxDamage > thr or st.fullFractures > 0 for st in states])

    def crack_depth(self) -> float:
        """Depth [m] to which the cracks reach down from the top: over the columns of real
        particles whose top particle is cracked, the deepest run of cracked particles
        down from it, less half a spacing below the last (0 without a crack at the top)."""
        return column_crack_depth(self.run.setup.sample, self._cracked_real())

    def __call__(self):
        if self.done:
            return
        O, st, s = self.O, self.run.stress, self.run.setup
        t = O.time - self.t0
        fraction, mean = self._loading()
        self.applied, self._set = self._set, fraction
        self.applied_shrinkage, self._set_shrinkage = self._set_shrinkage, mean
        if self.first_crack is None and st.nCracked > 0:
            self.first_crack, self.first_crack_time = self.shrinkage(), t
            if s.opts["drying"]:
                self.first_crack_gwc = float(100 * self.run.shrink.meanWaterContent)
                self.first_crack_hours = float(self.run.shrink.dryingTime / 3600)
                # where it started: the depth below the top of the highest cracked particle
                z = s.sample.real_positions[:, 2]
                real = [i for i, v in zip(self.run.ids, s.sample.is_virtual) if not v]
                hit = np.array([O.bodies[i].state.maxDamage > 0 for i in real])
                self.first_crack_depth = float(z.max() - z[hit].max()) if hit.any() else None
        if self.first_full is None and st.nFullyFractured > 0:
            self.first_full = self.shrinkage()
        if t >= self.next_record:
            self.record()
            self.next_record += s.t_end / 100.0
        now = time.time()
        if self.progress is not None and self.clock.due(now):
            self.progress(self.line())
        if t >= s.t_end and self.applied >= 1.0:
            self.done = True
            self.wall_end = now
            self.record()
            if self.progress is not None:
                self.progress(self.line())
            # Stop after this step completes (O.pause() would let O.wait() return while
            # the rest of the step, NewtonIntegrator, still runs).
            O.stopAtIter = O.iter + 1
            self.end_iter, self.end_time = O.iter + 1, O.time + O.dt
            if self.background:
                # Nobody waits in the main thread: write the outputs from here, in the
                # simulation thread (stress and crack state of this step).
                try:
                    finish(self.run, progress=self.progress)
                except Exception as e:  # noqa: BLE001 - report, do not kill the session
                    self.error = e
                    print(f"hmsph: writing the outputs failed: {e}", file=sys.stderr)


@dataclass
class Run:
    """A built scene: the :class:`Setup`, the body ids (order of ``setup.sample``), the
    engines the run reads, the controller, timings."""

    setup: Setup
    ids: list
    stress: object
    shrink: object  # the SphShrinkageEngine, or the SphMoistureEngine of a drying run
    recorder: object
    stepper: object
    controller: Controller | None = None
    material: object = None  # the FracturingSphMat of the real particles
    threads: int = 1
    build_time_s: float = 0.0
    summary: dict | None = None
    timings: dict = field(default_factory=dict)
    plugin: dict = field(default_factory=dict)


def _gib(mb: float | None) -> str:
    """A progress line's memory field: ``mb`` [MiB] in GiB, two decimals."""
    return "    -    " if mb is None else f"{mb / 1024:5.2f} GiB"


def _yade():
    try:
        from yade import O, wrapper
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("hmsph.runs needs YADE: run the scripts with `yade`") from e
    return O, wrapper


def build(setup: Setup, *, progress=say, background=False) -> Run:
    """Build the scene of ``setup`` in YADE (resets the current scene): the particles
    (``hmsph.scene``), the engines (collider, SPH interaction loop, SphStressEngine,
    SphShrinkageEngine, SphTimeStepper, SphVtkRecorder, the controller's PyRunner,
    NewtonIntegrator), the OpenMP threads of the engines."""
    import hmsph.scene as hs

    O, w = _yade()
    o = setup.opts
    t0 = time.time()
    O.reset()
    drying = o["drying"]
    moist = {}
    if drying:
        # the solids and the water of the real clay: mass scaling changes neither
        w0 = float(o["gwc"]) / 100.0
        rho_d = setup.base_material.density / (1.0 + w0)
        moist = {
            # Werribee clay's E, sig_t and G_I follow its water content (Tran et al. 2020);
            # the disc material has no such laws
            "waterDependence": setup.kind == "bar",
            "diffusivity": float(o["diffusivity"]),
            "referenceWaterContent": w0,
            "dryDensity": rho_d,
            "shrinkageCoefficient": rho_d / 1000,
        }
    mat = hs.material(setup.material, **moist)
    ids = hs.add_sample(setup.sample, mat, strength=setup.strength, drying_surface="top" if drying else None)
    moisture = None
    if drying:
        moisture = w.SphMoistureEngine(
            surfaceLaw="flux",
            evaporationFlux=float(o["evaporation_flux"]),
            crackDrying=float(o["crack_drying"]),
            timeScale=3600.0 * o["drying_hours"] / o["duration"],
            label="sphMoisture",
        )
        shrink = None
    elif setup.kind == "bar":
        shrink = w.SphShrinkageEngine(
            mode="uniform",
            form=o["shrinkage_form"],
            finalShrinkage=setup.shrinkage_top,
            duration=o["duration"],
            label="sphShrinkage",
        )
    else:
        shrink = w.SphShrinkageEngine(
            mode="linear",
            form=o["shrinkage_form"],
            topShrinkage=setup.shrinkage_top,
            bottomShrinkage=setup.shrinkage_bottom,
            zBottom=setup.z_bottom,
            zTop=setup.z_top,
            duration=o["duration"],
            label="sphShrinkage",
        )
        if not setup.z_top > setup.z_bottom:  # one layer: uniform at the top value
            shrink.mode, shrink.finalShrinkage = "uniform", setup.shrinkage_top
    out = outputs.make(setup.out)
    recorder = w.SphVtkRecorder(fileName=str(out / "sph-"), iterPeriod=setup.vtk_every, label="sphVtk")
    runner = w.PyRunner(iterPeriod=1, label="sphRunControl")
    extra = [recorder, runner]
    if o["wall_shear"] > 0:
        # last before NewtonIntegrator: it adds its forces to those of the step
        extra.append(w.SphWallShearEngine(residualShear=float(o["wall_shear"]), label="sphWallShear"))
    O.engines = hs.engines(
        damping=o["damping"],
        shrinkage=shrink,
        courant=o["courant"],
        extra=extra,
        moisture=moisture,
    )
    available = int(O.numThreads)
    threads = available if o["threads"] is None else min(int(o["threads"]), available)
    if o["threads"] is not None and int(o["threads"]) > available:
        print(
            f"hmsph: {o['threads']} threads asked for, YADE has {available} "
            f"(start it with yade -j{o['threads']}); using {available}",
            file=sys.stderr,
        )
    for e in O.engines:
        e.ompThreads = threads if threads < available else -1
    O.dt = setup.dt_estimate
    by_label = {getattr(e, "label", ""): e for e in O.engines}
    r = Run(
        setup=setup,
        ids=list(ids),
        stress=by_label["sphStress"],
        shrink=moisture if drying else shrink,
        recorder=recorder,
        stepper=by_label["sphTimeStepper"],
        threads=threads,
        build_time_s=time.time() - t0,
        material=mat,
    )
    r.plugin = _plugin_info()  # read now: the library YADE loaded at start-up
    r.controller = Controller(r, progress, o["progress_period"], background)
    runner.command = callbacks.register("sphRunControl", r.controller)
    return r


def start(r: Run, *, background=False):
    """Run until the end time: in the background (``O.run()``, returns at once; the
    controller writes the outputs at the end), or blocking, then :func:`finish`.
    Returns the summary (blocking) or the :class:`Run` (background)."""
    O, _ = _yade()
    r.controller.background = background
    r.controller.clock.restart()
    if background:
        O.run()
        return r
    O.run()
    O.wait()
    if not r.controller.done:
        raise RuntimeError(
            f"the run stopped at t = {O.time:.4g} s before its end time "
            f"{r.setup.t_end:.4g} s (see the message above)"
        )
    return finish(r, progress=r.controller.progress)


# ------------------------------------------------------------------- results


def crack_fields(r: Run | None = None) -> dict:
    """Per real particle (sample order): ``refPos``, ``pos``, ``maxDamage``, ``damage``,
    ``fullFractures``, ``crackActive``, ``opening``, ``shrinkage``; from the current
    scene (``hmsph.scene.fields``)."""
    import hmsph.scene as hs

    f = hs.fields(include_boundary=False)
    if r is not None:
        ids = np.asarray(r.ids)[~np.asarray(r.setup.sample.is_virtual)]
        order = {int(i): k for k, i in enumerate(f["id"])}
        idx = np.array([order[int(i)] for i in ids])
        f = {k: v[idx] for k, v in f.items()}
    return f


def cracked(fields: dict, threshold: float) -> np.ndarray:
    """The crack rule: maxDamage > threshold or at least one full fracture."""
    return (np.asarray(fields["maxDamage"]) > threshold) | (np.asarray(fields["fullFractures"]) > 0)


def column_crack_depth(sample, cracked_real) -> float:
    """Depth [m] the cracks reach down from the top: over the columns (same x, y) of real
    particles whose top particle is cracked, the longest run of cracked particles from the
    top down, as (number of particles) x spacing; 0 if no top particle is cracked."""
    pos = np.asarray(sample.real_positions)
    cracked_real = np.asarray(cracked_real, dtype=bool)
    if not cracked_real.any():
        return 0.0
    dx = sample.spacing
    key = np.round(pos[:, :2] / (0.25 * dx)).astype(np.int64)
    order = np.lexsort((-pos[:, 2], key[:, 1], key[:, 0]))  # columns, each from the top down
    k, c = key[order], cracked_real[order]
    new_column = np.ones(len(order), dtype=bool)
    new_column[1:] = np.any(k[1:] != k[:-1], axis=1)
    deepest, run, alive = 0, 0, False
    for first, hit in zip(new_column, c):
        if first:
            run, alive = 0, True
        if alive and hit:
            run += 1
            deepest = max(deepest, run)
        else:
            alive = False
    return float(deepest * dx)


def crack_maps(setup: Setup, fields: dict):
    """The :class:`hmsph.analysis.CrackMaps` of the run: reference positions, the crack
    rule of :func:`cracked`, coloured by maxDamage, crack opening, voxel = dx, the bar's
    rectangular footprint (a disc's columns otherwise)."""
    s = setup.sample
    return _maps_from(s.kind, fields, s.spacing, s.footprint, setup.opts["crack_threshold"])


def maps_from_outputs(fields: dict, summary: dict, crack_threshold: float | None = None):
    """The crack maps of a finished run from its outputs: ``fields`` (the arrays of its
    ``fields.npz``) and ``summary`` (its ``summary.json``: the sample, and the crack
    threshold unless ``crack_threshold`` is given). The rule and settings of
    :func:`crack_maps`."""
    sample = summary["sample"]
    thr = summary["parameters"]["crack_threshold"] if crack_threshold is None else crack_threshold
    return _maps_from(sample["kind"], fields, sample["spacing_m"], tuple(sample["footprint_m"]), thr)


def _maps_from(kind, fields, spacing, footprint, threshold):
    from hmsph import analysis

    return analysis.crack_maps(
        np.asarray(fields["refPos"]),
        cracked(fields, threshold),
        value=np.asarray(fields["maxDamage"], dtype=float),
        opening=np.asarray(fields["opening"], dtype=float),
        spacing=spacing,
        footprint=footprint if kind == "bar" else None,
    )


def _title(kind, dims, spacing, shrinkage, measures):
    n_tc = measures.get("n_transverse_cracks")
    return (
        f"SPH {kind}, h = {dims['thickness']*1e3:g} mm, dx = {spacing*1e3:g} mm, "
        f"shrinkage {shrinkage:+.3f}"
        + (
            f": {n_tc} transverse cracks"
            if n_tc is not None
            else f": CIF {measures['crack_intensity_factor']:.3f}"
        )
    )


def reanalyse(out, crack_threshold: float | None = None, *, write: bool = True) -> dict:
    """Measure a finished run again from its ``fields.npz`` and ``summary.json`` (no
    YADE needed), e.g. with another ``crack_threshold``; with ``write``, rewrites
    ``sph_crack_maps.png`` and the ``measures`` (and the crack rule) of summary.json.
    Returns the updated summary."""
    from hmsph import analysis, plots

    out = Path(out)
    summ = run_summary.load(out / "summary.json")
    f = dict(np.load(out / "fields.npz"))
    par = summ["parameters"]
    thr = checks.in_range(
        "crack_threshold", par["crack_threshold"] if crack_threshold is None else crack_threshold, 0, 1
    )
    maps = maps_from_outputs(f, summ, thr)
    sample = summ["sample"]
    measures = analysis.crack_measures(maps, lattice_angle=par.get("lattice_angle", 0.0))
    summ["measures"] = measures
    par["crack_threshold"] = thr
    par["crack_rule"] = _crack_rule(thr)
    summ["sph"]["cracked_particles_rule"] = int(cracked(f, thr).sum())
    if write:
        plots.save_crack_maps(
            maps,
            out / "sph_crack_maps.png",
            title=_title(
                sample["kind"], sample["dims_m"], sample["spacing_m"], summ["final_shrinkage"], measures
            ),
            value_label="max damage (black: cracked)",
        )
        run_summary.save(summ, out / "summary.json")
    return summ


def _crack_rule(threshold):
    return f"maxDamage > {threshold:g} or fullFractures > 0, on the reference positions"


def _plugin_info() -> dict:
    """Which libhmsph.so YADE loaded: path, modification time, SHA-256 (provenance; read
    when the scene is built, soon after YADE loaded its plugins)."""
    import datetime
    import hashlib

    try:
        from yade import config

        path = Path(config.libDir) / "libhmsph.so"
        data = path.read_bytes()
        mtime = datetime.datetime.fromtimestamp(path.stat().st_mtime, datetime.timezone.utc)
        return {
            "path": str(path),
            "modified_utc": mtime.isoformat(timespec="seconds"),
            "sha256": hashlib.sha256(data).hexdigest(),
        }
    except Exception as e:  # noqa: BLE001 - provenance only
        return {"error": str(e)}


def _material_settings(r: Run) -> dict:
    """The SPH settings of the FracturingSphMat the real particles are made of."""
    O, _ = _yade()
    mat = O.bodies[int(r.ids[0])].material
    out = {}
    for k, v in mat.dict().items():
        if isinstance(v, (bool, int, float, str)) and k not in ("id", "label"):
            out[k] = v
    return out


def summary(r: Run, measures: dict, fields: dict) -> dict:
    """The run's summary, in the schema shared with the DEM script
    (:data:`hmsph.framework.summary.SCHEMA`): model, sample, particles,
    fixed_particles, interactions, time_steps, dt_s, simulated_time_s, wall_time_s,
    peak_memory_mb, first_crack_shrinkage, final_shrinkage; then full_fractures,
    measures, parameters (:func:`_parameters`) and the ``sph`` details
    (:func:`_sph_details`)."""
    O, _ = _yade()
    s, c = r.setup, r.controller
    steps = int((O.iter if c.end_iter is None else c.end_iter) - c.it0)
    sim = float((O.time if c.end_time is None else c.end_time) - c.t0)
    wall = float((c.wall_end or time.time()) - c.clock.wall0)
    sample = s.sample.summary()
    sample.update(
        {
            "footprint_m": [float(v) for v in s.sample.footprint],
            "base": "three layers of fixed virtual particles, three spacings beyond the footprint",
            "free_faces": "sides and top",
        }
    )
    params = _parameters(r)
    out = run_summary.shared(
        model="SPH",
        sample=sample,
        particles=s.sample.n_real,
        fixed_particles=s.sample.n_virtual,
        interactions=O.interactions.countReal(),
        time_steps=steps,
        dt_s=sim / steps if steps else O.dt,
        simulated_time_s=sim,
        wall_time_s=wall,
        first_crack_shrinkage=c.first_crack,
        final_shrinkage=c.shrinkage(),
    )
    out.update(
        {
            "full_fractures": int(r.stress.nFullyFractured),
            "measures": measures,
            "parameters": params,
            "sph": _sph_details(r, fields),
        }
    )
    if s.opts["drying"]:
        out["drying"] = _drying_details(r, fields)
    return out


def _drying_details(r: Run, fields: dict) -> dict:
    """The summary's ``drying`` entry: the water content and drying time at the first
    crack, at the end, the water evaporated, and the drying clock."""
    e, c, m = r.shrink, r.controller, r.material
    wc = np.asarray(fields["waterContent"])
    z = np.asarray(fields["refPos"])[:, 2]
    top = z > z.max() - 0.5 * r.setup.sample.spacing
    bottom = z < z.min() + 0.5 * r.setup.sample.spacing
    return {
        "first_crack_gwc_pct": c.first_crack_gwc,
        "first_crack_drying_time_h": c.first_crack_hours,
        "first_crack_depth_mm": None if c.first_crack_depth is None else 1e3 * c.first_crack_depth,
        "final_crack_depth_mm": float(1e3 * c.crack_depth()),
        "thickness_mm": float(1e3 * r.setup.opts["thickness"]),
        "final_mean_gwc_pct": float(100 * e.meanWaterContent),
        "final_top_gwc_pct": float(100 * wc[top].mean()),
        "final_bottom_gwc_pct": float(100 * wc[bottom].mean()),
        "drying_time_h": float(e.dryingTime / 3600),
        "evaporated_kg": float(e.evaporated),
        "drying_surface_m2": float(e.surfaceArea),
        "crack_face_area_m2": float(e.crackArea),
        "time_scale": float(e.timeScale),
        "evaporation_flux_kg_m2_s": float(e.evaporationFlux),
        "diffusivity_m2_s": float(m.diffusivity),
        "shrinkage_law": {
            "coefficient": float(m.shrinkageCoefficient),
            "limit": float(m.shrinkageLimit),
            "reference_water_content": float(m.referenceWaterContent),
        },
    }


def _parameters(r: Run) -> dict:
    """The summary's ``parameters``: the options, and what the run made of them (the
    material, the mass scaling, the loading, the crack rule, the plugin's material
    settings, threads, derived speeds and lengths)."""
    s = r.setup
    m, m0 = s.material, s.base_material
    params = {k: v for k, v in s.opts.items()}
    params.update(
        {
            "material": m0.as_dict(),
            "simulated_density_kg_m3": m.density,
            "mass_scaling": f"density x {s.opts['density_scale']:g}: dt and all simulated times x "
            f"{math.sqrt(s.opts['density_scale']):.4g}",
            "loading": "drying from the top (SphMoistureEngine): each particle's volumetric eigenstrain "
            "from its water content"
            if s.opts["drying"]
            else (
                ("uniform " if s.kind == "bar" else "linear over height (SphShrinkageEngine mode 'linear'): ")
                + (
                    "volumetric eigenstrain"
                    if s.opts["shrinkage_form"] == "eigenstrain"
                    else "shrinkage stress E x volumetric strain increment (SphShrinkageEngine form 'stress')"
                )
            ),
            "shrinkage_top": s.shrinkage_top,
            "shrinkage_bottom": s.shrinkage_bottom,
            "z_bottom_m": s.z_bottom,
            "z_top_m": s.z_top,
            "crack_rule": _crack_rule(s.opts["crack_threshold"]),
            "sph_material": _material_settings(r),
            "threads": r.threads,
            "vtk_every": s.vtk_every,
            "p_wave_speed_m_s": m.p_wave_speed,
            "characteristic_length_m": m.characteristic_length,
            "first_crack_strain_theory": 3 * m.first_crack_strain,
        }
    )
    return params


def _sph_details(r: Run, fields: dict) -> dict:
    """The summary's ``sph`` entry: the stress engine's crack counters, the
    controller's first cracks and history, timings, the plugin's provenance."""
    O, _ = _yade()
    c, st = r.controller, r.stress
    return {
        "cracked_particles_any_damage": int(np.count_nonzero(np.asarray(fields["maxDamage"]) > 0)),
        "cracked_particles_rule": int(cracked(fields, r.setup.opts["crack_threshold"]).sum()),
        "active_cracks": int(st.nActiveCracks),
        "crack_initiations": int(st.nInitiations),
        "full_fracture_events": int(st.nFullFractures),
        "severed_pairs": int(st.nSevered),
        "solver_failures": int(st.nSolverFailures),
        "max_damage_now": float(st.maxDamage),
        "dissipated_energy_J": float(np.sum(fields["dissipated"])) if "dissipated" in fields else None,
        "bottom_layer": _bottom_layer(r, fields),
        "wall_shear": _wall_shear(),
        "first_crack_time_s": c.first_crack_time,
        "first_full_fracture_shrinkage": c.first_full,
        "dt_last_s": float(O.dt),
        "build_time_s": r.build_time_s,
        "history_columns": [
            "t_s",
            "shrinkage",
            "cracked",
            "active",
            "fully_fractured",
            "max_damage",
            "resident_mb",
        ]
        + (["mean_gwc_pct", "drying_time_h", "crack_depth_mm"] if r.setup.opts["drying"] else []),
        "history": c.history,
        "timings_s": r.timings,
        "plugin": r.plugin,
    }


def _bottom_layer(r: Run, fields: dict) -> dict:
    """The real particles next to the base: how many, and the fraction of them fully
    fractured along a crack whose normal is within 45 degrees of vertical (the soil
    parted from the base: an interface crack)."""
    z = np.asarray(fields["refPos"])[:, 2]
    bottom = z < z.min() + 0.5 * r.setup.sample.spacing
    n = np.asarray(fields["crackNormal"])[bottom]
    broken = np.asarray(fields["fullFractures"])[bottom] > 0
    parted = broken & (np.abs(n[:, 2]) > np.sqrt(0.5))
    count = int(bottom.sum())
    return {
        "particles": count,
        "fully_fractured_fraction": float(broken.mean()) if count else 0.0,
        "parted_fraction": float(parted.mean()) if count else 0.0,
    }


def _wall_shear() -> dict | None:
    """SphWallShearEngine's counts at the end (None without it): the particles next to the
    base, those detached from it (held by the slider), those slipping, the largest slip and
    the energy the slip dissipated."""
    O, _ = _yade()
    e = next((e for e in O.engines if type(e).__name__ == "SphWallShearEngine"), None)
    if e is None:
        return None
    return {
        "residual_shear": float(e.residualShear),
        "wall_particles": int(e.nWallParticles),
        "detached": int(e.nDetached),
        "sliding": int(e.nSliding),
        "max_slip_m": float(e.maxSlip),
        "dissipated_J": float(e.dissipation),
    }


def finish(r: Run, *, progress=say) -> dict:
    """Write the outputs of a finished run to its ``out`` folder: the final VTK frame,
    ``fields.npz`` (per real particle, reference positions and crack state),
    ``sph_crack_maps.png`` (top and side view), ``summary.json``. Returns the summary."""
    from hmsph import analysis, plots

    O, _ = _yade()
    t0 = time.time()
    s = r.setup
    out = s.out
    if not r.recorder.iters or r.recorder.iters[-1] != O.iter:
        r.recorder.write()
    f = crack_fields(r)
    np.savez_compressed(out / "fields.npz", **{k: v for k, v in f.items()})
    maps = crack_maps(s, f)
    measures = analysis.crack_measures(maps, lattice_angle=s.opts["lattice_angle"])
    r.timings["outputs"] = time.time() - t0
    summ = summary(r, measures, f)
    n_tc = measures.get("n_transverse_cracks")
    title = _title(s.kind, s.sample.dims, s.sample.spacing, summ["final_shrinkage"], measures)
    plots.save_crack_maps(
        maps, out / "sph_crack_maps.png", title=title, value_label="max damage (black: cracked)"
    )
    if s.opts["drying"]:
        sph = summ["sph"]
        plots.save_drying_curves(sph["history"], sph["history_columns"], out / "drying.png", title=title)
    run_summary.save(summ, out / "summary.json")
    r.summary = summ
    if progress is not None:
        m = measures
        sp = m.get("transverse_spacing_mean_m")
        progress(
            f"done: {summ['time_steps']} steps, first crack at shrinkage "
            f"{summ['first_crack_shrinkage']}, {summ['full_fractures']} particles fully fractured, "
            + (
                f"{n_tc} transverse cracks (mean spacing {sp*1e3:.1f} mm), "
                if n_tc and sp
                else f"{n_tc} transverse cracks, "
                if n_tc is not None
                else ""
            )
            + f"CIF {m['crack_intensity_factor']:.3f}, crack length {m['total_crack_length_m']*1e3:.0f} mm, "
            f"{m['n_clods']} clods; wall {summ['wall_time_s']:.1f} s; outputs in {out}"
        )
    return summ


def run(kind: str, opts: dict | None = None, *, background=False, progress=say):
    """The whole run: :func:`prepare`, :func:`build`, :func:`start` (and :func:`finish`).
    Returns the summary dict (blocking) or the :class:`Run` (background)."""
    setup = prepare(kind, opts)
    if progress is not None:
        progress(setup.describe())
    r = build(setup, progress=progress, background=background)
    if progress is not None:
        progress(
            f"built in {r.build_time_s:.1f} s, {r.threads} thread(s); VTK every "
            f"{setup.vtk_every} iterations to {setup.out}"
        )
    return start(r, background=background)


# --------------------------------------------------------------- command line


def argument_parser(kind: str, defaults: dict | None = None) -> argparse.ArgumentParser:
    """The command line of scripts/werribee.py (``kind="bar"``) or scripts/disc.py
    (``"disc"``); lengths in mm. ``defaults`` (SI, keys of :data:`DEFAULTS`) override
    the built-in defaults, e.g. from ``yade.params.table``."""
    d = dict(DEFAULTS[kind])
    d.update(defaults or {})
    mm = 1e3
    if kind == "bar":
        desc = (
            "A drying Werribee clay bar of Fracturing SPH particles (fixed base, free sides "
            "and top): writes a VTK time series, crack maps (PNG) and summary.json to --out."
        )
    else:
        desc = (
            "A drying disc (Rodriguez et al. 2007 material) of Fracturing SPH particles, fixed "
            "bottom, shrinkage linear over height: writes a VTK time series, crack maps (PNG) "
            "and summary.json to --out."
        )
    p = argparse.ArgumentParser(
        prog=_PROG[kind],
        description=desc,
        epilog="Loaded in an interactive yade session (no -x), the run goes "
        "on in the background and the 3D view shows the damage.",
    )
    a = p.add_argument
    a("--thickness", type=float, default=d["thickness"] * mm, help="thickness h [mm] (default %(default)g)")
    a(
        "--spacing",
        type=float,
        default=d["spacing"] * mm,
        help="particle spacing dx [mm] (default %(default)g)",
    )
    if kind == "bar":
        a("--length", type=float, default=d["length"] * mm, help="bar length L [mm] (default %(default)g)")
        a("--width", type=float, default=d["width"] * mm, help="bar width b [mm] (default %(default)g)")
        a(
            "--shrinkage",
            type=float,
            default=d["shrinkage"],
            help="final volumetric shrinkage, negative (default %(default)g)",
        )
        a(
            "--gwc",
            type=float,
            default=d["gwc"],
            help="gravimetric water content of the Werribee clay [%%] (default %(default)g)",
        )
    else:
        a(
            "--diameter",
            type=float,
            default=d["diameter"] * mm,
            help="disc diameter D [mm] (default %(default)g)",
        )
        a(
            "--top-shrinkage",
            type=float,
            default=d["top_shrinkage"],
            help="final volumetric shrinkage of the top layer, negative (default %(default)g)",
        )
        a(
            "--bottom-shrinkage",
            type=float,
            default=d["bottom_shrinkage"],
            help="final volumetric shrinkage of the bottom layer, negative (default %(default)g)",
        )
        a(
            "--gwc",
            type=float,
            default=d["gwc"],
            help="water content [%%] whose saturated-slurry density the disc takes (default %(default)g)",
        )
    a(
        "--duration",
        type=float,
        default=d["duration"],
        help="ramp time of the shrinkage [s] (default %(default)g)",
    )
    a(
        "--hold",
        type=float,
        default=d["hold"],
        help="time held at the final shrinkage [s] (default %(default)g)",
    )
    a(
        "--damping",
        type=float,
        default=d["damping"],
        help="local damping of NewtonIntegrator (default %(default)g)",
    )
    a(
        "--wall-shear",
        type=float,
        default=d["wall_shear"],
        help="shear strength the base keeps for the soil that broke away from it, over the soil's cohesion "
        "(SphWallShearEngine.residualShear; default %(default)g: none, the broken soil slides freely)",
    )
    a(
        "--density-scale",
        type=float,
        default=d["density_scale"],
        help="mass scaling: density x k, time step x sqrt(k) (default %(default)g)",
    )
    a("--courant", type=float, default=d["courant"], help="CFL number of the time step (default %(default)g)")
    a(
        "--threads",
        type=int,
        default=d["threads"],
        help="OpenMP threads (default: yade's -j if given, else 2); "
        "YADE is restarted with -jN if it has fewer",
    )
    a(
        "--vtk-every",
        type=int,
        default=d["vtk_every"],
        help="iterations between VTK frames, 0 for the final state only (default: about --vtk-frames frames)",
    )
    a(
        "--vtk-frames",
        type=int,
        default=d["vtk_frames"],
        help="VTK frames when --vtk-every is not given (default %(default)d)",
    )
    a(
        "--strength-scatter",
        type=float,
        default=d["strength_scatter"],
        help="coefficient of variation of the particles' tensile strength, cohesion and fracture energies, "
        "Weibull-distributed with mean 1 (0: none; default %(default)g)",
    )
    a(
        "--correlation-length",
        type=float,
        default=d["correlation_length"] * mm,
        help="correlation length of that scatter [mm] (0: each particle its own; default %(default)g)",
    )
    a("--seed", type=int, default=d["seed"], help="seed of the strength field (default %(default)d)")
    a(
        "--lattice-angle",
        type=float,
        default=d["lattice_angle"],
        help="angle of the particle lattice about the vertical [degrees], the outline unchanged "
        "(default %(default)g)",
    )
    a(
        "--shrinkage-form",
        choices=SHRINKAGE_FORMS,
        default=d["shrinkage_form"],
        help="how the shrinkage loads the particles: 'eigenstrain', the volumetric eigenstrain imposed; "
        "'stress', the paper's shrinkage stress E x the strain's increment, i.e. 3 (1 - 2 nu) x that "
        "eigenstrain (default %(default)s)",
    )
    a(
        "--crack-threshold",
        type=float,
        default=d["crack_threshold"],
        help="a particle is cracked in the maps if maxDamage > this or it fractured fully "
        "(default %(default)g)",
    )
    a(
        "--drying",
        action="store_true",
        default=d["drying"],
        help="shrinkage from drying: the top evaporates, the water diffuses, each particle shrinks with "
        "its water content (instead of the imposed ramp)",
    )
    a(
        "--drying-hours",
        type=float,
        default=d["drying_hours"],
        help="drying time of a --drying run [h], run in --duration of mechanical time (default %(default)g)",
    )
    a(
        "--evaporation-flux",
        type=float,
        default=d["evaporation_flux"],
        help="evaporation at the top of a --drying run [kg/(m^2 s)] "
        "(default %(default)g, 2 mm of water a day)",
    )
    a(
        "--diffusivity",
        type=float,
        default=d["diffusivity"],
        help="moisture diffusivity of a --drying run [m^2/s] (default %(default)g)",
    )
    a(
        "--crack-drying",
        type=float,
        default=d["crack_drying"],
        help="evaporation through crack faces over that through the top, in [0, 1] (default %(default)g)",
    )
    a(
        "--progress-period",
        type=float,
        default=d["progress_period"],
        help="wall seconds between progress lines (default %(default)g)",
    )
    a(
        "--out",
        default=d["out"],
        help="output folder (default out/werribee-h<h>-dx<dx> or out/disc-h<h>-dx<dx>)",
    )
    return p


def parse_options(kind: str, argv=None, defaults: dict | None = None) -> dict:
    """Parse the command line; returns the options in SI units (keys of
    :data:`DEFAULTS` [kind]). Values are checked by :func:`prepare`."""
    ns = argument_parser(kind, defaults).parse_args(argv)
    opts = {}
    for key in DEFAULTS[kind]:
        v = getattr(ns, key)
        opts[key] = v * 1e-3 if key in _LENGTHS else v
    return opts


def table_defaults(kind: str) -> dict:
    """Defaults from ``yade.params.table`` (yade-batch), in SI units.

    Under yade-batch (YADE_BATCH set) the table line is read with
    ``utils.readParamsFromTable``; its columns may be any option name with dashes as
    underscores (lengths in mm, as on the command line). Returns {} outside a batch."""
    return batch.table_defaults(DEFAULTS[kind], _LENGTHS, unknown_ok=True)


def _interactive() -> bool:
    """True when loaded by ``yade script.py`` without -x (an interactive session)."""
    try:
        import yade.runtime as rt
    except ImportError:
        return False
    opts = getattr(rt, "opts", None)
    return opts is not None and not getattr(opts, "exitAfter", True) and not os.environ.get("YADE_BATCH")


def main(kind: str, argv=None):
    """The command line of the scripts: options (yade-batch table, then argv), checks
    (a one-line error and exit status 2 on bad input), then the run: blocking under
    ``yade -x`` or yade-batch, in the background in an interactive session (3D view
    opened when a display is there). Returns the summary or the :class:`Run`."""
    prog = _PROG[kind]
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        opts = parse_options(kind, argv, defaults=table_defaults(kind))
        # the options checked; the strength field is drawn once YADE has its threads
        setup = prepare(kind, opts, draw_strength=False)
    except ValueError as e:
        msg = str(e)
        if any(msg.startswith(n) or f"{n}=" in msg for n in _LENGTHS) and " m" in msg:
            msg += " (the command line takes lengths in mm)"
        print(f"{prog}: error: {msg}", file=sys.stderr)
        sys.exit(2)
    # more threads than YADE has: restart it with -jN (2 by default, when yade got no -j)
    threads.ensure(threads.requested(opts["threads"], default=min(2, os.cpu_count() or 1)))
    setup = with_strength(setup)
    background = _interactive()
    print(setup.describe(), flush=True)
    note = setup.rate_note()
    if note:
        print(note, flush=True)
    r = build(setup, background=background)
    print(
        f"built in {r.build_time_s:.1f} s, {r.threads} thread(s); VTK every {setup.vtk_every} "
        f"iterations; outputs to {setup.out}",
        flush=True,
    )
    if background:
        _open_view()
        start(r, background=True)
        print(
            "running in the background: O.pause() to pause, O.run() to go on; the outputs "
            "are written when the run reaches its end time",
            flush=True,
        )
        return r
    try:
        return start(r, background=False)
    except RuntimeError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        sys.exit(1)


def _open_view():
    """Open YADE's 3D view if a display is available (particles coloured by damage)."""
    try:
        import yade.runtime as rt

        if not getattr(rt, "hasDisplay", False):
            return
        from yade import qt

        qt.View()
    except Exception as e:  # noqa: BLE001 - the run goes on without a view
        print(f"hmsph: no 3D view ({e})", file=sys.stderr)
