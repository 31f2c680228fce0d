"""The oscillating cantilever (after Gray, Monaghan & Swift 2001), as a 3D beam clamped
by three columns of virtual particles: the undamped SPH solid's stability, its first
bending period against beam theory, and its energy over many periods."""
import math

import numpy as np
from yade import O

import hmsph.scene as hs

K1L = 1.875104068711961  # first root of cos(kL) cosh(kL) = -1 (clamped-free beam)


def mode_shape(x, length):
    """First bending mode of a clamped-free Euler-Bernoulli beam, 0 at the clamp."""
    k = K1L / length
    a = (math.cos(K1L) + math.cosh(K1L)) / (math.sin(K1L) + math.sinh(K1L))
    return (np.cos(k * x) - np.cosh(k * x)) - a * (np.sin(k * x) - np.sinh(k * x))


def euler_bernoulli_period(length, thickness, young, density):
    """First period of the clamped-free beam, E I / (rho A) = E h^2 / (12 rho) [s]."""
    return 2 * math.pi * length**2 / (K1L**2 * math.sqrt(young * thickness**2 / (12 * density)))


def build(
    dx, length=0.2, thickness=0.02, width=0.02, young=2e6, poisson=0.3, density=1000.0, tip_speed=0.05, **mat
):
    """The beam along x from the clamp plane x = 0, its cross-section centred on the x axis,
    3 columns of virtual particles at x < 0 mirroring the first three real columns, and
    the first mode's velocity profile, tip_speed [m/s] at the tip, along z. Returns
    (real ids, tip ids, material)."""
    m = hs.material(young=young, poisson=poisson, density=density, tensileStrength=1e12, cohesion=1e12, **mat)
    nx, ny, nz = (round(a / dx) for a in (length, width, thickness))
    real, clamp, tip = [], [], []
    shape_tip = mode_shape(length, length)
    for i in range(-3, nx):
        for j in range(ny):
            for k in range(nz):
                p = ((i + 0.5) * dx, (j + 0.5) * dx - width / 2, (k + 0.5) * dx - thickness / 2)
                b = O.bodies.append(hs.particle(p, dx, m, boundary=i < 0))
                if i < 0:
                    clamp.append(b)
                    continue
                O.bodies[b].state.vel = (0, 0, tip_speed * mode_shape(p[0], length) / shape_tip)
                real.append(b)
                if i == nx - 1:
                    tip.append(b)
    assert hs.mirror_across(clamp, real, (0, 0, 0), (1, 0, 0), dx) == len(clamp)
    return real, tip, m


def energies(real, young, poisson):
    """(kinetic, strain) energy of the real particles [J], the strain energy from the
    stresses: 1/2 sigma : C^-1 : sigma V."""
    kinetic = strain = 0.0
    for b in real:
        s = O.bodies[b].state
        v = np.array(s.vel)
        kinetic += 0.5 * s.mass * v.dot(v)
        sig = np.array([[s.stress[i, j] for j in range(3)] for i in range(3)])
        eps = ((1 + poisson) * sig - poisson * np.trace(sig) * np.eye(3)) / young
        strain += 0.5 * np.sum(sig * eps) * s.mass / s.rho
    return kinetic, strain


def oscillate(real, tip, m, periods, period_estimate, samples_per_period=80):
    """Runs `periods` periods undamped (NewtonIntegrator damping 0, SphTimeStepper's CFL
    step, the material's artificial viscosity and stress). Returns the record: columns
    time, mean tip deflection, kinetic and strain energy."""
    O.engines = hs.engines(damping=0.0)
    O.dt = 1e-7
    O.step()
    record = []
    t_end = periods * period_estimate
    every = period_estimate / samples_per_period
    while O.time < t_end:
        target = O.time + every
        while O.time < target:
            O.run(20, True)
        z = np.mean([O.bodies[b].state.pos[2] - O.bodies[b].state.refPos[2] for b in tip])
        record.append((O.time, z) + energies(real, m.young, m.poisson))
    return np.array(record)


def half_periods_and_peaks(record):
    """The half periods: times between successive zero crossings of the tip deflection,
    the start (t = 0, z = 0, moving up) counted as one; and (time, energy) at every
    extremum of the deflection (the same phase every half period)."""
    t, z, energy = record[:, 0], record[:, 1], record[:, 2] + record[:, 3]
    crossings = [0.0] + [
        t[k] - z[k] * (t[k + 1] - t[k]) / (z[k + 1] - z[k])
        for k in range(len(z) - 1)
        if (z[k] < 0) != (z[k + 1] < 0)
    ]
    peaks = [k for k in range(1, len(z) - 1) if abs(z[k]) >= abs(z[k - 1]) and abs(z[k]) > abs(z[k + 1])]
    return np.diff(crossings), [(t[k], energy[k]) for k in peaks]
