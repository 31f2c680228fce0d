"""The SPH particles in YADE against analytic values.

Each test states its tolerance; the reasons for each are in doc/validation.md."""
import math

import numpy as np
import pytest
from yade import O, wrapper as w

import hmsph.samples as smp
import hmsph.scene as hs
from sph_cases import bar_with_grips, block, elastic_material, force_balance, mirror_walls, real_states


def run_until(time, chunk=100):
    while O.time < time:
        O.run(chunk, True)


def velocity_gradient_errors(**material):
    """Largest relative error of the computed velocity gradient of a linear field v = G x on
    an 8^3 block, by how many faces of the block the particle touches (0 interior ... 3 corner)."""
    dx = 0.002
    G = np.array([[1.0, 0.3, -0.2], [0.1, -0.5, 0.4], [0.25, 0.2, 0.7]]) * 1e-3
    O.reset()
    ids = block(8, 8, 8, dx, elastic_material(**material))
    for b in O.bodies:
        b.state.vel = tuple(G @ np.array(b.state.pos))
    O.engines = hs.engines(damping=0.0)
    O.dt = 1e-9
    O.step()
    worst = {}
    for (i, j, k), bid in ids.items():
        faces = sum(c in (0, 7) for c in (i, j, k))
        if faces == 0 and not all(2 <= c <= 5 for c in (i, j, k)):
            faces = -1  # just below a face: not the kernel-complete interior
        L = np.array([[O.bodies[bid].state.velGrad[r, c] for c in range(3)] for r in range(3)])
        worst[faces] = max(worst.get(faces, 0.0), np.abs(L - G).max() / np.abs(G).max())
    return worst


def test_velocity_gradient_of_a_linear_field_is_exact_with_correction(measured):
    # With the Bonet-Lok correction: exact in the interior, on faces and edges. At the 8
    # corners the moment matrix has a singular value below correctionFloor (0.25), whose
    # inverse is capped; with a lower floor the corners are exact too.
    err = velocity_gradient_errors()
    measured("relative error, corrected, interior/faces/edges", max(err[0], err[-1], err[1], err[2]))
    measured("relative error, corrected, corners", err[3])
    assert max(err[0], err[-1], err[1], err[2]) < 1e-10, err
    assert err[3] < 0.2, err
    err = velocity_gradient_errors(correctionFloor=0.05)
    assert max(err.values()) < 1e-10, err
    # without correction the lattice's kernel sums are exact to 1 % in the interior only
    err = velocity_gradient_errors(kernelCorrection=False)
    measured("relative error, uncorrected, interior", err[0])
    measured("relative error, uncorrected, faces", err[1])
    assert err[0] < 0.01, err
    assert err[1] > 0.05, err  # (and a free face is visibly off: the correction matters)


def test_pair_forces_are_equal_and_opposite_every_step(measured):
    dx = 0.002
    mat = hs.material()  # Werribee clay: cracking, artificial stress and viscosity all on
    block(8, 6, 4, dx, mat, boundary=lambda i, j, k: k == 0)
    assert (
        mirror_walls(dx, ((0, 0, dx), (0, 0, 1))) == 8 * 6
    )  # a rigid base: its image stresses and velocities too
    O.engines = hs.engines(damping=0.3, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.05, duration=0.01))
    O.run(5, True)
    worst = 0.0
    for step in range(30):
        O.step()
        total, magnitude = force_balance()
        worst = max(worst, total / magnitude)
        measured("largest |sum F| / sum |F|", worst)
        assert magnitude > 0
        assert total <= 1e-12 * magnitude, (step, total, magnitude)


def test_elastic_bar_stress_matches_young_times_strain(measured):
    dx, n, E = 0.002, 30, 1e6
    mat = elastic_material(young=E, poisson=0.3, artificialStressEpsilon=0.0, viscosityAlpha=0.5)
    ids, left, right = bar_with_grips(n, 4, dx, mat)
    strain, ramp = 1e-3, 0.05
    speed = strain * n * dx / ramp
    O.engines = hs.engines(damping=0.8, extra=[w.PyRunner(iterPeriod=1, command="pullRight()")])
    import builtins

    builtins.pullRight = lambda: [
        setattr(O.bodies[i].state, "vel", (speed if O.time < ramp else 0.0, 0, 0)) for i in right
    ]
    run_until(2 * ramp, 200)
    x, u, sxx, syy = [], [], [], []
    for s in real_states():
        if 0.3 * n * dx < s.refPos[0] < 0.7 * n * dx:
            x.append(s.refPos[0])
            u.append(s.pos[0] - s.refPos[0])
            sxx.append(s.stress[0, 0])
            syy.append(s.stress[1, 1])
    local_strain = np.polyfit(x, u, 1)[0]
    measured("sigma_xx / (E eps)", np.mean(sxx) / (E * local_strain))
    measured("sigma_yy / (E eps)", np.mean(syy) / (E * local_strain))
    assert local_strain == pytest.approx(strain, rel=0.1)  # the grips pulled the bar
    # uniaxial stress: sigma_xx = E eps within 3 %, lateral stress negligible
    assert np.mean(sxx) == pytest.approx(E * local_strain, rel=0.03)
    assert abs(np.mean(syy)) < 0.01 * E * local_strain


def test_longitudinal_wave_travels_at_the_bar_speed(measured):
    dx, n, E, rho = 0.002, 80, 1e6, 1500.0
    mat = elastic_material(young=E, poisson=0.3, density=rho, artificialStressEpsilon=0.0, viscosityAlpha=0.1)
    ids, left, right = bar_with_grips(n, 4, dx, mat, grip=3)
    v0, rise = 1e-4, 3e-3
    import builtins

    builtins.pushLeft = lambda: [
        setattr(
            O.bodies[i].state, "vel", (v0 * 0.5 * (1 - math.cos(math.pi * min(O.time / rise, 1.0))), 0, 0)
        )
        for i in left
    ]
    O.engines = hs.engines(damping=0.0, courant=0.2, extra=[w.PyRunner(iterPeriod=1, command="pushLeft()")])
    stations = {0.04: None, 0.10: None}
    columns = {x: [b for (i, j, k), b in ids.items() if i - 3 == round(x / dx - 0.5)] for x in stations}
    while O.time < 0.012 and None in stations.values():
        O.step()
        for x in stations:
            if stations[x] is None and np.mean([O.bodies[b].state.vel[0] for b in columns[x]]) >= v0 / 2:
                stations[x] = O.time
    assert None not in stations.values()
    speed = (0.10 - 0.04) / (stations[0.10] - stations[0.04])
    measured("wave speed / sqrt(E/rho)", speed / math.sqrt(E / rho))
    # long waves in a bar with free sides travel at sqrt(E / rho), within 5 %
    assert speed == pytest.approx(math.sqrt(E / rho), rel=0.05)


def interior_layer(layer, dx, centre, half):
    """The real particles of one layer within `half` of the centre in x and y."""
    return [
        s
        for s in real_states()
        if abs(s.refPos[0] - centre) < half
        and abs(s.refPos[1] - centre) < half
        and abs(s.refPos[2] - (layer + 0.5) * dx) < 1e-9
    ]


def test_restrained_layer_on_the_rigid_base_reaches_the_restrained_state_and_cracks_at_its_strength(measured):
    # A wide layer (96 x 96 x 4 mm, two particle layers) of Werribee clay on the sample base
    # (add_sample: a rigid, rough wall whose virtual particles mirror the layer's bottom
    # particles). Far from its free edges it cannot shrink in its plane, so every layer, the
    # bottom one included, carries sigma_xx = sigma_yy = -E eps_v / (3 (1 - nu)) and
    # sigma_zz = 0; it first cracks where that reaches sigma_t, at eps_v = -3 sigma_t (1 - nu)
    # / E, with vertical crack planes. (Virtual particles that integrated their own SPH strain
    # put 1.12 and 0.84 of the restrained stress in the two layers, and sigma_zz = 0.44 of it in
    # the bottom one.)
    dx = 0.002
    mat = hs.material()  # Werribee clay at 80 %
    hs.add_sample(smp.werribee_bar(length=0.096, width=0.096, thickness=0.004, spacing=dx), mat)
    predicted = -3 * mat.tensileStrength * (1 - mat.poisson) / mat.young
    shrink = w.SphShrinkageEngine(finalShrinkage=2 * predicted, duration=0.3)
    O.engines = hs.engines(damping=0.7, shrinkage=shrink)
    # the elastic restrained state, at 0.8 of the cracking strain
    run_until(0.8 * 0.3 / 2, 50)
    eps_v = shrink.progress * shrink.finalShrinkage
    target = -mat.young * eps_v / (3 * (1 - mat.poisson))
    for layer in (0, 1):
        sel = interior_layer(layer, dx, 0.048, 0.008)
        assert len(sel) == 64 and not any(s.crackActive for s in sel)
        sxx = np.mean([s.stress[0, 0] for s in sel]) / target
        syy = np.mean([s.stress[1, 1] for s in sel]) / target
        szz = np.mean([s.stress[2, 2] for s in sel]) / target
        measured(f"layer {layer}: sigma_xx / restrained", sxx)
        measured(f"layer {layer}: sigma_zz / restrained", szz)
        assert sxx == pytest.approx(1.0, abs=0.03) and syy == pytest.approx(1.0, abs=0.03)
        assert abs(szz) < 0.03
    # then the first crack of the interior (more than 16 mm from the free edges)
    interior = interior_layer(0, dx, 0.048, 0.032) + interior_layer(1, dx, 0.048, 0.032)
    first = None
    while O.time < 0.3 and first is None:
        O.run(10, True)
        if any(s.crackActive for s in interior):
            first = shrink.progress * shrink.finalShrinkage
    assert first is not None
    measured("first interior crack shrinkage / 3 sigma_t (1 - nu) / E", first / predicted)
    assert first == pytest.approx(predicted, rel=0.05)
    for s in interior:
        if s.crackActive:
            assert abs(s.crackNormal[2]) < 0.2  # biaxial in-plane tension: a vertical crack plane
