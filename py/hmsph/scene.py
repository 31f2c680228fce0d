"""Building YADE scenes of fracturing SPH particles (needs YADE with libhmsph.so).

Use inside YADE (``yade script.py``) or after ``import yade`` under Debian's python3::

    import hmsph.scene as hs
    mat = hs.material(hmsph.materials.werribee_clay(80))      # a FracturingSphMat
    ids = hs.add_sample(hmsph.samples.werribee_bar(spacing=2e-3), mat)
    O.engines = hs.engines(damping=0.7, shrinkage=SphShrinkageEngine(finalShrinkage=-0.01, duration=1))

Every function checks its input and raises ValueError naming the parameter.
"""
import math

import numpy as np

from hmsph.framework import checks


def _yade():
    try:
        from yade import O, wrapper
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "hmsph.scene needs YADE: run inside `yade`, or import yade first "
            "(Debian's /usr/bin/python3 with PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py)"
        ) from e
    if not hasattr(wrapper, "SphParticle"):
        raise ImportError(
            "YADE is running without the hmsph plugin (libhmsph.so not found in yade.config.libDir); "
            "install it (cmake --install build) or run through build/yade-hmsph"
        )
    return O, wrapper


def material(props=None, **overrides):
    """A FracturingSphMat from a hmsph.materials.Material (or its as_dict()), with overrides.

    Keyword overrides are FracturingSphMat attribute names (young, poisson, density,
    tensileStrength, cohesion, frictionAngle [rad], fractureEnergyI/II, kernel, ...)."""
    O, w = _yade()
    kw = {}
    if props is not None:
        d = props.as_dict() if hasattr(props, "as_dict") else dict(props)
        names = {
            "young": "young",
            "poisson": "poisson",
            "density": "density",
            "tensile_strength": "tensileStrength",
            "cohesion": "cohesion",
            "G_I": "fractureEnergyI",
            "G_II": "fractureEnergyII",
        }
        for src, dst in names.items():
            if src in d and d[src] is not None:
                kw[dst] = float(d[src])
        if d.get("friction_angle_deg") is not None:
            kw["frictionAngle"] = math.radians(float(d["friction_angle_deg"]))
        if d.get("name"):
            kw["label"] = str(d["name"])
        # a clay defined by its water content: its solids, and the water content its
        # properties belong to (SphMoistureEngine)
        if d.get("gwc") is not None and "density" in kw:
            w0 = float(d["gwc"]) / 100.0
            kw["referenceWaterContent"] = w0
            kw["dryDensity"] = kw["density"] / (1.0 + w0)
            kw["shrinkageCoefficient"] = kw["dryDensity"] / 1000.0
    kw.update(overrides)
    return w.FracturingSphMat(**kw)


# The group mask of virtual particles: bit 0 (YADE's default mask, so they meet the real
# particles) and bit 1, the collider's avoidSelfInteractionMask in :func:`engines`, so that
# the collider pairs no two of them: their pairs are SphStressEngine's own.
VIRTUAL_MASK = 3


def particle(center, spacing, mat, boundary=False):
    """One SPH particle: an SphParticle shape, the material's FracturingSphState, mass rho dx^3.

    A boundary (virtual) particle is fixed (all DOFs blocked), never cracks, and has the
    group mask VIRTUAL_MASK."""
    O, w = _yade()
    dx = checks.positive("spacing", spacing, "m")
    c = [float(x) for x in center]
    if len(c) != 3 or not all(math.isfinite(x) for x in c):
        raise ValueError(f"center must be 3 finite numbers, got {center!r}")
    if not isinstance(mat, w.FracturingSphMat):
        raise ValueError(f"mat must be a FracturingSphMat, got {type(mat).__name__}")
    b = w.Body()
    b.shape = w.SphParticle(spacing=dx, smoothingLength=mat.smoothingRatio * dx, radius=dx / 2)
    b.material = mat
    b.state = mat.newAssocState()
    b.state.pos = b.state.refPos = c
    b.state.mass = mat.density * dx**3
    b.state.rho = mat.density
    b.state.inertia = (1, 1, 1)  # rotations play no part; keeps NewtonIntegrator well-defined
    b.state.effectiveSize = mat.effectiveSizeRatio * mat.smoothingRatio * dx
    b.state.blockedDOFs = "xyzXYZ" if boundary else "XYZ"
    b.state.isBoundary = bool(boundary)
    if boundary:
        b.groupMask = VIRTUAL_MASK
    return b


def add_sample(
    sample,
    mat,
    boundary_material=None,
    shrinkage=None,
    strength=None,
    water_content=None,
    drying_surface=None,
):
    """Appends every particle of a hmsph.samples.Sample to O.bodies; returns their ids
    (same order as sample.positions). Virtual particles get boundary_material (default: mat)
    and mirror the real particle at their reflection in the base (FracturingSphState.mirror).

    shrinkage: optional per-particle final volumetric shrinkage (array of n_real or
    n_particles values) stored in FracturingSphState.finalShrinkage.
    strength: optional per-particle strength factors (n_real or n_particles positive
    values, e.g. hmsph.materials.strength_field) stored in FracturingSphState.strengthFactor.
    water_content: optional gravimetric water content [-] (0.8 = 80 % GWC), one value or
    one per particle / real particle, stored in FracturingSphState.waterContent (default:
    the material's referenceWaterContent).
    drying_surface: None (sealed) or 'top': the top layer of real particles (within half a
    spacing of the highest) gets FracturingSphState.dryingArea = spacing^2, the area it
    evaporates through (SphMoistureEngine)."""
    O, w = _yade()
    pos = np.asarray(sample.positions, dtype=float)
    virt = np.asarray(sample.is_virtual, dtype=bool)
    if pos.ndim != 2 or pos.shape[1] != 3 or len(virt) != len(pos):
        raise ValueError("sample must have positions (N x 3) and is_virtual (N)")
    if shrinkage is not None:
        shrinkage = _per_particle("shrinkage", shrinkage, virt, fill=0.0)
    if strength is not None:
        strength = _per_particle("strength", strength, virt, fill=1.0)
        if not np.all(strength > 0):
            raise ValueError("strength must hold positive factors")
    if drying_surface not in (None, "top"):
        raise ValueError(f"drying_surface must be None or 'top', got {drying_surface!r}")
    if water_content is None:
        water_content = mat.referenceWaterContent
    if np.ndim(water_content) == 0:
        water_content = np.full(len(virt), float(checks.non_negative("water_content", water_content, "-")))
    water_content = _per_particle("water_content", water_content, virt, fill=float(mat.referenceWaterContent))
    if not np.all(water_content >= 0):
        raise ValueError("water_content must be non-negative (a fraction: 0.8 for 80 % GWC)")
    top = np.zeros(len(virt), dtype=bool)
    if drying_surface == "top" and (~virt).any():
        ztop = pos[~virt, 2].max()
        top = ~virt & (pos[:, 2] > ztop - 0.5 * sample.spacing)
    bmat = boundary_material or mat
    bodies = []
    for k, (p, v) in enumerate(zip(pos, virt)):
        b = particle(p, sample.spacing, bmat if v else mat, boundary=v)
        if shrinkage is not None:
            b.state.finalShrinkage = float(shrinkage[k])
        if strength is not None:
            b.state.strengthFactor = float(strength[k])
        b.state.waterContent = float(water_content[k])
        if top[k]:
            b.state.dryingArea = float(sample.spacing) ** 2
        bodies.append(b)
    ids = O.bodies.append(bodies)
    # The base is rigid and rough: each virtual particle takes the stress of the real
    # particle it mirrors across z = 0 (FracturingSphState.mirror).
    for k, m in enumerate(sample.mirror_indices()):
        if m >= 0:
            O.bodies[ids[k]].state.mirror = ids[m]
    return ids


def _per_particle(name, values, virt, fill):
    """values (one per particle, or per real particle) as one per particle, checked finite."""
    values = np.asarray(values, dtype=float)
    if values.shape not in ((len(virt),), ((~virt).sum(),)):
        raise ValueError(
            f"{name} must have one value per particle ({len(virt)}) or per real particle "
            f"({(~virt).sum()}), got shape {values.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{name} must be finite")
    if values.shape[0] != len(virt):
        full = np.full(len(virt), fill)
        full[~virt] = values
        values = full
    return values


def mirror_across(virtual_ids, real_ids, point, normal, spacing, smooth=False):
    """Makes each virtual particle of ``virtual_ids`` mirror (FracturingSphState.mirror)
    the particle of ``real_ids`` at its reflection in the plane through ``point`` with
    normal ``normal`` (within 0.75 ``spacing``; :func:`hmsph.samples.mirror_indices`), for
    walls other than a sample's base (a clamp, a grip, a mould). smooth: the wall is a
    smooth plane of symmetry (FracturingSphState.mirrorReflection = I - 2 n n^T) instead of
    a rough one. Returns how many got a mirror."""
    from hmsph.samples import mirror_indices

    O, w = _yade()
    ids = [int(i) for i in virtual_ids] + [int(i) for i in real_ids]
    pos = np.array([tuple(O.bodies[i].state.pos) for i in ids])
    virt = np.zeros(len(ids), dtype=bool)
    virt[: len(virtual_ids)] = True
    found = 0
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    reflection = np.eye(3) - 2.0 * np.outer(n, n)
    for k, m in enumerate(mirror_indices(pos, virt, point, normal, spacing)):
        if m >= 0:
            O.bodies[ids[k]].state.mirror = ids[m]
            if smooth:
                O.bodies[ids[k]].state.mirrorReflection = [list(row) for row in reflection]
            found += 1
    return found


def engines(
    damping=0.5, shrinkage=None, courant=0.3, extra=(), gravity=(0, 0, 0), verlet=-0.1, moisture=None
):
    """The engine list of an SPH run, in YADE's order:
    ForceResetter, InsertionSortCollider(Bo1_SphParticle_Aabb), InteractionLoop(Ig2, Ip2, Law2),
    SphStressEngine, [shrinkage], [moisture], SphTimeStepper, *extra, NewtonIntegrator(damping).

    moisture: a SphMoistureEngine (drying); with its shrinkage on, leave shrinkage None.

    verlet: the collider's verletDist (negative: a fraction of the smallest radius,
    i.e. of half the spacing). SPH pairs live within 2h, so a small sweep distance keeps
    the collider's candidate pairs (cube of side 4h + 2 verlet) close to the real ones."""
    O, w = _yade()
    damping = checks.in_range("damping", damping, 0, 1)
    e = [
        w.ForceResetter(),
        w.InsertionSortCollider(
            [w.Bo1_SphParticle_Aabb()],
            verletDist=float(verlet),
            avoidSelfInteractionMask=VIRTUAL_MASK & ~1,
            label="collider",
        ),
        w.InteractionLoop(
            [w.Ig2_SphParticle_SphParticle_SphGeom()],
            [w.Ip2_FracturingSphMat_FracturingSphMat_SphPhys()],
            [w.Law2_SphGeom_SphPhys_FracturingSph()],
            label="interactions",
        ),
        w.SphStressEngine(label="sphStress"),
    ]
    if shrinkage is not None:
        e.append(shrinkage)
    if moisture is not None:
        if not isinstance(moisture, w.SphMoistureEngine):
            raise ValueError(f"moisture must be a SphMoistureEngine, got {type(moisture).__name__}")
        e.append(moisture)
    e.append(w.SphTimeStepper(courant=courant, label="sphTimeStepper"))
    e.extend(extra)
    e.append(w.NewtonIntegrator(damping=float(damping), gravity=tuple(gravity), label="newton"))
    return e


def particles():
    """(ids, states) of the SPH particles of the current scene."""
    O, w = _yade()
    ids, states = [], []
    for b in O.bodies:
        if isinstance(b.shape, w.SphParticle):
            ids.append(b.id)
            states.append(b.state)
    return ids, states


def fields(include_boundary=False):
    """Per-particle numpy arrays of the current scene: id, pos, refPos, vel, stress (N x 3 x 3),
    damage, maxDamage, fullFractures, crackActive, crackNormal, opening, isBoundary, shrinkage,
    strengthFactor, and ``dissipated``: the energy the particle's cracks dissipated [J]
    (FracturingSphState.dissipation x crackArea); waterContent [-], dryingArea and
    crackFaceArea [m^2] (drying, SphMoistureEngine)."""
    O, w = _yade()
    out = {
        k: []
        for k in (
            "id",
            "pos",
            "refPos",
            "vel",
            "stress",
            "damage",
            "maxDamage",
            "fullFractures",
            "crackActive",
            "crackNormal",
            "opening",
            "isBoundary",
            "shrinkage",
            "strengthFactor",
            "dissipated",
            "waterContent",
            "dryingArea",
            "crackFaceArea",
        )
    }
    for b in O.bodies:
        if not isinstance(b.shape, w.SphParticle):
            continue
        s = b.state
        if s.isBoundary and not include_boundary:
            continue
        out["id"].append(b.id)
        out["pos"].append(tuple(s.pos))
        out["refPos"].append(tuple(s.refPos))
        out["vel"].append(tuple(s.vel))
        m = s.stress
        out["stress"].append([[m[i, j] for j in range(3)] for i in range(3)])
        out["damage"].append(s.damage)
        out["maxDamage"].append(s.maxDamage)
        out["fullFractures"].append(s.fullFractures)
        out["crackActive"].append(s.crackActive)
        out["crackNormal"].append(tuple(s.crackNormal))
        out["opening"].append(s.crackOpening)
        out["isBoundary"].append(s.isBoundary)
        out["shrinkage"].append(s.shrinkage)
        out["strengthFactor"].append(s.strengthFactor)
        out["dissipated"].append(s.dissipation * s.crackArea)
        out["waterContent"].append(s.waterContent)
        out["dryingArea"].append(s.dryingArea)
        out["crackFaceArea"].append(s.crackFaceArea)
    return {k: np.asarray(v) for k, v in out.items()}
