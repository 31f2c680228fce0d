"""Shrinkage driver, virtual boundary particles, time stepper, VTK writer, colours."""
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from yade import O, wrapper as w

import hmsph.samples as smp
import hmsph.scene as hs
from sph_cases import TINY_BAR, block, stress_engine


def test_shrinkage_modes_ramp_the_imposed_eigenstrain():
    mat = hs.material()
    dx = 0.002
    block(3, 3, 4, dx, mat, boundary=lambda i, j, k: k == 0)
    z0, z1 = 1.5 * dx, 3.5 * dx  # bottom and top real layers
    for mode, kw, expected in [
        ("uniform", dict(finalShrinkage=-0.03), lambda s: -0.03),
        (
            "linear",
            dict(topShrinkage=-0.02, bottomShrinkage=-0.01, zBottom=z0, zTop=z1),
            lambda s: -0.01 - 0.01 * (s.refPos[2] - z0) / (z1 - z0),
        ),
        ("perParticle", {}, lambda s: s.finalShrinkage),
    ]:
        for b in O.bodies:
            b.state.shrinkage = b.state.shrinkageTarget = 0.0
            b.state.finalShrinkage = -0.001 * (b.id % 7)
        engine = w.SphShrinkageEngine(mode=mode, startTime=O.time, duration=40 * 1e-6, **kw)
        O.engines = hs.engines(damping=0.5, shrinkage=engine)
        O.dt = 1e-6
        O.engines = [e for e in O.engines if not isinstance(e, w.SphTimeStepper)]
        O.run(10, True)
        assert engine.progress == pytest.approx(10 / 40, abs=0.03)  # the ramp, in time
        O.run(60, True)
        assert engine.progress == 1.0
        for b in O.bodies:
            s = b.state
            if s.isBoundary:
                assert s.shrinkage == 0.0  # the base takes no shrinkage
            else:
                assert s.shrinkage == pytest.approx(expected(s), rel=1e-12, abs=1e-15), mode


def test_virtual_base_particles_stay_put_and_never_crack():
    mat = hs.material()
    hs.add_sample(smp.werribee_bar(length=0.04, width=0.008, thickness=0.006, spacing=0.002), mat)
    O.engines = hs.engines(damping=0.6, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.04, duration=0.02))
    O.run(400, True)
    assert stress_engine().nCracked > 0
    base = [b.state for b in O.bodies if b.state.isBoundary]
    assert base
    for s in base:
        assert tuple(s.pos) == tuple(s.refPos) and s.vel.norm() == 0
        assert s.maxDamage == 0 and not s.crackActive and s.fullFractures == 0 and s.shrinkage == 0
    # and they take part in the kernel sums as a rigid, rough wall: those under the bar
    # carry the stress of the real particle they mirror, the overhang none
    mirrored = [s for s in base if s.mirror >= 0]
    assert len(mirrored) == 3 * 20 * 4
    for s in mirrored:
        m = O.bodies[s.mirror].state
        assert not m.isBoundary and m.refPos[2] == pytest.approx(-s.refPos[2], abs=1e-12)
        assert s.stress == m.stress
    assert max(abs(s.stress[0, 0]) for s in mirrored) > 10.0
    assert all(s.stress.maxAbsCoeff() == 0 for s in base if s.mirror < 0)


def _cubic_spline_gradient(r, h):
    """grad_i W_ij of the cubic spline for r = x_i - x_j (Monaghan & Lattanzio), written out
    here independently of the plugin."""
    d = np.linalg.norm(r)
    q = d / h
    sigma = 1 / (math.pi * h**3)
    if q >= 2 or d == 0:
        return np.zeros(3)
    dw_dq = sigma * (-3 * q + 2.25 * q * q) if q < 1 else -0.75 * sigma * (2 - q) ** 2
    return dw_dq / h * r / d


def test_pairs_of_two_virtual_particles_are_the_engines_own_and_count_in_the_sums():
    mat = hs.material()
    dx = 0.002
    ids = block(7, 7, 6, dx, mat, boundary=lambda i, j, k: k < 3)
    O.engines = hs.engines(damping=0.5)
    O.step()
    # no YADE interaction, not even a candidate pair, joins two virtual particles
    virtual = {b.id for b in O.bodies if b.state.isBoundary}
    assert len(virtual) == 7 * 7 * 3
    assert len(O.interactions) > 0
    assert not any(i.id1 in virtual and i.id2 in virtual for i in O.interactions)
    # yet the kernel correction of a virtual particle sums over all its neighbours: B is
    # the inverse of M = sum_j V_j grad_i W_ij (x) (x_j - x_i) over every particle within 2h
    me = O.bodies[ids[(3, 3, 1)]].state
    h = mat.smoothingRatio * dx

    def moment(include_virtual):
        m = np.zeros((3, 3))
        for b in O.bodies:
            if b.state is me or (b.id in virtual and not include_virtual):
                continue
            r = np.array(me.pos) - np.array(b.state.pos)
            v = b.state.mass / b.state.rho
            m += v * np.outer(_cubic_spline_gradient(r, h), -r)
        return m

    m_all, m_real_only = moment(True), moment(False)
    b_all = np.linalg.inv(m_all)
    assert np.max(np.abs(np.array(me.correction) - b_all)) < 1e-9 * np.max(np.abs(b_all))
    # (without its virtual neighbours the moment would be another: the test can tell)
    assert np.max(np.abs(m_all - m_real_only)) > 0.5 * np.max(np.abs(m_all))
    # the bottom layer is 3 dx below the first real one, beyond the support 2h = 2.6 dx: in
    # no pair that carries a force, it gets no correction and no velocity gradient
    deep = O.bodies[ids[(3, 3, 0)]].state
    assert np.array_equal(np.array(deep.correction), np.eye(3))
    assert np.array_equal(np.array(deep.velGrad), np.zeros((3, 3)))
    assert np.max(np.abs(np.array(me.correction) - np.eye(3))) > 0.05


def test_the_engine_sees_pairs_cut_and_made_again_between_steps():
    # the engine keeps its pair list while no pair is made or erased: a pair cut (and so
    # erased) or made again between two steps must change the sums at the next step
    mat = hs.material()
    ids = block(5, 5, 5, 0.002, mat)
    O.engines = hs.engines(damping=0.5)
    O.run(3, True)
    a, b = ids[(2, 2, 2)], ids[(3, 2, 2)]
    before = np.array(O.bodies[a].state.correction)
    O.step()
    assert np.array_equal(np.array(O.bodies[a].state.correction), before)  # nothing moves
    O.bodies[a].state.severed = [b]
    O.step()
    cut = np.array(O.bodies[a].state.correction)
    assert not O.interactions[a, b].isReal
    assert np.max(np.abs(cut - before)) > 0.01 * np.max(np.abs(before))
    O.step()  # InteractionLoop visits the cut candidate once, and passes it by from then on
    assert not O.interactions[a, b].isReal
    assert np.array_equal(np.array(O.bodies[a].state.correction), cut)
    O.bodies[a].state.severed = []
    O.step()  # the engine sees the shorter list after InteractionLoop passed the candidate by
    assert not O.interactions[a, b].isReal
    O.step()
    assert O.interactions[a, b].isReal
    assert np.array_equal(np.array(O.bodies[a].state.correction), before)


def test_time_stepper_sets_the_cfl_step():
    mat = hs.material(young=1e6, poisson=0.25, density=1000)
    block(3, 3, 3, 0.002, mat)
    stepper = w.SphTimeStepper(courant=0.4, period=1)
    O.engines = hs.engines(damping=0.5)
    O.engines = [e if not isinstance(e, w.SphTimeStepper) else stepper for e in O.engines]
    O.dt = 1.0
    O.step()
    K, G = 1e6 / (3 * (1 - 0.5)), 1e6 / (2 * 1.25)
    cp = math.sqrt((K + 4 * G / 3) / 1000)
    h = mat.smoothingRatio * 0.002
    assert O.dt == pytest.approx(0.4 * h / cp, rel=1e-9)
    assert stepper.stableDt() == pytest.approx(O.dt, rel=1e-6)
    O.bodies[0].state.vel = (cp, 0, 0)  # a particle as fast as the wave about halves the step
    O.step()
    # c_p at each particle's current density (the fast particle strains its neighbours)
    expected = min(0.4 * h / (math.sqrt((K + 4 * G / 3) / b.state.rho) + cp) for b in O.bodies)
    assert O.dt == pytest.approx(expected, rel=1e-6)
    assert O.dt == pytest.approx(0.4 * h / (2 * cp), rel=0.1)


def test_vtk_series_opens_with_vtk_and_holds_the_fields(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    mat = hs.material()
    block(4, 3, 3, 0.002, mat, boundary=lambda i, j, k: k == 0)
    rec = w.SphVtkRecorder(fileName=str(tmp_path / "out" / "run-"), iterPeriod=5)
    O.engines = hs.engines(
        damping=0.5, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.03, duration=1e-3), extra=[rec]
    )
    O.run(11, True)
    assert rec.nDone == 3 and rec.iters == [0, 5, 10]
    index = ET.parse(str(tmp_path / "out" / "run-series.pvd")).getroot()
    files = [d.get("file") for d in index.iter("DataSet")]
    assert files == ["run-00000000.vtu", "run-00000005.vtu", "run-00000010.vtu"]
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(tmp_path / "out" / files[-1]))
    reader.Update()
    grid = reader.GetOutput()
    real = [b for b in O.bodies if not b.state.isBoundary]
    assert grid.GetNumberOfPoints() == len(real) == 24
    pd = grid.GetPointData()
    for name, comps in [
        ("damage", 1),
        ("stress", 9),
        ("crackNormal", 3),
        ("crackOpening", 1),
        ("velocity", 3),
        ("displacement", 3),
        ("fullFractures", 1),
        ("vonMises", 1),
        ("id", 1),
    ]:
        arr = pd.GetArray(name)
        assert arr is not None and arr.GetNumberOfComponents() == comps, name
    with_base = w.SphVtkRecorder(fileName=str(tmp_path / "all-"), boundary=True, iterPeriod=0).write()
    reader.SetFileName(with_base)
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfPoints() == len(O.bodies)  # the virtual base included
    pd = grid.GetPointData()
    pts, ids_out = vtk_to_numpy(grid.GetPoints().GetData()), vtk_to_numpy(pd.GetArray("id"))
    stress, damage = vtk_to_numpy(pd.GetArray("stress")), vtk_to_numpy(pd.GetArray("damage"))
    for p, i, s, d in zip(pts, ids_out, stress, damage):
        st = O.bodies[int(i)].state
        assert tuple(p) == tuple(st.pos)  # doubles, written as they are
        assert s[1] == st.stress[0, 1] and s[5] == st.stress[1, 2] and d == st.damage


def test_particles_are_coloured_by_damage_or_a_field_in_the_3d_view():
    mat = hs.material()
    hs.add_sample(smp.werribee_bar(length=0.04, width=0.008, thickness=0.006, spacing=0.002), mat)
    O.engines = hs.engines(damping=0.6, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.04, duration=0.02))
    O.run(300, True)
    colours = {tuple(round(c, 6) for c in b.shape.color) for b in O.bodies if not b.state.isBoundary}
    assert len(colours) > 2  # intact blue, damaged shades
    for b in O.bodies:
        s = b.state
        if s.isBoundary:
            assert tuple(b.shape.color) == pytest.approx((0.6, 0.6, 0.6))
        elif not s.crackActive and s.fullFractures == 0:
            assert tuple(b.shape.color) == pytest.approx((0, 0.25, 1))
    # a field, blue at colorMin to red at colorMax: the red channel is the field scaled
    engine = stress_engine()
    engine.colorBy = "meanStress"
    O.step()
    real = [b for b in O.bodies if not b.state.isBoundary]
    mean = [b.state.stress.trace() / 3 for b in real]
    lo, hi = min(mean), max(mean)
    assert hi > lo
    for b, m in zip(real, mean):
        assert b.shape.color[0] == pytest.approx((m - lo) / (hi - lo), abs=1e-12)
        assert b.shape.color[2] == pytest.approx(1 - (m - lo) / (hi - lo), abs=1e-12)
    engine.colorBy, engine.colorMin, engine.colorMax = "maxPrincipalStress", 0.0, 2 * hi
    O.step()
    for b in real:
        s1 = max(np.linalg.eigvalsh(np.array([[b.state.stress[i, j] for j in range(3)] for i in range(3)])))
        assert b.shape.color[0] == pytest.approx(min(1, max(0, s1 / (2 * hi))), abs=1e-9)
    with pytest.raises(Exception, match="colorMin"):
        engine.colorMin = 3 * hi  # above colorMax
    assert engine.colorMin == 0.0  # refused, kept
    stress_engine().colorBy = "none"
    for b in O.bodies:
        b.shape.color = (1, 1, 1)
    O.step()
    assert all(tuple(b.shape.color) == (1, 1, 1) for b in O.bodies)


def test_a_smooth_wall_lets_the_soil_slide_along_it_and_reflects_the_stress():
    """Virtual particles with mirrorReflection: a layer sliding along a smooth wall at a
    uniform velocity has no velocity gradient next to it (a rough wall shears it), and
    each wall particle takes the reflected stress R sigma R of its mirror."""
    dx = 0.002
    grads = {}
    for smooth in (False, True):
        O.reset()
        mat = hs.material()
        ids = block(7, 4, 4, dx, mat, boundary=lambda i, j, k: i < 3)
        virtual = [b for (i, j, k), b in ids.items() if i < 3]
        real = [b for (i, j, k), b in ids.items() if i >= 3]
        assert hs.mirror_across(virtual, real, (3 * dx, 0, 0), (1, 0, 0), dx, smooth=smooth) == len(virtual)
        for b in real:
            O.bodies[b].state.vel = (0.0, 0.0, 0.01)  # sliding up the wall
            O.bodies[b].state.stress = ((1.0, 0.0, 3.0), (0.0, 2.0, 0.0), (3.0, 0.0, 5.0))
        O.engines = hs.engines(damping=0.0)
        O.dt = 1e-7
        O.engines = [e for e in O.engines if not isinstance(e, w.SphTimeStepper)]
        O.step()  # the stress engine reads the velocities before Newton moves anything
        near = [b for (i, j, k), b in ids.items() if i == 3 and 0 < j < 3 and 0 < k < 3]
        grads[smooth] = max(abs(O.bodies[b].state.velGrad[2, 0]) for b in near)
        # the wall's particles see the layer move (their images' velocities) but their
        # velocity gradient enters nothing, and is not computed
        assert all(np.array_equal(np.array(O.bodies[b].state.velGrad), np.zeros((3, 3))) for b in virtual)
        s = O.bodies[ids[(2, 1, 1)]].state
        m = O.bodies[s.mirror].state.stress
        flip = -1.0 if smooth else 1.0
        assert s.stress[0, 2] == pytest.approx(flip * m[0, 2], rel=1e-12)
        assert s.stress[0, 0] == pytest.approx(m[0, 0], rel=1e-12)
    assert grads[True] < 1e-9 * grads[False]
    assert grads[False] > 1.0  # the rough wall shears the layer next to it (0.01 m/s over a spacing)
    with pytest.raises(Exception, match="mirrorReflection"):
        w.FracturingSphState(mirrorReflection=((2, 0, 0), (0, 1, 0), (0, 0, 1)))


def test_an_hourglass_stretch_set_from_python_is_taken_up_by_the_next_step():
    """The engine keeps each pair's constants and hourglass stretch in its own list between
    steps; the stretch of an intact pair is read back from its SphPhys at every step, so
    a value set from Python is the one the spring acts with."""
    mat = hs.material()
    dx = 0.002
    ids = block(4, 4, 4, dx, mat)
    O.engines = hs.engines(damping=0.5)
    O.dt = 1e-7
    O.run(3, True)  # pairs made, the list kept from here on
    i = O.interactions[ids[(1, 1, 1)], ids[(2, 1, 1)]]
    assert i.isReal and i.phys.hourglassStiffness > 0
    before = i.phys.hourglass
    assert abs(before) < 1e-12  # a block at rest: no non-affine stretch
    stretch = 1e-6
    i.phys.hourglass = stretch
    collections = stress_engine().nPairCollections
    O.run(1, True)
    assert stress_engine().nPairCollections == collections  # the kept list, not one collected anew
    # advanced by this step's (nearly zero) non-affine stretch from the value set, not from the old one
    assert i.phys.hourglass == pytest.approx(stretch, rel=1e-6)
    # and the spring pulls particle 1 towards 2 (along +x): k e n, n = (x2 - x1) / r
    v1, v2 = O.bodies[i.id1].state, O.bodies[i.id2].state
    volumes = (v1.mass / v1.rho) * (v2.mass / v2.rho)
    k = i.phys.hourglassStiffness * volumes * i.geom.kernelValue / i.geom.distance**2
    assert i.phys.force[0] == pytest.approx(k * stretch, rel=1e-3)


def _wall_cuts_of_a_shrinking_bar(wall_cuts, out, steps=400):
    """A small bar (12 x 4 x 3 particles) shrinking on its base, one step at a time. For
    each full fracture that cut pairs of its particle with virtual particles: whether every
    virtual neighbour lay beyond its crack plane (a parting) or not (a crack across the
    wall). No crossing pairs are cut (crackCutRadius 0), so that a particle's cuts are its
    own fracture's. Returns (partings, across, pairs between real particles cut)."""
    import hmsph.runs as runs

    opts = dict(TINY_BAR, vtk_frames=0, threads=1, out=str(out))
    runs.build(runs.prepare("bar", opts), progress=None)
    for b in O.bodies:
        b.material.crackCutRadius = 0.0
    stress_engine().wallCuts = wall_cuts
    virtual = {b.id for b in O.bodies if b.state.isBoundary}
    real = [b for b in O.bodies if b.id not in virtual]
    partings = across = real_cuts = 0
    for _ in range(steps):
        before = {}
        for b in real:
            wall = [i.id1 + i.id2 - b.id for i in O.interactions.withBody(b.id) if i.isReal]
            before[b.id] = (b.state.fullFractures, set(b.state.severed), [q for q in wall if q in virtual])
        O.step()
        for b in real:
            fractures, severed, wall = before[b.id]
            if b.state.fullFractures == fractures:
                continue
            new = set(b.state.severed) - severed
            real_cuts += len(new - virtual)
            if not new & virtual:
                continue
            n, side = np.array(b.state.lastFractureNormal), b.state.joinedSide
            offsets = [np.array(O.bodies[q].state.pos) - np.array(b.state.pos) for q in wall]
            if all(side * o.dot(n) < -1e-9 for o in offsets):
                partings += 1
            else:
                across += 1
    return partings, across, real_cuts


def test_the_walls_pairs_are_cut_across_cracks_at_partings_only_or_never(tmp_path):
    # 'across' (the default): cracks with wall on both sides of them cut pairs with it
    partings, across, real_cuts = _wall_cuts_of_a_shrinking_bar("across", tmp_path / "across")
    assert across > 10 and real_cuts > 0
    # 'parting': only cracks with every virtual neighbour beyond their plane do
    partings, across, real_cuts = _wall_cuts_of_a_shrinking_bar("parting", tmp_path / "parting")
    assert across == 0 and partings > 0 and real_cuts > 0
    # 'never': a fully bonded wall
    partings, across, real_cuts = _wall_cuts_of_a_shrinking_bar("never", tmp_path / "never")
    assert partings == across == 0 and real_cuts > 0
    virtual = {b.id for b in O.bodies if b.state.isBoundary}
    assert all(not set(b.state.severed) & virtual for b in O.bodies if b.id not in virtual)
    e = stress_engine()
    with pytest.raises(ValueError, match="SphStressEngine.wallCuts must be 'across', 'parting' or 'never'"):
        e.wallCuts = "sometimes"
    assert e.wallCuts == "never"


def _block_cut_from_its_base(gravity_fraction, damping, residual=1e-9):
    """A 16 x 8 x 4 mm block of an elastic material (64 particles in two layers) on the sample base, every
    pair of it with the base cut, held by SphWallShearEngine alone and pulled along x by
    gravity at gravity_fraction of the sliders' strength. Returns (engine, total mass,
    their total strength [N], real states)."""
    dx = 0.002
    mat = hs.material(young=1e6, poisson=0.3, density=1500.0, tensileStrength=1e12, cohesion=1e12)
    hs.add_sample(smp.werribee_bar(length=0.016, width=0.008, thickness=0.004, spacing=dx), mat)
    virtual = sorted(b.id for b in O.bodies if b.state.isBoundary)
    real = [b for b in O.bodies if not b.state.isBoundary]
    for b in real:
        b.state.severed = virtual  # cut from the base before the first step
    engine = w.SphWallShearEngine(residualShear=residual, label="wallShear")
    O.engines = hs.engines(damping=damping, extra=[engine])
    O.run(1, True)  # every real particle is within the support of the base's top layer
    assert engine.nWallParticles == engine.nDetached == len(real) == 64
    assert all(b.state.wallPairs > 0 for b in real)
    mass = sum(b.state.mass for b in real)
    strength = sum(residual * mat.cohesion * b.state.volume ** (2 / 3) for b in real)
    next(e for e in O.engines if isinstance(e, w.NewtonIntegrator)).gravity = (
        gravity_fraction * strength / mass,
        0,
        0,
    )
    return engine, mass, strength, [b.state for b in real]


def test_the_wall_shear_holds_a_block_cut_from_its_base_up_to_its_strength():
    # pulled at half the strength, the block stays: the sliders carry the pull, nothing slips
    engine, mass, strength, states = _block_cut_from_its_base(0.5, damping=0.8)
    O.run(3000, True)
    held = -sum(s.wallForce[0] for s in states)
    assert held == pytest.approx(0.5 * strength, rel=0.01)
    assert max(abs(s.vel[0]) for s in states) < 1e-4 * math.sqrt(strength / mass * 0.004)
    assert engine.nSliding == 0 and engine.dissipation == 0
    assert all(s.wallSlip[0] == 0 and s.wallForce[2] == 0 for s in states)


def test_the_wall_shear_lets_a_block_pulled_beyond_its_strength_slide_and_dissipates_strength_times_slip():
    # pulled at twice the strength, undamped, the block slides at a = g - strength / M = g / 2
    engine, mass, strength, states = _block_cut_from_its_base(2.0, damping=0.0)
    g = 2.0 * strength / mass
    O.run(200, True)  # the sliders reach their strength
    assert engine.nSliding == len(states)
    t0, v0 = O.time, sum(s.mass * s.vel[0] for s in states) / mass
    x0 = sum(s.mass * s.pos[0] for s in states) / mass
    e0 = engine.dissipation
    O.run(2000, True)
    t1, v1 = O.time, sum(s.mass * s.vel[0] for s in states) / mass
    x1 = sum(s.mass * s.pos[0] for s in states) / mass
    assert (v1 - v0) / (t1 - t0) == pytest.approx(0.5 * g, rel=0.01)
    assert -sum(s.wallForce[0] for s in states) == pytest.approx(strength, rel=1e-9)
    # each slider dissipates its strength times its slip; the block slid as one
    assert engine.dissipation - e0 == pytest.approx(strength * (x1 - x0), rel=0.01)
    assert engine.maxSlip == pytest.approx(max(s.pos[0] - s.refPos[0] for s in states), rel=0.01)


def test_the_wall_shear_leaves_a_bonded_particle_alone_and_rejects_bad_attributes():
    mat = hs.material()
    hs.add_sample(smp.werribee_bar(length=0.016, width=0.008, thickness=0.004, spacing=0.002), mat)
    engine = w.SphWallShearEngine()
    O.engines = hs.engines(damping=0.5, extra=[engine])
    O.run(5, True)
    assert engine.nWallParticles == 64 and engine.nDetached == 0 and engine.dissipation == 0
    # each particle counted its pairs with the base: the virtual particles within the support 2h
    support = 2 * mat.smoothingRatio * 0.002
    virtual = np.array([b.state.pos for b in O.bodies if b.state.isBoundary])
    for b in O.bodies:
        if not b.state.isBoundary:
            within = int((np.linalg.norm(virtual - np.array(b.state.pos), axis=1) < support).sum())
            assert b.state.wallPairs == within > 0 and tuple(b.state.wallForce) == (0, 0, 0)
    for attr, value, rule in [
        ("residualShear", -0.1, "must be >= 0 and finite"),
        ("residualShear", float("nan"), "must be >= 0 and finite"),
        ("stiffness", 0.0, "must be positive and finite"),
    ]:
        with pytest.raises(ValueError, match=f"SphWallShearEngine.{attr} {rule}"):
            setattr(engine, attr, value)
    with pytest.raises(ValueError, match="SphWallShearEngine.normal must be a finite, non-zero vector"):
        engine.normal = (0, 0, 0)
    engine.normal = (0, 0, 2)
    assert tuple(engine.normal) == (0, 0, 1)
