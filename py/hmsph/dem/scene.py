"""The bonded-sphere scene: particle centres of the bar and its fixed base (numpy),
and the YADE scene built and bonded from them (JCFpm)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hmsph.framework import callbacks, checks

from .calibration import Calibration
from .defaults import DEFAULTS

#: Bond strength given to the bonds of the fixed base (N): never reached.
RIGID_BOND_FORCE = 1e20

#: Group masks of the free and fixed spheres, and the collider's self-interaction mask
#: that keeps the fixed spheres from interacting with each other.
_REAL_MASK, _BASE_MASK, _AVOID_MASK = 1, 3, 2

#: Largest tolerated number of particles (lengths are in metres: 0.25, not 250).
MAX_PARTICLES = 2_000_000


@dataclass(frozen=True, eq=False)
class BarLayout:
    """Particle centres of a bonded bar and its fixed base [m].

    Attributes:
        positions: (n, 3) real (free) sphere centres, the SPH lattice's real particles
            (:func:`hmsph.samples.werribee_bar`), base at z = 0.
        base_positions: (nx*ny, 3) fixed spheres, one under each bottom real sphere
            (z = -dx/2).
        spacing: dx [m]; dims: {"length", "width", "thickness"} [m];
        grid: (nx, ny, nz); footprint: (xmin, xmax, ymin, ymax) of the real cells.
        layer: (n,) layer index of each real sphere, 0 (bottom) .. nz-1 (top).
    """

    positions: np.ndarray
    base_positions: np.ndarray
    spacing: float
    dims: dict
    grid: tuple
    footprint: tuple
    layer: np.ndarray

    @property
    def n_real(self) -> int:
        return int(len(self.positions))

    @property
    def n_fixed(self) -> int:
        return int(len(self.base_positions))

    def sample_summary(self) -> dict:
        """The ``sample`` entry of the summary."""
        return {
            "kind": "bar",
            "dims_m": {k: float(v) for k, v in self.dims.items()},
            "spacing_m": float(self.spacing),
            "grid": [int(n) for n in self.grid],
            "footprint_m": [float(v) for v in self.footprint],
            "n_real": self.n_real,
            "n_fixed": self.n_fixed,
            "base": (
                "one layer of fixed spheres under the bar, bonds unbreakable" if self.n_fixed else "none"
            ),
            "free_faces": "sides and top" if self.n_fixed else "all",
        }


def bar_layout(
    thickness: float = DEFAULTS["thickness"],
    spacing: float = DEFAULTS["spacing"],
    *,
    length: float = DEFAULTS["length"],
    width: float = DEFAULTS["width"],
    base: bool = True,
    max_particles: int = MAX_PARTICLES,
) -> BarLayout:
    """The bar L x b x h on the SPH lattice (same real centres, same counts).

    Args:
        thickness, spacing, length, width: [m].
        base: add one layer of fixed spheres under the bar (False for a free block).
        max_particles: refuse larger layouts.

    Raises:
        ValueError: a non-positive or non-finite dimension or spacing, a spacing
            larger than a dimension, or too many particles (the message names the
            parameter).
    """
    from hmsph import samples

    h = checks.positive("thickness", thickness, "m")
    dx = checks.positive("spacing", spacing, "m")
    L = checks.positive("length", length, "m")
    b = checks.positive("width", width, "m")
    for name, value in (("thickness", h), ("width", b), ("length", L)):
        if dx > value * (1 + 1e-12):
            raise ValueError(
                f"spacing={dx!r} m is larger than {name}={value!r} m: "
                f"the bar needs at least one particle across its {name}"
            )
    n = samples.grid_count(L, dx) * samples.grid_count(b, dx) * (samples.grid_count(h, dx) + 1)
    if n > max_particles:
        raise ValueError(
            f"the bar would have {n:,} spheres, more than max_particles="
            f"{max_particles:,}; spacing={dx!r} m: lengths are in metres"
        )
    s = samples.werribee_bar(length=L, width=b, thickness=h, spacing=dx, max_particles=max(n, 1) * 10)
    real = s.real_positions.copy()
    layer = s.layer[~s.is_virtual].copy()
    bottom = real[layer == 0]
    base_pos = bottom - np.array([0.0, 0.0, dx]) if base else np.zeros((0, 3))
    return BarLayout(
        positions=real,
        base_positions=base_pos,
        spacing=dx,
        dims=dict(s.dims),
        grid=(s.nx, s.ny, s.nz),
        footprint=tuple(s.footprint),
        layer=layer,
    )


# ------------------------------------------------------------------------- scene


def _yade():
    try:
        import yade  # noqa: F401
        from yade import O, utils, wrapper
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "hmsph.dem needs YADE: run inside `yade`, or import yade first "
            "(Debian's /usr/bin/python3 with "
            "PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py)"
        ) from e
    return O, utils, wrapper


@dataclass(eq=False)
class DemScene:
    """Handle on a bonded-sphere scene built by :func:`build_bar` / :func:`build_block`.

    Attributes:
        layout: the :class:`BarLayout`; calib: the :class:`Calibration`.
        ids: (n,) body ids of the real spheres (same order as ``layout.positions``).
        base_ids: (m,) body ids of the fixed base spheres.
        ref_positions: (n, 3) initial centres of the real spheres [m].
        n_bonds: bonds created (real-real); n_base_bonds: bonds to the base.
        law: the ``Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM`` engine.
        newton, collider, interactions: the other engines.
        parameters: the options the scene was built with.
    """

    layout: BarLayout
    calib: Calibration
    ids: np.ndarray
    base_ids: np.ndarray
    ref_positions: np.ndarray
    n_bonds: int = 0
    n_base_bonds: int = 0
    law: object = None
    newton: object = None
    collider: object = None
    interactions: object = None
    parameters: dict = field(default_factory=dict)

    def broken_bonds(self) -> int:
        """Bonds broken so far (tension + shear), from the law's counters."""
        return int(self.law.nbTensCracks + self.law.nbShearCracks)


def _bond_factors(pairs, scatter, seed):
    """Strength factors of the bonds, reproducible: drawn in the order of the sorted
    (id1, id2) pairs from a normal distribution of mean 1 and std ``scatter``,
    truncated to +-3 std (and at least 0.05)."""
    if scatter == 0 or len(pairs) == 0:
        return np.ones(len(pairs))
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    rng = np.random.default_rng(int(seed))
    draws = np.clip(rng.standard_normal(len(pairs)), -3.0, 3.0)
    f = np.empty(len(pairs))
    f[order] = np.maximum(1.0 + scatter * draws, 0.05)
    return f


def _engines(w, damping, threads):
    omp = int(threads) if threads else -1
    collider = w.InsertionSortCollider(
        [w.Bo1_Sphere_Aabb(aabbEnlargeFactor=1.05, label="demBo1")], label="demCollider"
    )
    collider.avoidSelfInteractionMask = _AVOID_MASK
    loop = w.InteractionLoop(
        [w.Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.05, label="demIg2")],
        [w.Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1, label="demIp2")],
        [w.Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM(label="demLaw")],
        label="demInteractions",
    )
    loop.ompThreads = omp
    collider.ompThreads = omp
    newton = w.NewtonIntegrator(damping=float(damping), gravity=(0, 0, 0), label="demNewton")
    newton.ompThreads = omp
    return [w.ForceResetter(), collider, loop, newton], collider, loop, newton


def _build(layout, calib, *, scatter, seed, damping, new_contacts, threads):
    """The steps of :func:`build_bar` / :func:`build_block`: checks, spheres, engines,
    the bonding step, the bonds' strengths."""
    O, utils, w = _yade()
    scatter = checks.in_range("scatter", scatter, 0, 1, high_open=False)
    damping = checks.in_range("damping", damping, 0, 1)
    if threads is not None:
        checks.integer("threads", threads, 1)
    if abs(calib.spacing - layout.spacing) > 1e-12 * layout.spacing:
        raise ValueError(
            f"calib.spacing={calib.spacing!r} differs from layout.spacing=" f"{layout.spacing!r}"
        )
    if len(O.bodies):
        raise ValueError("the scene is not empty: call O.reset() first")
    ids, base_ids = _spheres(layout, calib)
    engines, collider, loop, newton = _engines(w, damping, threads)
    O.engines = engines
    O.dt = calib.timestep
    _bonding_step(collider, loop, new_contacts)
    n_bonds, n_base_bonds = _bond_strengths(calib, base_ids, scatter, seed)
    return DemScene(
        layout=layout,
        calib=calib,
        ids=ids,
        base_ids=base_ids,
        ref_positions=np.asarray(layout.positions, dtype=float).copy(),
        n_bonds=n_bonds,
        n_base_bonds=n_base_bonds,
        law=loop.lawDispatcher.functors[0],
        newton=newton,
        collider=collider,
        interactions=loop,
        parameters={
            "scatter": scatter,
            "seed": int(seed),
            "damping": damping,
            "new_contacts": bool(new_contacts),
            "threads": None if threads is None else int(threads),
        },
    )


def _spheres(layout, calib):
    """The JCFpmMat of ``calib`` and the spheres of radius dx/2: free ones at
    ``layout.positions``, fixed ones at ``layout.base_positions``. Returns their ids."""
    O, utils, w = _yade()
    mat = w.JCFpmMat(
        young=calib.jcfpm_young,
        poisson=calib.jcfpm_poisson,
        frictionAngle=math.radians(calib.friction_angle_deg),
        residualFrictionAngle=math.radians(calib.residual_friction_angle_deg),
        density=calib.jcfpm_density,
        tensileStrength=calib.jcfpm_tensile_strength,
        cohesion=calib.jcfpm_cohesion,
        label="clay",
    )
    O.materials.append(mat)
    R = calib.radius
    # Group masks: real spheres 1, base spheres 3, collider.avoidSelfInteractionMask 2:
    # real-real and real-base pairs interact, base-base pairs never do.
    real = [utils.sphere(tuple(map(float, p)), R, material=mat, mask=_REAL_MASK) for p in layout.positions]
    ids = np.asarray(O.bodies.append(real), dtype=np.int64)
    base = [
        utils.sphere(tuple(map(float, p)), R, material=mat, fixed=True, mask=_BASE_MASK)
        for p in layout.base_positions
    ]
    base_ids = np.asarray(O.bodies.append(base) if base else [], dtype=np.int64)
    return ids, base_ids


def _bonding_step(collider, loop, new_contacts):
    """One step that bonds the touching neighbours, then contact detection back to
    touching spheres only (and the collider off unless ``new_contacts``)."""
    O, _, _ = _yade()
    # Bonding step: contacts of touching neighbours found with a 5 % detection margin
    # (axis neighbours at dx; the next, face-diagonal, at 1.41 dx are left out) become
    # JCFpm bonds (cohesiveTresholdIteration=1: only at iteration 0).
    O.step()
    loop.geomDispatcher.functors[0].interactionDetectionFactor = 1.0
    collider.boundDispatcher.functors[0].aabbEnlargeFactor = -1.0
    O.interactions.eraseNonReal()
    if not new_contacts:
        collider.dead = True


def _bond_strengths(calib, base_ids, scatter, seed):
    """The bonds' strengths: FnMax = sigma_t dx^2 f, FsMax = C dx^2 f with the
    reproducible factors f of :func:`_bond_factors`; bonds to the base unbreakable.
    Returns (bonds between free spheres, bonds to the base)."""
    O, _, _ = _yade()
    is_base = np.zeros(len(O.bodies), dtype=bool)
    is_base[base_ids] = True
    pairs, phys = [], []
    for i in O.interactions:
        if not i.isReal:
            continue
        pairs.append((min(i.id1, i.id2), max(i.id1, i.id2)))
        phys.append(i.phys)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    base_bond = is_base[pairs[:, 0]] | is_base[pairs[:, 1]] if len(pairs) else np.zeros(0, bool)
    f = _bond_factors(pairs[~base_bond], scatter, seed)
    k = 0
    # JCFpm takes FnMax = sig pi min(R)^2; with equal radii this is the calibrated force
    # already, set again here so that the scatter applies to both.
    for ph, bb in zip(phys, base_bond):
        if bb:  # the base holds (sandpaper): the bar may crack above it, never come off
            ph.FnMax = ph.FsMax = RIGID_BOND_FORCE
        else:
            ph.FnMax = calib.bond_tensile_force * f[k]
            ph.FsMax = calib.bond_shear_force * f[k]
            k += 1
    return int((~base_bond).sum()), int(base_bond.sum())


def build_bar(
    layout: BarLayout,
    calib: Calibration,
    *,
    scatter: float = DEFAULTS["scatter"],
    seed: int = DEFAULTS["seed"],
    damping: float = DEFAULTS["damping"],
    new_contacts: bool = DEFAULTS["new_contacts"],
    threads=None,
) -> DemScene:
    """Build the bonded bar in the current (empty) YADE scene and bond it.

    Spheres of radius dx/2 at ``layout.positions`` (free) and ``layout.base_positions``
    (fixed), one JCFpmMat from ``calib``, engines ForceResetter, InsertionSortCollider,
    InteractionLoop(Ig2_Sphere_Sphere_ScGeom, Ip2_JCFpmMat_JCFpmMat_JCFpmPhys,
    Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM), NewtonIntegrator(damping), a
    fixed time step ``calib.timestep``, no gravity. One step is run to create the bonds
    (the six axis neighbours of each sphere); then

    - each bond gets FnMax = sigma_t dx^2 x f and FsMax = C dx^2 x f, f a reproducible
      strength factor (mean 1, std ``scatter``, seeded);
    - bonds to the base are made unbreakable (the bar is glued to a rough base);
    - unless ``new_contacts``, the collider is switched off: drying only separates
      particles, and JCFpm's per-contact cost is what matters (doc/dem.md).

    Raises:
        ValueError: bad parameters, or the scene is not empty.
    """
    if not isinstance(layout, BarLayout):
        raise ValueError(f"layout must be a BarLayout (from bar_layout), got {type(layout).__name__}")
    if not isinstance(calib, Calibration):
        raise ValueError(f"calib must be a Calibration (from calibrate), got {type(calib).__name__}")
    return _build(
        layout, calib, scatter=scatter, seed=seed, damping=damping, new_contacts=new_contacts, threads=threads
    )


def build_block(
    cells,
    calib: Calibration,
    *,
    scatter: float = 0.0,
    seed: int = 1,
    damping: float = DEFAULTS["damping"],
    threads=None,
) -> DemScene:
    """A free bonded block of nx x ny x nz spheres (no base), e.g. for the tension
    test. ``cells`` = (nx, ny, nz), each >= 1."""
    try:
        nx, ny, nz = (int(c) for c in cells)
    except (TypeError, ValueError):
        raise ValueError(f"cells must be three integers (nx, ny, nz), got {cells!r}") from None
    if min(nx, ny, nz) < 1:
        raise ValueError(f"cells must be >= 1 each, got {cells!r}")
    dx = calib.spacing
    layout = bar_layout(nz * dx, dx, length=nx * dx, width=ny * dx, base=False)
    return _build(
        layout, calib, scatter=scatter, seed=seed, damping=damping, new_contacts=False, threads=threads
    )


def run_with(name: str, callback, n_steps: int, every: int = 1) -> None:
    """Run ``n_steps`` steps (blocking) with a PyRunner ``name`` that calls
    ``callback`` every ``every`` iterations, placed before the NewtonIntegrator (the
    last engine: the callback acts between the force evaluation and the motion).
    The PyRunner and its callback are removed afterwards, also when the run fails."""
    O, _, w = _yade()
    runner = w.PyRunner(command=callbacks.register(name, callback), iterPeriod=int(every), label=name)
    engines = list(O.engines)
    engines.insert(len(engines) - 1, runner)
    O.engines = engines
    try:
        O.run(int(n_steps), True)
    finally:
        callbacks.unregister(name)
        O.engines = [e for e in O.engines if getattr(e, "label", "") != name]
