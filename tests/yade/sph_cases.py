"""Small SPH scenes shared by the YADE-level tests."""

import numpy as np
from yade import O, wrapper as w

import hmsph.scene as hs


# The options of a tiny bar of hmsph.runs: 12 x 4 x 3 real particles + 18 x 10 x 3
# virtual; about 300 steps.
TINY_BAR = dict(
    length=0.024,
    width=0.008,
    thickness=0.006,
    spacing=0.002,
    shrinkage=-0.05,
    duration=0.025,
    vtk_frames=4,
    progress_period=1000.0,
)


def elastic_material(young=1e6, poisson=0.3, density=1500.0, **kw):
    """A FracturingSphMat that never cracks in the tests that use it."""
    kw.setdefault("tensileStrength", 1e12)
    kw.setdefault("cohesion", 1e12)
    return hs.material(young=young, poisson=poisson, density=density, **kw)


def block(
    nx, ny, nz, dx, mat, boundary=lambda i, j, k: False, origin=(0.0, 0.0, 0.0), skip=lambda i, j, k: False
):
    """A lattice block of particles at cell centres; returns {(i, j, k): id}."""
    ids = {}
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                if skip(i, j, k):
                    continue
                p = (origin[0] + (i + 0.5) * dx, origin[1] + (j + 0.5) * dx, origin[2] + (k + 0.5) * dx)
                ids[(i, j, k)] = O.bodies.append(hs.particle(p, dx, mat, boundary=boundary(i, j, k)))
    return ids


def bar_with_grips(n, section, dx, mat, grip=3, skip=lambda i, j, k: False):
    """A bar of n x section x section real particles along x, with `grip` layers of
    virtual particles at each end, which mirror the bar's end layers (rigid grips).
    Returns (ids, left grip ids, right grip ids)."""
    ids = block(
        n + 2 * grip,
        section,
        section,
        dx,
        mat,
        boundary=lambda i, j, k: i < grip or i >= n + grip,
        origin=(-grip * dx, 0, 0),
        skip=skip,
    )
    left = [b for (i, j, k), b in ids.items() if i < grip]
    right = [b for (i, j, k), b in ids.items() if i >= n + grip]
    # the grips are rigid, rough walls at x = 0 and x = n dx
    mirror_walls(dx, ((0, 0, 0), (1, 0, 0)), ((n * dx, 0, 0), (-1, 0, 0)))
    return ids, left, right


def real_states():
    return [b.state for b in O.bodies if isinstance(b.shape, w.SphParticle) and not b.state.isBoundary]


def stress_engine():
    return next(e for e in O.engines if isinstance(e, w.SphStressEngine))


def total_dissipation():
    """Energy dissipated by all cracks [J]."""
    return sum(s.dissipation * s.crackArea for s in real_states())


def force_balance():
    """(|sum of forces|, sum of |forces|) over all bodies after the last step."""
    total = np.zeros(3)
    magnitude = 0.0
    for b in O.bodies:
        f = np.array(O.forces.f(b.id))
        total += f
        magnitude += np.linalg.norm(f)
    return float(np.linalg.norm(total)), magnitude


def snapshot():
    """Positions, velocities, stresses and crack state of every SPH particle, as arrays."""
    pos, vel, stress, dmg = [], [], [], []
    for b in O.bodies:
        if not isinstance(b.shape, w.SphParticle):
            continue
        s = b.state
        pos.append(tuple(s.pos))
        vel.append(tuple(s.vel))
        stress.append([s.stress[i, j] for i in range(3) for j in range(3)])
        dmg.append((s.damage, s.maxDamage, s.fullFractures, float(s.crackActive)))
    return {k: np.array(v) for k, v in dict(pos=pos, vel=vel, stress=stress, crack=dmg).items()}


def relative_difference(a, b):
    scale = max(np.abs(b).max(), 1e-300)
    return float(np.abs(a - b).max() / scale)


def mirror_walls(dx, *planes):
    """Makes the virtual particles behind each wall plane (point, inward normal) mirror the
    real particles across it (FracturingSphState.mirror: a rigid, rough wall). Returns the
    number of virtual particles that got a mirror."""
    real = [b.id for b in O.bodies if isinstance(b.shape, w.SphParticle) and not b.state.isBoundary]
    found = 0
    for point, normal in planes:
        p, n = np.asarray(point, float), np.asarray(normal, float)
        behind = [
            b.id
            for b in O.bodies
            if isinstance(b.shape, w.SphParticle)
            and b.state.isBoundary
            and (np.array(b.state.pos) - p) @ n < 0
        ]
        found += hs.mirror_across(behind, real, p, n, dx)
    return found
