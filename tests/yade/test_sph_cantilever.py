"""The undamped SPH solid: the oscillating cantilever (after Gray, Monaghan & Swift 2001)
as a 3D beam 200 x 20 x 20 mm clamped by three columns of virtual particles, E 2 MPa,
nu 0.3, rho 1000 kg/m^3, started in its first bending mode at 0.05 m/s at the tip, with
the material's defaults (artificial viscosity and stress as in the desiccation runs) and
no NewtonIntegrator damping.

The forces use the stress of the current positions (a stress one step old made the
leapfrog scheme unstable: the tip reached 737 m/s within 500 steps); the clamp is a
rigid, rough wall of image particles; the particles of the cut supports use the
second-order gradient correction (the Bonet-Lok one alone left the beam 20 % too long
in period at 5 particles across, 10 % at 8)."""
import pytest
from yade import O

from cantilever import build, euler_bernoulli_period, half_periods_and_peaks, oscillate


def test_cantilever_is_stable_and_keeps_its_energy_over_ten_periods(measured):
    dx = 0.004  # 5 particles across the thickness
    real, tip, m = build(dx)
    t_eb = euler_bernoulli_period(0.2, 0.02, m.young, m.density)
    record = oscillate(real, tip, m, periods=10, period_estimate=1.05 * t_eb)
    halves, peaks = half_periods_and_peaks(record)
    assert len(halves) >= 19
    periods = 2 * halves
    # tip extrema: the same phase every half period; their energy drifts by
    energy = [e for _, e in peaks]
    drift = (energy[-1] - energy[0]) / energy[0]
    measured("5 across: energy drift at the tip extrema over 10 periods", drift)
    measured("5 across: first period / Euler-Bernoulli", periods[0] / t_eb)
    assert abs(drift) <= 0.05
    assert max(abs(e - energy[0]) / energy[0] for e in energy) <= 0.05
    # the period holds, and at 5 particles across it is within 7 % of beam theory
    assert max(periods) / min(periods) < 1.02
    assert periods.mean() / t_eb == pytest.approx(1.0, abs=0.07)
    assert max(abs(O.bodies[b].state.vel.norm()) for b in real) < 1.0  # nothing flew off


def test_cantilever_period_within_five_percent_at_eight_particles_across(measured):
    dx = 0.0025  # 8 particles across the thickness
    real, tip, m = build(dx)
    t_eb = euler_bernoulli_period(0.2, 0.02, m.young, m.density)
    record = oscillate(real, tip, m, periods=1.15, period_estimate=1.04 * t_eb)
    halves, _ = half_periods_and_peaks(record)
    assert len(halves) == 2
    period = halves.sum()
    measured("8 across: first period / Euler-Bernoulli", period / t_eb)
    assert period / t_eb == pytest.approx(1.0, abs=0.05)
