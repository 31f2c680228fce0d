"""Drying: SphMoistureEngine's water balance, evaporation, crack faces, coupling to the
shrinkage, restart, and its errors."""
import math

import numpy as np
import pytest
from yade import O, wrapper as w

import hmsph.samples as smp
import hmsph.scene as hs


def _bar(length=0.02, width=0.008, thickness=0.008, dx=0.002, water=None, drying="top", **mat):
    m = hs.material(**mat)
    ids = hs.add_sample(
        smp.werribee_bar(length=length, width=width, thickness=thickness, spacing=dx),
        m,
        water_content=water,
        drying_surface=drying,
    )
    return m, ids


def _run(engine, steps, dt=1e-5):
    O.engines = hs.engines(damping=0.6, moisture=engine)
    O.engines = [e for e in O.engines if not isinstance(e, w.SphTimeStepper)]
    O.dt = dt
    O.run(steps, True)


def _real():
    return [b.state for b in O.bodies if isinstance(b.shape, w.SphParticle) and not b.state.isBoundary]


def _water(mat, dx):
    return sum(s.waterContent for s in _real()) * mat.dryDensity * dx**3


def test_a_sealed_bar_on_its_base_conserves_water_to_round_off():
    rng = np.random.default_rng(3)
    m, ids = _bar(drying=None)
    n = len(_real())
    water = rng.uniform(0.4, 0.8, n)
    for s, x in zip(_real(), water):
        s.waterContent = float(x)
    m.diffusivityLaw = "exponential"
    m.diffusivityExponent = 6.0
    before = _water(m, 0.002)
    engine = w.SphMoistureEngine(surfaceLaw="sealed", shrinkage=False, timeScale=1e7)
    _run(engine, 20)  # 2000 s of drying time
    after = np.array([s.waterContent for s in _real()])
    assert engine.dryingTime == pytest.approx(2000.0, rel=1e-12)
    assert engine.water == pytest.approx(_water(m, 0.002), rel=1e-14)
    assert engine.water / before == pytest.approx(1.0, abs=1e-13)  # water conserved
    assert engine.evaporated == 0.0
    assert after.std() < 0.5 * water.std()  # and it diffused
    assert after.min() >= water.min() and after.max() <= water.max()  # no new extremum
    # the base's images show their mirror's water content
    for b in O.bodies:
        if b.state.isBoundary and b.state.mirror >= 0:
            assert b.state.waterContent == O.bodies[b.state.mirror].state.waterContent


def test_a_constant_flux_removes_flux_times_area_from_the_top():
    dx, length, width = 0.002, 0.02, 0.008
    m, ids = _bar(length=length, width=width, dx=dx)
    top = [s for s in _real() if s.dryingArea > 0]
    assert len(top) == (length / dx) * (width / dx)
    assert sum(s.dryingArea for s in top) == pytest.approx(length * width, rel=1e-12)
    before = _water(m, dx)
    flux = 2.3e-5
    engine = w.SphMoistureEngine(surfaceLaw="flux", evaporationFlux=flux, shrinkage=False, timeScale=1e7)
    _run(engine, 40)  # 4000 s
    removed = before - _water(m, dx)
    assert engine.surfaceArea == pytest.approx(length * width, rel=1e-12)
    assert removed == pytest.approx(flux * length * width * 4000.0, rel=5e-3)
    assert engine.evaporated == pytest.approx(removed, rel=1e-9)
    # it dries from the top: the water content grows downwards, layer by layer
    z = np.array([s.refPos[2] for s in _real()])
    wc = np.array([s.waterContent for s in _real()])
    layers = [wc[np.isclose(z, zk)].mean() for zk in np.unique(z)]
    assert all(a > b for a, b in zip(layers, layers[1:]))
    assert layers[0] < 0.8 and layers[-1] < layers[0] - 1e-4


def test_the_flux_stops_at_the_residual_water_content():
    m, ids = _bar(water=0.06, residualWaterContent=0.05)
    engine = w.SphMoistureEngine(surfaceLaw="flux", evaporationFlux=1e-3, shrinkage=False, timeScale=1e7)
    _run(engine, 50)
    wc = np.array([s.waterContent for s in _real()])
    assert wc.min() >= 0.05 - 1e-15
    assert wc[[s.dryingArea > 0 for s in _real()]].max() < 0.0501  # the top reached it
    assert engine.evaporated == pytest.approx(
        (0.06 - engine.meanWaterContent) * m.dryDensity * 0.002**3 * len(wc), rel=1e-9
    )


def test_an_exchange_law_relaxes_the_top_towards_the_air():
    m, ids = _bar()
    k = 1e-7
    engine = w.SphMoistureEngine(
        surfaceLaw="exchange", transferCoefficient=k, airWaterContent=0.1, shrinkage=False, timeScale=1e5
    )
    _run(engine, 1)  # one step of 1 s: the initial rate, k rho_d (w - w_air) A
    A = 0.02 * 0.008
    assert engine.evaporated == pytest.approx(k * m.dryDensity * (0.8 - 0.1) * A * 1.0, rel=1e-6)


def _cut_across(x_cut, z_min=-1.0):
    """Severs, in both particles' lists, every pair of particles (real, or a real and a
    virtual one, as a fracture does) that crosses the plane x = x_cut with both above z_min."""
    every = [b for b in O.bodies if isinstance(b.shape, w.SphParticle)]
    cut = 0
    for a in every:
        for b in every:
            pa, pb = a.state.refPos, b.state.refPos
            if a.state.isBoundary and b.state.isBoundary:
                continue
            near = (pa - pb).norm() < 2.6 * a.shape.spacing * 1.0001  # within the support 2h
            if pa[0] < x_cut < pb[0] and min(pa[2], pb[2]) > z_min and near:
                a.state.severed = sorted(list(a.state.severed) + [b.id])
                b.state.severed = sorted(list(b.state.severed) + [a.id])
                cut += 1
    return cut


def test_a_cut_across_the_bar_exposes_the_area_of_its_two_faces():
    """A cut through a section of 4 x 4 particles exposes its area within 4 %, one of 8 x 8
    within 1.5 % (the estimate is off over a kernel's width along the section's edges)."""
    errors = []
    for width, tol in ((0.008, 0.04), (0.016, 0.015)):
        O.reset()
        _bar(width=width, thickness=width, dx=0.002, drying=None)
        assert _cut_across(0.01) > 0
        engine = w.SphMoistureEngine(surfaceLaw="sealed", shrinkage=False)
        _run(engine, 1)
        left = sum(s.crackFaceArea for s in _real() if s.refPos[0] < 0.01)
        right = sum(s.crackFaceArea for s in _real() if s.refPos[0] > 0.01)
        assert left == pytest.approx(width * width, rel=tol)
        assert right == pytest.approx(left, rel=1e-9)
        assert engine.crackArea == pytest.approx(left + right, rel=1e-12)
        errors.append(abs(left / width**2 - 1))
    assert errors[1] < 0.6 * errors[0]


def test_a_bar_with_a_slot_dries_faster_by_its_exposed_area():
    """A slot half the thickness deep across the bar: the evaporation rate grows by the
    slot's two faces over the top's area (within 10 %)."""
    dx, length, width, thickness = 0.002, 0.02, 0.008, 0.008
    rates = []
    for slot in (False, True):
        O.reset()
        m, ids = _bar(length=length, width=width, thickness=thickness, dx=dx)
        if slot:
            _cut_across(0.01, z_min=thickness / 2)
        engine = w.SphMoistureEngine(
            surfaceLaw="flux", evaporationFlux=2.3e-5, shrinkage=False, timeScale=1e6
        )
        _run(engine, 10)
        rates.append(engine.evaporated / engine.dryingTime)
    top, slot_faces = length * width, 2 * width * thickness / 2
    assert rates[1] / rates[0] == pytest.approx((top + slot_faces) / top, rel=0.10)
    assert rates[1] / rates[0] > 1.3


def test_the_water_content_sets_the_shrinkage_through_the_material_law():
    m, ids = _bar(shrinkageLimit=0.3)
    assert m.shrinkageCoefficient == pytest.approx(m.dryDensity / 1000, rel=1e-12)
    rng = np.random.default_rng(5)
    for s in _real():
        s.waterContent = float(rng.uniform(0.2, 0.8))
    engine = w.SphMoistureEngine(surfaceLaw="sealed", timeScale=1e-6)  # next to no diffusion
    _run(engine, 1)
    for s in _real():
        expected = m.shrinkageCoefficient * (max(s.waterContent, 0.3) - 0.8)
        assert s.shrinkageTarget == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_a_material_from_a_water_content_gets_its_dry_density():
    import hmsph.materials as mats

    m = hs.material(mats.werribee_clay(60))
    assert m.referenceWaterContent == pytest.approx(0.6)
    assert m.dryDensity == pytest.approx(m.density / 1.6, rel=1e-12)
    default = hs.material()
    assert default.dryDensity == pytest.approx(default.density / 1.8, rel=1e-12)  # the slurry at 80 %
    assert default.dryDensity == pytest.approx(854.4, abs=0.1)


def test_a_restart_continues_the_drying_bit_for_bit(tmp_scene_file):
    m, ids = _bar()
    engine = w.SphMoistureEngine(evaporationFlux=2.3e-5, timeScale=1e6)
    _run(engine, 5)
    f = tmp_scene_file(".yade.gz")
    O.save(f)
    O.run(5, True)
    straight = [s.waterContent for s in _real()]
    O.load(f)
    O.run(5, True)
    assert [s.waterContent for s in _real()] == straight


def test_bad_drying_input_is_refused_with_the_parameter_named():
    with pytest.raises(Exception, match="diffusivity"):
        hs.material(diffusivity=-1e-8)
    with pytest.raises(Exception, match="diffusivityLaw"):
        hs.material(diffusivityLaw="linear")
    with pytest.raises(Exception, match="diffusivityTable"):
        hs.material(
            diffusivityLaw="table", diffusivityTableWater=[0.5, 0.1], diffusivityTableValue=[1e-9, 1e-9]
        )
    with pytest.raises(Exception, match="timeScale"):
        w.SphMoistureEngine(timeScale=0)
    with pytest.raises(Exception, match="surfaceLaw"):
        w.SphMoistureEngine(surfaceLaw="wind")
    with pytest.raises(Exception, match="evaporationFlux"):
        w.SphMoistureEngine(evaporationFlux=-1)
    with pytest.raises(ValueError, match="drying_surface"):
        _bar(drying="bottom")
    with pytest.raises(ValueError, match="water_content"):
        _bar(water=-0.1)


def test_a_water_content_outside_the_table_or_a_flux_without_surface_stops_the_run():
    m, ids = _bar(
        diffusivityLaw="table", diffusivityTableWater=[0.1, 0.7], diffusivityTableValue=[1e-9, 1e-8]
    )
    with pytest.raises(RuntimeError, match="waterContent 0.8.*diffusivityTableWater"):
        _run(w.SphMoistureEngine(shrinkage=False), 1)
    O.reset()
    _bar(drying=None)
    with pytest.raises(RuntimeError, match="dryingArea"):
        _run(w.SphMoistureEngine(surfaceLaw="flux", shrinkage=False), 1)
    O.reset()
    _bar()
    O.engines = hs.engines(
        damping=0.6, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.01), moisture=w.SphMoistureEngine()
    )
    with pytest.raises(RuntimeError, match="SphShrinkageEngine"):
        for _ in range(1):
            O.step()  # in this thread: O.run's wait can miss an error of its first step
    assert not math.isnan(O.time)


def _mould(n, nz, dx, mat):
    """n x n x nz real particles in a rigid mould, rough at its base, smooth at its sides:
    three layers of virtual particles under them and on their four sides, each mirroring
    the real particle at its reflection across the walls it lies beyond (both, in a corner
    column). The smooth sides are planes of symmetry: the layer is as a part of a wide
    one. Returns (real ids, top ids)."""
    from sph_cases import block

    g = 3
    inside = lambda c: g <= c < n + g  # noqa: E731
    ids = block(
        n + 2 * g,
        n + 2 * g,
        nz + g,
        dx,
        mat,
        boundary=lambda i, j, k: not (inside(i) and inside(j) and k >= g),
        origin=(-g * dx, -g * dx, -g * dx),
    )

    def reflect(c, top):
        return 2 * g - 1 - c if c < g else (2 * top - 1 - c if c >= top else c)

    for (i, j, k), b in ids.items():
        if not (inside(i) and inside(j) and k >= g):
            s = O.bodies[b].state
            s.mirror = ids[(reflect(i, n + g), reflect(j, n + g), reflect(k, nz + g + 99))]
            if k >= g:  # the sides are smooth: planes of symmetry, as in a wider layer
                flip = [1.0 if inside(i) else -1.0, 1.0 if inside(j) else -1.0, 1.0]
                s.mirrorReflection = np.diag(flip).tolist()
    real = [b for (i, j, k), b in ids.items() if inside(i) and inside(j) and k >= g]
    top = [b for (i, j, k), b in ids.items() if inside(i) and inside(j) and k == nz + g - 1]
    return real, top


def test_a_restrained_layer_dried_from_the_top_first_cracks_at_the_top_at_the_restrained_strain(measured):
    """A layer in a rigid, rough mould, dried from the top: the top layer shrinks most and
    cracks first, when its shrinkage eigenstrain reaches the restrained-layer value
    -3 sigma_t (1 - nu) / E of its own water content (waterDependence: E and sigma_t
    follow w), within 10 %."""
    dx = 0.002
    mat = hs.material(waterDependence=True)
    real, top = _mould(8, 4, dx, mat)
    for i in top:
        O.bodies[i].state.dryingArea = dx * dx
    engine = w.SphMoistureEngine(evaporationFlux=2.3e-5, timeScale=5000.0)
    # stop after the step in which the first particle cracks
    stop = w.PyRunner(
        iterPeriod=1, command="O.stopAtIter = O.iter + 1 if sphStress.nCracked > 0 else O.stopAtIter"
    )
    O.engines = hs.engines(damping=0.6, moisture=engine, extra=[stop])
    O.run(6000, True)
    first = [i for i in real if O.bodies[i].state.maxDamage > 0]
    assert first, "the layer never cracked"
    assert set(first) <= set(top)  # the top cracks first
    z_layers = sorted({round(O.bodies[i].state.refPos[2], 6) for i in real})
    assert len(z_layers) == 4
    for i in first:
        s = O.bodies[i].state
        dw = s.waterContent - mat.referenceWaterContent
        young = mat.young * math.exp(mat.youngWaterExponent * dw)
        sigma_t = mat.tensileStrength * math.exp(mat.strengthWaterExponent * dw)
        theory = -3 * sigma_t * (1 - mat.poisson) / young
        measured(f"body {i}: shrinkage at its first crack, restrained-layer value", [s.shrinkage, theory])
        assert s.shrinkage == pytest.approx(theory, rel=0.10)
    # the layer below is still short of its own strain: it dried less
    below = [i for i in real if abs(O.bodies[i].state.refPos[2] - z_layers[-2]) < 1e-9]
    wet_below = max(O.bodies[i].state.waterContent for i in below)
    assert wet_below > min(O.bodies[i].state.waterContent for i in first)


def test_water_dependent_properties_set_the_time_step_and_stay_the_material_s_at_the_reference():
    dx = 0.002
    mat = hs.material(waterDependence=True)
    _bar(dx=dx, drying=None)
    O.bodies[0].material = mat
    for b in O.bodies:
        b.material = mat
    O.engines = [w.SphTimeStepper()]
    O.run(1, True)
    wet = O.dt
    for b in O.bodies:
        if not b.state.isBoundary:
            b.state.waterContent = 0.7
    O.engines = [w.SphTimeStepper()]
    O.run(1, True)
    # dt ~ 1 / c_p ~ E^-1/2, and E = E0 exp(-10.29 (0.7 - 0.8))
    assert O.dt / wet == pytest.approx(math.exp(-10.29 * 0.1 / 2), rel=1e-9)
    # a particle at the reference water content has the material's properties exactly:
    # the same run with and without waterDependence
    runs = []
    for dependence in (False, True):
        O.reset()
        m, ids = _bar(drying=None, waterDependence=dependence)
        shrinkage = w.SphShrinkageEngine(finalShrinkage=-0.03, duration=0.01)
        O.engines = hs.engines(damping=0.6, shrinkage=shrinkage)
        O.run(150, True)
        runs.append([tuple(s.stress.row(0)) + (s.maxDamage,) for s in _real()])
    assert runs[0] == runs[1]


def test_keeping_the_pair_list_through_cuts_gives_the_run_that_collects_it_every_step():
    """The engine drops the pairs whose interaction was erased (here: cut by fractures)
    from its list instead of collecting the list again: the drying is the same bit for
    bit as with a list collected at every step."""
    from sph_cases import stress_engine

    results = []
    for keep in (False, True):
        O.reset()
        _bar(length=0.04, width=0.008, thickness=0.006, dx=0.002)
        # a fast shrinkage ramp cracks the bar within a few hundred steps; the drying, fast
        # too, makes a water field that the pairs carry
        moisture = w.SphMoistureEngine(evaporationFlux=1e-3, shrinkage=False, timeScale=1e4, keepPairs=keep)
        shrink = w.SphShrinkageEngine(finalShrinkage=-0.04, duration=0.02)
        O.engines = hs.engines(damping=0.6, shrinkage=shrink, moisture=moisture)
        cutting_steps = 0
        for _ in range(400):
            severed = stress_engine().nSevered
            O.step()
            cutting_steps += stress_engine().nSevered > severed
        fields = np.array([(s.waterContent, s.crackFaceArea, s.shrinkageTarget) for s in _real()])
        counts = (moisture.nPairCollections, stress_engine().nSevered, cutting_steps, moisture.crackArea)
        results.append((fields,) + counts)
    (every, c_every, cut_every, _, _), (kept, c_kept, cut_kept, cutting_steps, crack_area) = results
    assert cut_kept == cut_every > 100 and cutting_steps >= 10 and crack_area > 0  # pairs were cut, faces dry
    assert np.ptp(kept[:, 0]) > 0.005 and kept[:, 0].min() > 0.1  # a water field, above the residual
    assert np.array_equal(kept, every)
    # collected at every step, or once (the first step) while pairs were cut at many
    assert (c_every, c_kept) == (400, 1)
