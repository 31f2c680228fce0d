"""The plugin's YADE classes: construction, attributes, errors, saving and loading,
determinism."""
import math
import os
import subprocess

import numpy as np
import pytest
from yade import O, wrapper as w

import hmsph.scene as hs
from sph_cases import block, mirror_walls, relative_difference, snapshot, stress_engine

PLUGIN_CLASSES = [
    "SphParticle",
    "Bo1_SphParticle_Aabb",
    "FracturingSphMat",
    "FracturingSphState",
    "SphGeom",
    "SphPhys",
    "Ig2_SphParticle_SphParticle_SphGeom",
    "Ip2_FracturingSphMat_FracturingSphMat_SphPhys",
    "Law2_SphGeom_SphPhys_FracturingSph",
    "SphStressEngine",
    "SphShrinkageEngine",
    "SphTimeStepper",
    "SphVtkRecorder",
    "SphWallShearEngine",
]
BASES = {
    "SphParticle": "Sphere",
    "Bo1_SphParticle_Aabb": "BoundFunctor",
    "FracturingSphMat": "FrictMat",
    "FracturingSphState": "State",
    "SphGeom": "IGeom",
    "SphPhys": "IPhys",
    "Ig2_SphParticle_SphParticle_SphGeom": "IGeomFunctor",
    "Ip2_FracturingSphMat_FracturingSphMat_SphPhys": "IPhysFunctor",
    "Law2_SphGeom_SphPhys_FracturingSph": "LawFunctor",
    "SphStressEngine": "GlobalEngine",
    "SphShrinkageEngine": "GlobalEngine",
    "SphTimeStepper": "GlobalEngine",
    "SphVtkRecorder": "GlobalEngine",
    "SphWallShearEngine": "GlobalEngine",
}


@pytest.mark.parametrize("name", PLUGIN_CLASSES)
def test_class_is_registered_with_its_yade_base_and_documented(name):
    cls = getattr(w, name)
    assert cls.__mro__[1] is getattr(w, BASES[name])
    obj = cls()
    d = obj.dict()
    assert isinstance(d, dict) and len(d) > 0
    for attr in d:
        prop = getattr(cls, attr, None)
        if isinstance(prop, property):
            assert prop.__doc__, f"{name}.{attr} has no docstring"
    assert cls.__doc__ and len(cls.__doc__) > 40


def test_keyword_constructor_and_errors_name_the_attribute():
    m = w.FracturingSphMat(young=2e6, tensileStrength=1e3, kernel="WendlandC2", label="clay")
    assert (m.young, m.tensileStrength, m.kernel, m.label) == (2e6, 1e3, "WendlandC2", "clay")
    with pytest.raises(AttributeError, match="tensileStrenght"):
        w.FracturingSphMat(tensileStrenght=1.0)
    with pytest.raises(TypeError, match=r"FracturingSphMat\.tensileStrength: expected a float, got str"):
        w.FracturingSphMat(tensileStrength="strong")
    with pytest.raises(TypeError, match=r"FracturingSphState\.stress"):
        w.FracturingSphState(stress=(1, 2))
    with pytest.raises(TypeError):
        w.SphStressEngine(5)  # positional arguments are refused
    s = w.FracturingSphState(stress=((1, 2, 3), (2, 4, 5), (3, 5, 6)), severed=[4, 2])
    assert s.stress[1, 2] == 5 and s.severed == [4, 2]
    s.stress[0, 0] = 7.5  # by reference, as YADE's Matrix3 attributes
    assert s.stress[0, 0] == 7.5
    s.updateAttrs({"damage": 0.25})
    assert s.damage == 0.25


@pytest.mark.parametrize(
    "attr, value, message",
    [
        ("young", -1.0, "young must be positive"),
        ("poisson", 0.5, r"poisson must be in \(-1, 0.5\)"),
        ("tensileStrength", 0.0, "tensileStrength must be positive"),
        ("cohesion", -5.0, "cohesion must be positive"),
        ("fractureEnergyI", 0.0, "fractureEnergyI"),
        ("fractureEnergyII", float("nan"), "fractureEnergyII"),
        ("frictionAngle", math.radians(90), r"frictionAngle must be in \[0, pi/2\)"),
        ("frictionAngle", -0.1, "frictionAngle"),
        ("density", 0.0, "density"),
        ("kernel", "Gaussian", "kernel must be 'CubicSpline' or 'WendlandC2'"),
        ("smoothingRatio", 0.0, "smoothingRatio"),
        ("smoothingRatio", 50.0, r"smoothingRatio must be in \[1, 2\]"),
        ("crackPenalty", -1.0, "crackPenalty"),
    ],
)
def test_invalid_material_parameters_raise_at_construction(attr, value, message):
    with pytest.raises(ValueError, match=r"FracturingSphMat\." + message):
        w.FracturingSphMat(**{attr: value})
    m = w.FracturingSphMat()
    if attr in (
        "young",
        "poisson",
        "density",
        "frictionAngle",
    ):  # FrictMat's own properties: checked by updateAttrs
        with pytest.raises(ValueError, match=attr):
            m.updateAttrs({attr: value})
    else:
        old = getattr(m, attr)
        with pytest.raises(ValueError, match=attr):
            setattr(m, attr, value)
        assert getattr(m, attr) == old  # the refused value was not kept


def test_sph_particle_radius_is_half_its_spacing_from_the_start():
    assert w.SphParticle().radius == pytest.approx(0.5e-3, rel=1e-15)  # was NaN until a save and load
    assert w.SphParticle(spacing=0.002).radius == pytest.approx(1e-3, rel=1e-15)
    p = w.SphParticle()
    p.spacing = 0.004
    assert p.radius == pytest.approx(2e-3, rel=1e-15)


def test_invalid_engine_and_shape_parameters_raise():
    for cls, kw, text in [
        (w.SphShrinkageEngine, dict(duration=0), "duration"),
        (w.SphShrinkageEngine, dict(mode="radial"), "mode"),
        (w.SphShrinkageEngine, dict(mode="linear", zBottom=1, zTop=0.5), "zTop"),
        (w.SphTimeStepper, dict(courant=1.5), "courant"),
        (w.SphWallShearEngine, dict(residualShear=-1), "residualShear"),
        (w.SphTimeStepper, dict(period=0), "period"),
        (w.SphParticle, dict(spacing=-1e-3), "spacing"),
        (w.FracturingSphState, dict(strengthFactor=0.0), "strengthFactor"),
        (w.SphStressEngine, dict(colorBy="rainbow"), "colorBy"),
        (w.SphVtkRecorder, dict(iterPeriod=-1), "iterPeriod"),
        (w.Bo1_SphParticle_Aabb, dict(aabbEnlargeFactor=0.5), "aabbEnlargeFactor"),
    ]:
        with pytest.raises(ValueError, match=text):
            cls(**kw)


def test_sph_particle_with_wrong_material_or_state_stops_with_the_body_id():
    mat = hs.material()
    block(2, 2, 2, 0.002, mat)
    bad = hs.particle((0.01, 0.01, 0.01), 0.002, mat)
    bad.material = w.FrictMat()
    bid = O.bodies.append(bad)
    O.engines = hs.engines()
    with pytest.raises(RuntimeError, match=f"body #{bid} is an SphParticle but its material is FrictMat"):
        for _ in range(2):
            O.step()  # in this thread: O.run's wait can miss an error of its first step
    O.reset()
    block(2, 2, 2, 0.002, mat)
    bad = hs.particle((0.01, 0.01, 0.01), 0.002, mat)
    bad.state = w.State(mass=1)
    bid = O.bodies.append(bad)
    O.engines = hs.engines()
    with pytest.raises(RuntimeError, match=f"Body #{bid}"):
        for _ in range(2):
            O.step()  # in this thread: O.run's wait can miss an error of its first step


def test_nan_or_runaway_velocity_stops_the_run_naming_iteration_and_body():
    mat = hs.material()
    ids = block(3, 3, 3, 0.002, mat)
    O.engines = hs.engines()
    O.run(5, True)
    victim = ids[(1, 1, 1)]
    O.bodies[victim].state.vel = (float("nan"), 0, 0)
    with pytest.raises(RuntimeError, match=r"at iteration \d+, body #\d+: .*not finite"):
        for _ in range(5):
            O.step()  # in this thread: O.run's wait can miss an error of its first step
    O.reset()
    ids = block(3, 3, 3, 0.002, mat)
    O.engines = hs.engines()
    O.run(2, True)
    O.bodies[ids[(2, 2, 2)]].state.vel = (0, 1e4, 0)
    with pytest.raises(
        RuntimeError, match=rf"at iteration \d+, body #{ids[(2, 2, 2)]}: its speed .* exceeds maxSpeed"
    ):
        for _ in range(3):
            O.step()  # in this thread: O.run's wait can miss an error of its first step


def shrinking_bar(threads=None, wall_shear=None):
    """A small cracking scene: a bar on a fixed base, shrinking fast (with the broken base
    holding it by SphWallShearEngine(residualShear=wall_shear) if given)."""
    import hmsph.samples as smp

    mat = hs.material()
    hs.add_sample(smp.werribee_bar(length=0.04, width=0.008, thickness=0.006, spacing=0.002), mat)
    extra = [] if wall_shear is None else [w.SphWallShearEngine(residualShear=wall_shear)]
    O.engines = hs.engines(
        damping=0.6, shrinkage=w.SphShrinkageEngine(finalShrinkage=-0.04, duration=0.02), extra=extra
    )
    if threads:
        for e in O.engines:
            e.ompThreads = threads


@pytest.mark.parametrize("wall_shear", [None, 0.5])
def test_save_at_mid_time_reload_and_continue_matches_an_uninterrupted_run(tmp_path, wall_shear):
    shrinking_bar(threads=1, wall_shear=wall_shear)
    O.run(200, True)
    path = str(tmp_path / "mid.xml.bz2")
    O.save(path)
    O.run(250, True)
    assert stress_engine().nCracked > 0  # the comparison covers cracked particles
    uninterrupted = snapshot()
    slip = np.array([b.state.wallSlip for b in O.bodies])
    if wall_shear is not None:
        held = next(e for e in O.engines if isinstance(e, w.SphWallShearEngine))
        assert held.nDetached > 0 and np.abs(slip).max() > 0  # and the sliders that slipped
    O.load(path)
    for e in O.engines:
        e.ompThreads = 1
    assert O.iter == 200
    O.run(250, True)
    reloaded = snapshot()
    for key in ("pos", "vel", "stress", "crack"):
        assert relative_difference(reloaded[key], uninterrupted[key]) < 1e-12, (
            key,
            relative_difference(reloaded[key], uninterrupted[key]),
        )
    assert np.array_equal(np.array([b.state.wallSlip for b in O.bodies]), slip)


def test_a_pair_cut_in_a_step_carries_no_force_in_that_step():
    # A full fracture cuts pairs after their geometry is computed and before the pair
    # forces: those pairs stay interactions until Law2 removes them at the next step, and
    # in this step their SphPhys.force is zero while the uncut pairs pull.
    shrinking_bar(threads=1)
    engine = stress_engine()
    for _ in range(800):
        severed = engine.nSevered
        O.step()
        if engine.nSevered > severed:
            break
    assert engine.nSevered > severed, "the bar did not crack"
    cut, uncut = [], []
    for i in O.interactions:
        s1, s2 = O.bodies[i.id1].state, O.bodies[i.id2].state
        severed_pair = i.id2 in s1.severed or i.id1 in s2.severed
        (cut if severed_pair else uncut).append(np.array(i.phys.force))
    assert len(cut) > 0  # cut in this step: still interactions
    assert all(np.array_equal(f, np.zeros(3)) for f in cut)
    assert sum(np.linalg.norm(f) > 0 for f in uncut) > 0.9 * len(uncut)
    O.step()  # and Law2 removes them at the next step

    def is_cut(i):
        return i.id2 in O.bodies[i.id1].state.severed or i.id1 in O.bodies[i.id2].state.severed

    assert not any(is_cut(i) for i in O.interactions)
    # from the step after, InteractionLoop passes the cut candidates by (Ig2 marked them),
    # and only them
    O.step()
    probe = w.HmsphProbeEngine
    flags = {True: [], False: []}
    for i in O.interactions.all(False):
        if not i.isReal:
            flags[is_cut(i)].append(probe.readInteraction(i.id1, i.id2)["geomExists"])
    assert len(flags[True]) > 0 and not any(flags[True])
    assert len(flags[False]) > 0 and all(flags[False])


@pytest.mark.parametrize("wall_shear", [None, 0.5])
def test_one_and_two_threads_give_the_same_cracks_and_stresses(wall_shear):
    results = []
    for threads in (1, 2):
        O.reset()
        shrinking_bar(threads=threads, wall_shear=wall_shear)
        O.run(400, True)
        results.append(snapshot())
    one, two = results
    # every sum over a particle's pairs is done in the order of neighbour ids and each
    # particle's force is added once: the two runs are identical bit for bit
    for key in ("pos", "vel", "stress", "crack"):
        assert np.array_equal(two[key], one[key]), (key, relative_difference(two[key], one[key]))
    cracked_one = one["crack"][:, 1] > 0
    cracked_two = two["crack"][:, 1] > 0
    assert cracked_one.sum() > 0
    assert np.array_equal(cracked_one, cracked_two)


def test_keeping_the_pair_list_through_cuts_gives_the_run_that_collects_it_every_step():
    # the engine drops the pairs that full fractures cut from its list instead of
    # collecting the list again: the rows are the same, in the same order, so the run is
    # the same bit for bit as one that collects the list at every step
    results, counts = [], []
    for keep in (False, True):
        O.reset()
        shrinking_bar(threads=2)
        e = stress_engine()
        e.keepPairs = keep
        # steps after one that cut pairs, and those of them that kept the list
        after_cut = kept_after_cut = last_severed = 0
        for _ in range(400):
            severed, collections = e.nSevered, e.nPairCollections
            O.step()
            if severed > last_severed:
                after_cut += 1
                kept_after_cut += e.nPairCollections == collections
            last_severed = severed
        results.append(snapshot())
        counts.append((e.nPairCollections, e.nSevered, after_cut, kept_after_cut))
    every, kept = results
    for key in ("pos", "vel", "stress", "crack"):
        assert np.array_equal(kept[key], every[key]), (key, relative_difference(kept[key], every[key]))
    (c_every, cut_every, _, _), (c_kept, cut_kept, after_cut, kept_after_cut) = counts
    assert c_every == 400 and cut_kept == cut_every > 100  # pairs were cut, the same ones
    # the kept list went through most steps after a cut without a collection
    assert after_cut >= 10 and kept_after_cut >= 0.8 * after_cut, (after_cut, kept_after_cut, c_kept)


def _pair_geometries():
    """{(id1, id2): (rij, distance, support, kernelValue, kernelGradient)} of the real interactions."""
    out = {}
    for i in O.interactions:
        if i.isReal:
            g = i.geom
            geometry = (tuple(g.rij), g.distance, g.support, g.kernelValue, tuple(g.kernelGradient))
            out[(i.id1, i.id2)] = geometry
    return out


def _flying_apart(in_engine, keep=True):
    """A block of soft particles flying apart, then drawn together again (damped): its pairs
    leave the support one after the other, and some are made again."""
    O.reset()
    mat = hs.material(young=1e3, tensileStrength=1e12, cohesion=1e12)
    ids = block(4, 4, 4, 0.002, mat)
    O.engines = hs.engines(damping=0.5)
    for e in O.engines:
        if isinstance(e, w.SphTimeStepper):
            e.dead = True
    O.dt = 1e-4
    stress_engine().geometryInEngine = in_engine
    stress_engine().keepPairs = keep
    for b in ids.values():
        x = np.array(O.bodies[b].state.pos) - 0.004
        O.bodies[b].state.vel = tuple(200.0 * x)  # 0.4 m/s between neighbours, outwards
    counts = []
    for _ in range(150):
        O.step()
        counts.append(sum(1 for i in O.interactions if i.isReal))
    return counts, snapshot(), _pair_geometries()


def test_the_engine_computes_the_pair_geometry_as_ig2_and_law2_and_gives_the_same_run():
    # SphStressEngine computes each pair's geometry from the step's positions and removes
    # the pairs that left the support; Ig2 and Law2 then skip the pairs. With
    # geometryInEngine False they compute it at every step: the same run, bit for bit, with
    # the same interactions and the same values in every SphGeom.
    results = []
    for in_engine in (False, True):
        O.reset()
        shrinking_bar(threads=2)
        e = stress_engine()
        e.geometryInEngine = in_engine
        O.run(400, True)
        results.append((snapshot(), _pair_geometries(), e.nSevered))
        stamps = {i.geom.engineIter for i in O.interactions if i.isReal}
        assert stamps == ({O.iter - 1} if in_engine else {-1}), stamps
        # the same stamp on the interactions, where Ig2 and Law2 read it (Interaction.iterLastSeen,
        # hidden from Python: read by the ABI probe), -2 - (2 iter + 1 if the engine cut the pair)
        seen = _stamps()
        left = -2 - 2 * (O.iter - 1)
        if in_engine:
            assert set(seen) <= {left, left - 1} and seen.count(left) > 1000, sorted(set(seen))
        else:
            assert set(seen) == {-1}  # cleared by Ig2 (YADE leaves it uninitialised)
    (ig2, geom_ig2, cut_ig2), (engine, geom_engine, cut_engine) = results
    for key in ("pos", "vel", "stress", "crack"):
        assert np.array_equal(engine[key], ig2[key]), (key, relative_difference(engine[key], ig2[key]))
    assert cut_engine == cut_ig2 > 100  # pairs were cut, the same ones
    assert geom_engine == geom_ig2 and len(geom_engine) > 1000
    # pairs leaving the support are removed at the same steps, and the run is the same
    (c_ig2, s_ig2, g_ig2), (c_engine, s_engine, g_engine) = (_flying_apart(False), _flying_apart(True))
    assert c_engine == c_ig2, (c_ig2[::10], c_engine[::10])
    assert min(c_engine) < 0.6 * c_engine[0] and c_engine[-1] > 1.2 * min(c_engine), c_engine[::10]
    for key in ("pos", "vel", "stress"):
        assert np.array_equal(s_engine[key], s_ig2[key]), key
    assert g_engine == g_ig2


def _stamps():
    """Interaction.iterLastSeen of each real interaction (read by the ABI probe), in O.interactions' order."""
    probe = w.HmsphProbeEngine
    return [probe.readInteraction(i.id1, i.id2)["iterLastSeen"] for i in O.interactions if i.isReal]


def test_a_stamp_overwritten_or_cleared_in_steps_without_the_engine_leaves_the_run_as_it_was():
    # Ig2 and Law2 leave a pair to SphStressEngine while its interaction carries the engine's
    # stamp of the last iteration. A stamp overwritten between steps (as a collider that uses
    # iterLastSeen would) makes Ig2 and Law2 compute that pair at the next step: the run stays
    # the same bit for bit, and the engine stamps the pair again. After steps without the
    # engine (Ig2 computed every pair and cleared the stamps) it stamps all of them again.
    O.reset()
    shrinking_bar(threads=2)
    O.run(60, True)
    reference = snapshot()
    O.reset()
    shrinking_bar(threads=2)
    O.run(20, True)
    left = -2 - 2 * (O.iter - 1)
    seen = _stamps()
    assert set(seen) <= {left, left - 1} and seen.count(left) > 1000, sorted(set(seen))
    pairs = [(i.id1, i.id2) for i in O.interactions if i.isReal]
    for i, j in pairs[: len(pairs) // 2 : 7]:  # some of the pairs
        assert w.HmsphProbeEngine.setIterLastSeen(i, j, 3)
    O.run(40, True)
    state = snapshot()
    for key in ("pos", "vel", "stress", "crack"):
        assert np.array_equal(state[key], reference[key]), key
    left = -2 - 2 * (O.iter - 1)
    seen = _stamps()
    assert set(seen) <= {left, left - 1} and seen.count(left) > 1000, sorted(set(seen))
    engines = O.engines
    O.engines = [x for x in engines if not isinstance(x, w.SphStressEngine)]
    O.run(2, True)  # the first step leaves the pairs to the engine that ran at the last one
    assert set(_stamps()) == {-1}
    O.engines = engines
    O.step()
    seen = _stamps()
    left = -2 - 2 * (O.iter - 1)
    assert set(seen) <= {left, left - 1} and seen.count(left) > 1000, sorted(set(seen))


def _blocks(materials, steps=12):
    """Blocks of 10 x 10 x 10 particles, one per material, 1 m apart along x, their particles
    moving apart (the artificial viscosity and the hourglass springs act), two threads, a fixed
    time step: positions, velocities and stresses of each block after `steps` steps."""
    O.reset()
    blocks = []
    for n, mat in enumerate(materials):
        if mat is not None:
            blocks.append(block(10, 10, 10, 0.002, mat, origin=(1.0 * n, 0, 0)))
    O.engines = hs.engines(damping=0.0)
    for e in O.engines:
        e.ompThreads = 2
        if isinstance(e, w.SphTimeStepper):
            e.dead = True
    O.dt = 2e-7
    for ids in blocks:
        centre = np.mean([O.bodies[b].state.pos for b in ids.values()], axis=0)
        for b in ids.values():
            x = np.array(O.bodies[b].state.pos) - centre
            O.bodies[b].state.vel = tuple(50.0 * x + 0.01 * np.sin(2e3 * x))  # not affine: springs stretch
    O.run(steps, True)
    out = []
    for ids in blocks:
        s = [O.bodies[b].state for b in sorted(ids.values())]
        out.append(
            {
                "pos": np.array([tuple(x.pos) for x in s]),
                "vel": np.array([tuple(x.vel) for x in s]),
                "stress": np.array([[x.stress[i, j] for i in range(3) for j in range(3)] for x in s]),
            }
        )
    return out, O.interactions.countReal()


def test_pairs_of_different_materials_keep_their_own_constants_in_one_pair_list():
    # SphStressEngine copies each pair's constants (h, kernel, sound speed, W(dx), viscosity,
    # artificial stress exponent, hourglass stiffness) from its SphPhys into its pair list:
    # two blocks of different materials in one scene, their pairs in two chunks of the list
    # (two threads), each move as the block alone does, bit for bit.
    a = hs.material(young=2e6, viscosityAlpha=1.0, hourglassControl=0.05, artificialStressExponent=2.55)
    b = hs.material(young=4e6, viscosityAlpha=0.3, hourglassControl=0.2, artificialStressExponent=4.0)
    (together_a, together_b), pairs = _blocks([a, b])
    assert pairs > 20000  # over 10,000 interactions: the list in two chunks
    (alone_a,), _ = _blocks([a, None])
    (alone_b,), _ = _blocks([None, b])
    for together, alone in ((together_a, alone_a), (together_b, alone_b)):
        for key in ("pos", "vel", "stress"):
            assert np.array_equal(together[key], alone[key]), key
    # and the materials move differently: the test would see a pair given the other's constants
    assert not np.allclose(together_a["vel"], together_b["vel"], rtol=1e-6, atol=0)


def test_pairs_made_while_the_list_is_kept_are_added_to_it_and_give_the_run_that_collects_it():
    # The block drawn together again makes pairs anew. SphStressEngine adds them to its kept
    # list, and their entries to the rows in neighbour order, instead of collecting the list
    # again: the run is the same bit for bit as one that collects the list at every step.
    results = []
    for keep in (False, True):
        counts, snap, geometries = _flying_apart(True, keep)
        e = stress_engine()
        results.append((counts, snap, geometries, e.nPairCollections, e.nPairsAdded))
    (c_every, s_every, g_every, n_every, added_every), (c_kept, s_kept, g_kept, n_kept, added_kept) = results
    assert c_kept == c_every
    for key in ("pos", "vel", "stress"):
        assert np.array_equal(s_kept[key], s_every[key]), key
    assert g_kept == g_every
    # pairs made: at least the rises of the count of real pairs from step to step
    made = sum(max(0, b - a) for a, b in zip(c_every, c_every[1:]))
    assert made > 20, c_every[::10]
    assert n_every == 150 and added_every == 0
    # Collecting the list whenever a pair is made would take at least one collection per
    # step at which the count rose, and one at the first step. Pairs are made here some 30 at
    # a time, more than a row's room (kRowRoom) often: the list is collected then, and the
    # pairs made at the other steps are added.
    rising = sum(1 for a, b in zip(c_every, c_every[1:]) if b > a)
    assert added_kept > 0.2 * made and n_kept < rising, (made, rising, added_kept, n_kept)


def _pair_values():
    """{(id1, id2): (force, hourglass)} of the real interactions."""
    return {(i.id1, i.id2): (tuple(i.phys.force), i.phys.hourglass) for i in O.interactions if i.isReal}


def _held_run(defer, remove_engine=False):
    O.reset()
    shrinking_bar(threads=2)
    stress_engine().deferPairValues = defer
    O.run(300, True)
    # a stretch set from Python, on the pair of the lowest ids that has one
    key = min((i.id1, i.id2) for i in O.interactions if i.isReal and i.phys.hourglass != 0)
    O.interactions[key[0], key[1]].phys.hourglass = 1e-7
    O.run(100, True)
    nSevered = stress_engine().nSevered
    if remove_engine:  # the engine writes what it holds as it goes
        O.engines = [e for e in O.engines if not isinstance(e, w.SphStressEngine)]
    stamps = {i.geom.engineIter for i in O.interactions if i.isReal}
    return snapshot(), _pair_geometries(), _pair_values(), stamps, nSevered


def test_pair_values_held_by_the_engine_read_as_if_written_at_every_step():
    # With deferPairValues SphStressEngine keeps each pair's geometry, force and hourglass
    # stretch in its arrays and writes them to the SphGeom and SphPhys when they are read
    # (here from Python, and once by the engine removed from the scene). What is read, and
    # the run (with pairs cut and a stretch set from Python), is the same bit for bit as
    # with the values written at every step.
    ref_state, ref_geom, ref_values, ref_stamps, ref_cut = _held_run(False)
    assert ref_stamps == {O.iter - 1} and ref_cut > 100
    assert sum(1 for f, e in ref_values.values() if e != 0) > 500
    assert sum(1 for f, e in ref_values.values() if np.linalg.norm(f) > 0) > 0.9 * len(ref_values)
    for remove_engine in (False, True):
        state, geom, values, stamps, cut = _held_run(True, remove_engine)
        for key in ("pos", "vel", "stress", "crack"):
            assert np.array_equal(state[key], ref_state[key]), (key, remove_engine)
        assert cut == ref_cut and stamps == ref_stamps
        assert geom == ref_geom and len(geom) > 1000, remove_engine
        assert values == ref_values, remove_engine


def test_pair_values_read_while_a_run_goes_on_wait_for_its_step():
    # Python reads while O.run() goes on in the background: each read waits for the step
    # that runs (SphPairValues' lock) and gets the values of a whole step.
    shrinking_bar(threads=2)
    O.run(50, True)
    pairs = [i for i in O.interactions if i.isReal][:200]
    O.run(300)
    reads = 0
    while O.running:
        for i in pairs:
            g, ph = i.geom, i.phys
            if g is None or ph is None:  # cut in the meantime
                continue
            distance = g.distance
            assert np.isfinite(distance) and 0 < distance < g.support
            assert np.all(np.isfinite(ph.force))
            reads += 1
    O.wait()
    assert O.iter == 350 and reads > 0
    pairs = [i for i in O.interactions if i.isReal]
    assert len(pairs) > 1000
    for i in pairs:  # after the run: the values of its last step
        assert i.geom.engineIter == O.iter - 1
        assert np.linalg.norm(np.array(i.geom.rij)) == pytest.approx(i.geom.distance, rel=1e-12)


def test_pair_values_held_are_written_after_more_destructions_than_the_log_keeps():
    # The engine writes its held values to the SphGeoms and SphPhys not destroyed since its
    # step, as the destruction log tells. The log keeps about the last million
    # destructions; here 1.2 million SphGeoms are made and dropped from Python between the
    # step and the read (as a step that cuts that many pairs would destroy them): the
    # values read are still those written at every step.
    def run(defer):
        O.reset()
        shrinking_bar(threads=2)
        stress_engine().deferPairValues = defer
        O.run(300, True)

    run(False)
    ref_geom, ref_values = _pair_geometries(), _pair_values()
    run(True)
    for _ in range(1_200_000):
        w.SphGeom()  # made and destroyed: an entry in the log
    geom, values = _pair_geometries(), _pair_values()
    loaded = sum(1 for f, e in values.values() if np.linalg.norm(f) > 0)
    assert len(values) > 1000 and loaded > 0.9 * len(values)
    assert geom == ref_geom
    assert values == ref_values


@pytest.mark.parametrize("suffix", [".xml", ".xml.bz2", ".bin"])
def test_every_class_survives_save_and_load(tmp_path, suffix):
    mat = hs.material(tensileStrength=900.0, kernel="WendlandC2", label="clay")
    ids = block(3, 3, 3, 0.002, mat, boundary=lambda i, j, k: k == 0)
    assert mirror_walls(0.002, ((0, 0, 0.002), (0, 0, 1))) == 9
    O.engines = hs.engines(
        shrinkage=w.SphShrinkageEngine(mode="linear", topShrinkage=-0.03, zTop=0.006),
        extra=[w.SphVtkRecorder(fileName=str(tmp_path / "v-"), iterPeriod=0)],
    )
    O.run(3, True)
    s = O.bodies[ids[(1, 1, 1)]].state
    s.severed = [ids[(0, 0, 0)]]
    s.crackNormal = (0, 1, 0)
    before = {b.id: (b.shape.dict(), b.state.dict()) for b in O.bodies}
    intr = next(i for i in O.interactions if i.isReal)
    geom, phys = intr.geom.dict(), intr.phys.dict()
    engines = [e.dict() for e in O.engines]
    path = str(tmp_path / ("scene" + suffix))
    O.save(path)
    O.reset()
    O.load(path)
    assert (
        O.bodies[0].material.dict()["tensileStrength"] == 900.0
        and O.bodies[0].material.kernel == "WendlandC2"
    )
    for b in O.bodies:
        shape, state = before[b.id]
        assert type(b.shape).__name__ == "SphParticle" and type(b.state).__name__ == "FracturingSphState"
        assert str(b.shape.dict()) == str(shape)
        assert str(b.state.dict()) == str(state)
    again = O.interactions[intr.id1, intr.id2]
    assert geom["engineIter"] == 2 and again.geom.engineIter == -1  # not saved: Ig2 computes the next step's
    geom["engineIter"] = -1
    assert str(again.geom.dict()) == str(geom) and str(again.phys.dict()) == str(phys)
    assert [type(e).__name__ for e in O.engines][3:6] == [
        "SphStressEngine",
        "SphShrinkageEngine",
        "SphTimeStepper",
    ]
    statistics = (
        "nParticles",
        "nCracked",
        "nActiveCracks",
        "nFullyFractured",
        "maxDamage",
        "nPairCollections",
    )  # not saved: of the last step, or since the engine was loaded
    for e, d in list(zip(O.engines, engines))[3:6]:  # the plugin's engines (YADE's own hold object addresses)
        assert {k: v for k, v in e.dict().items() if k not in statistics} == {
            k: v for k, v in d.items() if k not in statistics
        }
    O.run(2, True)  # and it runs on


def test_three_line_yade_script_creates_saves_and_reloads_each_class(tmp_path):
    """Every plugin class created, saved and loaded again by one short `yade -n -x` script."""
    script = tmp_path / "three.py"
    classes = ",".join(PLUGIN_CLASSES)
    script.write_text(
        f"from yade import wrapper; objs=[getattr(wrapper,c)() for c in '{classes}'.split(',')]; "
        "[print(type(o).__name__, o.dict()) for o in objs]\n"
        "import hmsph.scene as hs; O.bodies.append(hs.particle((0,0,0),1e-3,objs[2])); "
        "O.engines=hs.engines(); O.step()\n"
        f"O.save('{tmp_path}/s.xml'); O.load('{tmp_path}/s.xml'); "
        "print('RELOADED', O.iter, type(O.bodies[0].shape).__name__)\n"
    )
    env = dict(os.environ)
    res = subprocess.run(
        ["yade", "-n", "-x", str(script)], capture_output=True, text=True, env=env, timeout=300
    )
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    for c in PLUGIN_CLASSES:
        assert f"\n{c} {{" in res.stdout
    assert "RELOADED 1 SphParticle" in res.stdout
