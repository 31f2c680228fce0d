"""Direct tension of a bonded block: the check of the strength calibration."""

from __future__ import annotations

import math

import numpy as np

from hmsph.framework import checks

from .calibration import Calibration, calibrate
from .defaults import DEFAULTS
from .scene import _yade, build_block, run_with


class _TensionProbe:
    """PyRunner callback of :func:`tension_test`: stress on the moving end layer
    against the block's strain (end displacement / length)."""

    def __init__(self, ids, area, velocity, length):
        from yade import O

        self.O, self.ids, self.area = O, [int(i) for i in ids], area
        self.velocity, self.length, self.t0 = velocity, length, O.time
        self.peak = 0.0
        self.peak_strain = 0.0
        self.curve = []

    def __call__(self):
        O = self.O
        strain = self.velocity * (O.time - self.t0) / self.length
        sig = -sum(O.forces.f(i)[0] for i in self.ids) / self.area  # the block pulls back
        if sig > self.peak:
            self.peak, self.peak_strain = sig, strain
        self.curve.append((strain, sig))


def tension_test(
    calib: Calibration | None = None,
    *,
    cells=(16, 4, 4),
    scatter: float = 0.0,
    seed: int = 1,
    damping: float = DEFAULTS["damping"],
    load_time_factor: float = 100.0,
) -> dict:
    """Direct tension of a bonded block: the check of the strength calibration.

    A free block of ``cells`` = (nx, ny, nz) spheres; the spheres of the first
    x-layer are held fixed, those of the last layer move along +x at a constant
    velocity chosen so that the calibrated break strain is reached after
    ``load_time_factor`` transits of a p-wave along the block (quasi-static). The
    stress is the x-force on the moving layer over ny nz dx^2. Runs on the current
    (empty) scene, which it leaves built (call O.reset() after).

    Returns a dict: peak_stress_pa, tensile_strength_pa, ratio (peak / sigma_t),
    peak_strain, expected_strain (sigma_t / E_lat), modulus_pa (secant at half the
    peak), lattice_modulus_pa, broken_bonds, time_steps, cells, scatter.
    """
    O, _, _ = _yade()
    calib = calibrate() if calib is None else calib
    if not isinstance(calib, Calibration):
        raise ValueError(f"calib must be a Calibration, got {type(calib).__name__}")
    ltf = checks.positive("load_time_factor", load_time_factor)
    scene = build_block(cells, calib, scatter=scatter, seed=seed, damping=damping)
    nx, ny, nz = scene.layout.grid
    if nx < 3:
        raise ValueError(f"cells must have nx >= 3 for a tension test, got {cells!r}")
    dx = calib.spacing
    x = scene.ref_positions[:, 0]
    length = float(x.max() - x.min())
    t_break = ltf * (length / calib.p_wave_speed)  # load_time_factor p-wave transits
    v = calib.break_strain * length / t_break
    _grip(scene.ids[x < x.min() + 0.5 * dx], 0.0)
    right = scene.ids[x > x.max() - 0.5 * dx]
    _grip(right, v)
    probe = _TensionProbe(right, ny * nz * dx * dx, v, length)
    it0 = O.iter
    run_with("demProbe", probe, int(math.ceil(2.0 * t_break / O.dt)))
    sig_t = calib.tensile_strength
    return {
        "peak_stress_pa": float(probe.peak),
        "tensile_strength_pa": float(sig_t),
        "ratio": float(probe.peak / sig_t),
        "peak_strain": float(probe.peak_strain),
        "expected_strain": float(calib.break_strain),
        "modulus_pa": _secant_modulus(probe),
        "lattice_modulus_pa": float(calib.lattice_modulus),
        "broken_bonds": scene.broken_bonds(),
        "time_steps": int(O.iter - it0),
        "cells": [int(nx), int(ny), int(nz)],
        "scatter": float(scatter),
    }


def _grip(ids, velocity: float) -> None:
    """Hold the spheres ``ids`` (all degrees of freedom blocked), moving along +x at
    ``velocity`` [m/s] (0: fixed)."""
    O, _, _ = _yade()
    for i in ids:
        b = O.bodies[int(i)]
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = (velocity, 0, 0)


def _secant_modulus(probe) -> float | None:
    """The secant modulus [Pa] at half the peak stress, before the peak (None without
    a curve)."""
    curve = np.asarray(probe.curve) if probe.curve else np.zeros((0, 2))
    if not len(curve):
        return None
    half = curve[curve[:, 1] <= 0.5 * probe.peak]
    pre = half[half[:, 0] <= probe.peak_strain]
    if len(pre) and pre[-1, 0] > 0:
        return float(pre[-1, 1] / pre[-1, 0])
    return None
