"""Fracture of SPH particles in YADE: a notched bar pulled apart.

The bar cracks at the notch, perpendicular to the load, and the energy its cracks
dissipate per unit crack area is G_I within 15 %, at two particle spacings: the
size-dependent law (the particle's effective size H in the crack law) makes the
fracture energy independent of the discretisation."""
import numpy as np
import pytest
from yade import O

import hmsph.scene as hs
from sph_cases import mirror_walls, real_states, stress_engine, total_dissipation

# A material whose characteristic length E G_I / sigma_t^2 (0.5 m) is far longer than
# the bar, so that the bar breaks stably (no snap-back) under a slow pull.
E, STRENGTH, G_I = 1e6, 100.0, 0.005
L, B, H, NOTCH = 0.048, 0.012, 0.012, 0.006  # bar, width, height, notch depth [m]


def notched_bar(dx):
    mat = hs.material(
        young=E,
        poisson=0.2,
        density=1500,
        tensileStrength=STRENGTH,
        cohesion=STRENGTH,
        fractureEnergyI=G_I,
        fractureEnergyII=G_I,
    )
    # 8 mm next to each grip is ten times stronger: the bar must break at the notch, not at a grip
    strong = hs.material(
        young=E,
        poisson=0.2,
        density=1500,
        tensileStrength=10 * STRENGTH,
        cohesion=10 * STRENGTH,
        fractureEnergyI=G_I,
        fractureEnergyII=G_I,
    )
    nx, ny, nz, grip = round(L / dx), round(B / dx), round(H / dx), 3
    zone = round(0.008 / dx)
    left, right = [], []
    for i in range(-grip, nx + grip):
        for j in range(ny):
            for k in range(nz):
                m = strong if i < zone or i >= nx - zone else mat
                b = O.bodies.append(
                    hs.particle(
                        ((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx), dx, m, boundary=i < 0 or i >= nx
                    )
                )
                (left if i < 0 else right if i >= nx else []).append(b)
    mirror_walls(dx, ((0, 0, 0), (1, 0, 0)), ((nx * dx, 0, 0), (-1, 0, 0)))  # rigid grips
    # The notch: a pre-existing crack, i.e. the pairs crossing the mid-plane x = L/2 above
    # H - NOTCH are cut from the start (the mid-plane lies between two particle columns).
    xc = L / 2
    pos = {b.id: np.array(b.state.pos) for b in O.bodies}
    reach = 2 * mat.smoothingRatio * dx
    for i, pi in pos.items():
        if pi[0] > xc:
            continue
        cut = []
        for j, pj in pos.items():
            if pj[0] < xc or np.linalg.norm(pi - pj) >= reach:
                continue
            z = pi[2] + (xc - pi[0]) / (pj[0] - pi[0]) * (pj[2] - pi[2])
            if z > H - NOTCH:
                cut.append(j)
        O.bodies[i].state.severed = sorted(cut)
    # grips pulled apart at a constant speed (a fixed body keeps the velocity it is given)
    speed = 2e-4
    for b in left:
        O.bodies[b].state.vel = (-speed, 0, 0)
    for b in right:
        O.bodies[b].state.vel = (speed, 0, 0)
    O.engines = hs.engines(damping=0.5)
    return (ny * nz) - ny * round(NOTCH / dx)  # particles in a cross-section of the ligament


@pytest.mark.parametrize("dx", [0.002, 0.0015])
def test_notched_bar_cracks_at_the_notch_and_dissipates_G_I(dx, measured):
    ligament = notched_bar(dx)
    area = B * (H - NOTCH)
    engine = stress_engine()
    history = []
    while O.time < 0.6:
        O.run(200, True)
        history.append((O.time, total_dissipation()))
        # separated: the ligament has broken through, and no more energy goes into cracks
        if (
            engine.nFullyFractured >= ligament
            and len(history) > 5
            and history[-1][1] <= 1.002 * history[-6][1]
        ):
            break
    assert engine.nFullyFractured >= ligament, "the bar did not break"
    energy = history[-1][1] / area
    measured("dissipated energy per crack area / G_I", energy / G_I)
    assert energy == pytest.approx(G_I, rel=0.15), (energy / G_I, dx)
    # it broke at the notch, perpendicular to the pull
    broken = [s for s in real_states() if s.fullFractures > 0]
    assert all(abs(s.refPos[0] - L / 2) < 1.5 * dx for s in broken)
    assert all(abs(s.lastFractureNormal[0]) > 0.9 for s in broken)
    # and most of the energy (80 %) went into the two columns on either side of the notch
    near = sum(s.dissipation * s.crackArea for s in real_states() if abs(s.refPos[0] - L / 2) < 1.1 * dx)
    assert near >= 0.8 * history[-1][1]


def test_a_breaking_bar_stays_quiet(measured, tmp_path):
    """A short Werribee bar (30 x 30 x 8 mm at dx = 2 mm) shrunk by -5 % over 0.3 s with
    the runs' defaults breaks into pieces: hundreds of particles fracture fully, their
    pairs are cut, crack faces appear. Nothing may fly off. With the second-order
    gradient correction at crack faces (the particle or a neighbour damaged) a piece
    reached 16 m/s in this bar (91 m/s, and a stopped run, in the default 250 mm bar);
    with it left to undamaged neighbourhoods the fastest particle stays below 0.02 m/s,
    about the speed of the shrinkage itself."""
    import hmsph.runs as runs

    setup = runs.prepare(
        "bar", dict(length=0.03, vtk_frames=0, threads=1, progress_period=1e3, out=str(tmp_path))
    )
    runs.build(setup, progress=lambda *a: None)
    vmax = 0.0
    while O.iter < setup.steps_estimate:
        O.run(25, True)
        vmax = max(vmax, max(b.state.vel.norm() for b in O.bodies))
    fractured = sum(1 for s in real_states() if s.fullFractures > 0)
    measured("short bar: fastest particle over the run [m/s]", vmax)
    measured("short bar: particles fully fractured", fractured)
    assert fractured > 100
    assert vmax < 0.05
