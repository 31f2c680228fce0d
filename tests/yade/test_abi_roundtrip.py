"""Round trips through every YADE member hmsph's declarations read or write.

Each field is set from Python, read in C++ by the probe plugin (through
pkg/hmsph/yade/ at its declared offset), changed in C++, and read back in Python.
One wrong offset or type in the declarations breaks one of these equalities."""
import pytest
from yade import O, utils, wrapper
from yade.wrapper import (
    FrictMat,
    ForceResetter,
    InsertionSortCollider,
    Bo1_Sphere_Aabb,
    InteractionLoop,
    Ig2_Sphere_Sphere_ScGeom,
    Ip2_FrictMat_FrictMat_FrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack,
    NewtonIntegrator,
    PyRunner,
    SpatialQuickSortCollider,
)
from yade.minieigenHP import Vector3

Probe = wrapper.HmsphProbeEngine


def two_spheres():
    mat = O.materials.append(FrictMat(young=1e7, poisson=0.3, frictionAngle=0.4, density=2000, label="m"))
    ids = [
        O.bodies.append(utils.sphere((0, 0, 0), 0.1, material=mat)),
        O.bodies.append(utils.sphere((0.19, 0, 0), 0.1, material=mat)),
    ]
    probe = Probe(label="probe")
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()]),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom()],
            [Ip2_FrictMat_FrictMat_FrictPhys()],
            [Law2_ScGeom_FrictPhys_CundallStrack()],
        ),
        probe,
        NewtonIntegrator(damping=0.2),
    ]
    O.dt = 1e-6
    return ids, probe


def close(a, b):
    return all(abs(x - y) < 1e-12 * max(1.0, abs(y)) for x, y in zip(a, b))


def test_state_fields_round_trip():
    (i, j), _ = two_spheres()
    s = O.bodies[i].state
    s.pos, s.vel, s.mass = Vector3(1, 2, 3), Vector3(-4, 5, -6), 7.5
    s.angVel, s.angMom, s.inertia = Vector3(0.1, 0.2, 0.3), Vector3(3, 2, 1), Vector3(8, 9, 10)
    s.refPos, s.blockedDOFs, s.isDamped, s.densityScaling = Vector3(-1, -2, -3), "xZ", False, 2.5
    seen = Probe.readBody(i)
    assert close(seen["pos"], (1, 2, 3)) and close(seen["se3pos"], (1, 2, 3))
    assert close(seen["vel"], (-4, 5, -6))
    assert seen["mass"] == 7.5
    assert close(seen["angVel"], (0.1, 0.2, 0.3)) and close(seen["angMom"], (3, 2, 1))
    assert close(seen["inertia"], (8, 9, 10)) and close(seen["refPos"], (-1, -2, -3))
    assert seen["blockedDOFs"] == 1 | 32  # x and Z
    assert seen["isDamped"] is False and seen["densityScaling"] == 2.5
    assert seen["stateClass"] == "State" and seen["stateIndex"] == s.dispIndex == -1  # the family's top class
    assert seen["oriW"] == pytest.approx(1.0)

    Probe.writeBody(
        i, Vector3(0.5, 0.25, 0.125), Vector3(9, 8, 7), 3.25, 7, 0.3, 2e6, 0.6, Vector3(0.1, 0.2, 0.3)
    )
    assert tuple(s.pos) == (0.5, 0.25, 0.125)
    assert tuple(s.vel) == (9, 8, 7) and tuple(s.angVel) == (18, 16, 14)
    assert s.mass == 3.25 and tuple(s.inertia) == (3.25, 6.5, 9.75)
    assert tuple(s.refPos) == (0.25, 0.125, 0.0625)
    assert s.blockedDOFs == "xyz"
    assert s.isDamped is True
    axis, angle = s.ori.toAxisAngle()
    assert angle == pytest.approx(0.5) and tuple(axis) == pytest.approx((0, 0, 1))


def test_body_shape_material_round_trip():
    (i, j), _ = two_spheres()
    b = O.bodies[i]
    b.shape.color, b.shape.wire, b.shape.radius = Vector3(0.2, 0.4, 0.6), False, 0.11
    b.groupMask = 3
    seen = Probe.readBody(i)
    assert seen["id"] == i and seen["groupMask"] == 3 and seen["clumpId"] == -1
    assert seen["isBounded"] is True and seen["isDynamic"] is True
    assert seen["shapeClass"] == "Sphere" and seen["radius"] == 0.11
    assert close(seen["color"], (0.2, 0.4, 0.6)) and seen["wire"] is False and seen["highlight"] is False
    assert seen["materialClass"] == "FrictMat" and seen["materialId"] == 0 and seen["materialLabel"] == "m"
    assert (
        seen["density"] == 2000
        and seen["young"] == 1e7
        and seen["poisson"] == 0.3
        and seen["frictionAngle"] == 0.4
    )
    assert seen["iterBorn"] == b.iterBorn and seen["timeBorn"] == b.timeBorn

    Probe.writeBody(i, b.state.pos, b.state.vel, 1.0, 0, 0.42, 5e6, 0.25, Vector3(1, 0, 0))
    assert b.shape.radius == 0.42 and tuple(b.shape.color) == (1, 0, 0)
    assert b.shape.wire is True and b.shape.highlight is True
    assert b.mat.young == 5e6 and b.mat.poisson == 5e6 / 1e9 and b.mat.frictionAngle == 0.25
    assert b.mat.density == 1e7 and b.mat.label == "written-in-c++"
    assert b.groupMask == 5


def test_bound_interaction_and_force_round_trip():
    (i, j), probe = two_spheres()
    O.run(2, True)
    seen = Probe.readBody(i)
    assert seen["boundClass"] == "Aabb" and seen["hasBoundFunctor"] is True
    assert close(seen["boundMin"], tuple(O.bodies[i].bound.min)) and close(
        seen["boundMax"], tuple(O.bodies[i].bound.max)
    )
    assert seen["nIntrs"] == 1 and seen["partners"] == [j]
    intr = O.interactions[i, j]
    got = Probe.readInteraction(i, j)
    assert (got["id1"], got["id2"]) == (intr.id1, intr.id2)
    assert got["isReal"] is True and got["isActive"] is True
    assert got["iterMadeReal"] == intr.iterMadeReal and got["iterBorn"] == intr.iterBorn
    assert got["geomClass"] == "ScGeom" and got["physClass"] == "FrictPhys"
    assert tuple(got["cellDist"]) == (0, 0, 0)
    assert Probe.readInteraction(i, 99 if len(O.bodies) < 99 else 0) == {}

    # forces: added in C++, read in Python; added in Python, read in C++
    O.forces.reset()
    Probe.addForce(j, Vector3(1.5, -2, 3), Vector3(0, 0, 4))
    assert tuple(O.forces.f(j)) == (1.5, -2, 3) and tuple(O.forces.t(j)) == (0, 0, 4)
    O.forces.addF(i, Vector3(-7, 0, 0.5))
    assert tuple(Probe.getForce(i)) == (-7, 0, 0.5)


def test_geom_exists_is_the_flag_interaction_loop_reads():
    # apart, bounds overlapping: a candidate that InteractionLoop has dispatched, not real
    (i, j), _ = two_spheres()
    O.bodies[j].state.pos = (0.23, 0, 0)
    O.bodies[j].state.blockedDOFs = O.bodies[i].state.blockedDOFs = "xyzXYZ"
    O.run(2, True)
    got = Probe.readInteraction(i, j)
    assert got["isReal"] is False and got["geomExists"] is True and got["hasGeomFunctor"] is True
    # flag cleared from C++: InteractionLoop passes the pair by even once the spheres overlap
    assert Probe.setGeomExists(i, j, False) is True
    O.bodies[j].state.pos = (0.19, 0, 0)
    O.run(3, True)
    assert O.interactions[i, j].isReal is False and Probe.readInteraction(i, j)["geomExists"] is False
    # flag set again: the next step makes the contact real
    Probe.setGeomExists(i, j, True)
    O.run(1, True)
    assert O.interactions[i, j].isReal is True
    assert Probe.setGeomExists(i, 99 if len(O.bodies) < 99 else 0, True) is False


def test_iter_last_seen_is_the_stamp_yades_colliders_and_interaction_loop_use():
    # SpatialQuickSortCollider stamps every pair whose bounds overlap with the iteration, and
    # InteractionLoop passes by a candidate that is not real and was not stamped at this one.
    (i, j), _ = two_spheres()
    O.bodies[j].state.pos = (0.23, 0, 0)  # apart, bounds overlapping: a candidate, not real
    O.bodies[j].state.blockedDOFs = O.bodies[i].state.blockedDOFs = "xyzXYZ"
    collider = SpatialQuickSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5)])
    O.engines = O.engines[:1] + [collider] + O.engines[2:]
    O.run(5, True)
    assert O.interactions.has(i, j) and not O.interactions[i, j].isReal
    assert Probe.readInteraction(i, j)["iterLastSeen"] == 4  # read at the declared offset
    # written at the declared offset after the collider: InteractionLoop passes the pair by
    # even once the spheres overlap
    stamp = "import yade.wrapper; yade.wrapper.HmsphProbeEngine.setIterLastSeen(%d, %d, 3)" % (i, j)
    runner = PyRunner(iterPeriod=1, command=stamp)
    O.engines = O.engines[:2] + [runner] + O.engines[2:]
    O.bodies[j].state.pos = (0.19, 0, 0)
    O.run(2, True)
    assert not O.interactions[i, j].isReal and Probe.readInteraction(i, j)["iterLastSeen"] == 3
    runner.dead = True  # stamped by the collider alone: the contact is made
    O.run(1, True)
    assert O.interactions[i, j].isReal and Probe.readInteraction(i, j)["iterLastSeen"] == 7
    assert Probe.setIterLastSeen(i, 99 if len(O.bodies) < 99 else 0, 1) is False


def test_scene_and_engine_round_trip():
    (i, j), probe = two_spheres()
    O.dt, O.trackEnergy = 2.5e-6, True
    O.tags["hmsph"] = "abi"
    O.run(3, True)
    O.stopAtIter = 1234  # after run(), which sets it
    seen = Probe.readScene()
    assert seen["dt"] == 2.5e-6 and seen["iter"] == 3 and seen["time"] == pytest.approx(3 * 2.5e-6, rel=1e-12)
    assert seen["stopAtIter"] == 1234 and seen["trackEnergy"] is True and seen["isPeriodic"] is False
    assert seen["nBodies"] == 2 and seen["bodiesSize"] == 2
    assert seen["nInteractions"] == len(O.interactions) == seen["nLinIntrs"]
    assert seen["nEngines"] == 5 and seen["engineLabels"][3] == "probe"
    assert seen["nMaterials"] == 1 and "hmsph=abi" in seen["tags"]
    Probe.writeScene(4e-6, 77, False)
    assert O.dt == 4e-6 and O.stopAtIter == 77 and O.trackEnergy is False

    probe.ompThreads = 2
    e = Probe.readEngine(probe)
    assert e["label"] == "probe" and e["dead"] is False and e["ompThreads"] == 2
    assert e["className"] == "HmsphProbeEngine" and e["hasScene"] is True
    Probe.writeEngine(probe, "renamed", True, 1)
    assert probe.label == "renamed" and probe.dead is True and probe.ompThreads == 1
    actions = probe.actions
    O.run(2, True)
    assert probe.actions == actions  # a dead engine does not run
    assert Probe.readEngine(O.engines[2])["className"] == "InteractionLoop"


def test_class_factory_knows_the_plugin_classes():
    names = Probe.pluginClasses()
    for cls in ("HmsphProbeEngine", "HmsphProbeShape", "Sphere", "FrictMat"):
        assert cls in names


def test_class_index_of_a_plugin_shape():
    s = wrapper.HmsphProbeShape(radius=0.2)
    own, parent, grandparent = s.classIndices()
    assert parent == wrapper.Sphere().dispIndex and grandparent == -1
    assert own not in (parent, -1)
    assert s.dispHierarchy() == ["HmsphProbeShape", "Sphere", "Shape"]
