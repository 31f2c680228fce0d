"""Spring stiffnesses, bond strengths, density and time step of the bonded lattice
from a clay's properties and the spacing (pure Python; doc/dem.md section 2)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from hmsph.framework import checks

from .defaults import DEFAULTS


@dataclass(frozen=True)
class Calibration:
    """Spring and bond parameters of the bonded simple-cubic lattice (doc/dem.md).

    All in SI units. The lattice has spheres of radius R = dx/2 touching their six
    axis neighbours; each bond stands for a cell face of area dx^2.

    Attributes:
        spacing: dx [m]; radius: R = dx/2 [m].
        young, poisson, tensile_strength, cohesion, G_I, density: of the clay.
        friction_angle_deg, residual_friction_angle_deg: Mohr-Coulomb angles [deg].
        modulus: "biaxial" or "young" (what the lattice modulus matches).
        lattice_modulus: E_lat = kn/dx, the lattice's Young's modulus along an axis;
            E/(1-nu) for "biaxial", E for "young" [Pa]. The lattice's Poisson ratio
            along the axes is 0.
        lattice_shear_modulus: G_lat = ks/(2 dx), set to the clay's G = E/(2(1+nu)).
        kn, ks: normal and shear spring stiffnesses [N/m].
        bond_area: dx^2 [m^2].
        bond_tensile_force: FnMax = sigma_t dx^2 [N]; bond_shear_force: FsMax = C dx^2.
        jcfpm_young, jcfpm_poisson, jcfpm_tensile_strength, jcfpm_cohesion,
        jcfpm_density: the JCFpmMat attributes that give the above (JCFpm sets
            kn = young R, ks = poisson kn, FnMax = tensileStrength pi R^2,
            FsMax = cohesion pi R^2, mass = density 4/3 pi R^3).
        mass_scaling: density multiplier (1 = none); particle_mass = rho dx^3 x it.
        break_strain: sigma_t / E_lat, the bond strain at which a bond breaks.
        first_crack_shrinkage: 3 sigma_t / E_lat, the volumetric shrinkage at which a
            fully restrained lattice reaches its strength (negative number).
        bond_fracture_energy: FnMax^2/(2 kn dx^2) = sigma_t^2 dx/(2 E_lat), the
            energy a brittle bond releases per unit crack area [N/m].
        matching_spacing: 2 E_lat G_I / sigma_t^2, the spacing at which the brittle
            bond would release G_I [m].
        critical_timestep: sqrt(2) sqrt(min(m/K, I/K_r)) of an interior sphere
            (YADE's GlobalStiffnessTimeStepper estimate, K = 2 kn + 4 ks,
            K_r = 4 ks R^2, I = 2/5 m R^2) [s]; timestep: its safety fraction.
        p_wave_speed: sqrt(E_lat / (rho x mass_scaling)) along the lattice [m/s].
    """

    spacing: float
    radius: float
    young: float
    poisson: float
    tensile_strength: float
    cohesion: float
    G_I: float
    density: float
    friction_angle_deg: float
    residual_friction_angle_deg: float
    modulus: str
    lattice_modulus: float
    lattice_shear_modulus: float
    kn: float
    ks: float
    bond_area: float
    bond_tensile_force: float
    bond_shear_force: float
    jcfpm_young: float
    jcfpm_poisson: float
    jcfpm_tensile_strength: float
    jcfpm_cohesion: float
    jcfpm_density: float
    mass_scaling: float
    particle_mass: float
    break_strain: float
    first_crack_shrinkage: float
    bond_fracture_energy: float
    matching_spacing: float
    critical_timestep: float
    timestep_safety: float
    timestep: float
    p_wave_speed: float

    def as_dict(self) -> dict:
        """All fields as a plain dict (JSON-ready)."""
        return asdict(self)


def calibrate(
    material=None,
    spacing: float = DEFAULTS["spacing"],
    *,
    modulus: str = DEFAULTS["modulus"],
    mass_scaling: float = 1.0,
    timestep_safety: float = DEFAULTS["timestep_safety"],
    residual_friction_angle_deg: float | None = None,
) -> Calibration:
    """Lattice parameters from a clay's properties and the particle spacing.

    The calibration (doc/dem.md section 2):

    - stiffness: along an axis, a column of bonds of stiffness kn and length dx
      carrying a cell face dx^2 has modulus E_lat = kn/dx. ``modulus="biaxial"``
      (default) sets E_lat = E/(1-nu): the lattice's Poisson ratio is 0, so this gives
      a restrained layer the continuum's stress E eps/(1-nu) at the same shrinkage;
      ``"young"`` sets E_lat = E. Shear: with free rotations, simple shear of the
      lattice has G_lat = ks/(2 dx); ks is set so that G_lat = E/(2(1+nu)).
    - strength: a bond carries the force of its cell face, FnMax = sigma_t dx^2 and
      FsMax = C dx^2, so a lattice plane breaks at sigma_t in direct tension.
    - fracture energy: JCFpm's bond is brittle (no softening), so G_I cannot enter
      without changing the strength or the stiffness. The energy it releases,
      ``bond_fracture_energy``, is reported next to G_I.
    - mass: each sphere carries its cell's mass rho dx^3 (times ``mass_scaling``).

    Args:
        material: a :class:`hmsph.materials.Material` (default Werribee clay at
            GWC 80 %).
        spacing: particle spacing (diameter) dx [m].
        modulus: "biaxial" or "young", see above.
        mass_scaling: density multiplier >= 1 (stated in the summary).
        timestep_safety: fraction of the critical time step, in (0, 1].
        residual_friction_angle_deg: friction of broken bonds [deg]; default the
            clay's friction angle.
    """
    if material is None:
        from hmsph import materials

        material = materials.werribee_clay(80.0)
    for key in ("young", "poisson", "tensile_strength", "cohesion", "G_I", "density", "friction_angle_deg"):
        if not hasattr(material, key):
            raise ValueError(f"material must be a hmsph.materials.Material, got {material!r}")
    dx = checks.positive("spacing", spacing, "m")
    if modulus not in ("biaxial", "young"):
        raise ValueError(f"modulus must be 'biaxial' or 'young', got {modulus!r}")
    s = checks.in_range("mass_scaling", mass_scaling, 1, math.inf)
    safety = checks.in_range("timestep_safety", timestep_safety, 0, 1, low_open=True, high_open=False)
    phi_r = checks.in_range(
        "residual_friction_angle_deg",
        material.friction_angle_deg if residual_friction_angle_deg is None else residual_friction_angle_deg,
        0,
        90,
        unit="deg",
    )

    E, nu = float(material.young), float(material.poisson)
    sig_t, coh = float(material.tensile_strength), float(material.cohesion)
    rho = float(material.density)
    R = 0.5 * dx
    e_lat = E / (1.0 - nu) if modulus == "biaxial" else E
    g = E / (2.0 * (1.0 + nu))
    kn = e_lat * dx
    ks = 2.0 * g * dx
    area = dx * dx
    fn_max, fs_max = sig_t * area, coh * area
    disc = math.pi * R * R
    mass = rho * dx**3 * s
    inertia = 0.4 * mass * R * R
    k_t = 2.0 * kn + 4.0 * ks
    k_r = 4.0 * ks * R * R
    dt_crit = math.sqrt(2.0) * math.sqrt(min(mass / k_t, inertia / k_r))
    return Calibration(
        spacing=dx,
        radius=R,
        young=E,
        poisson=nu,
        tensile_strength=sig_t,
        cohesion=coh,
        G_I=float(material.G_I),
        density=rho,
        friction_angle_deg=float(material.friction_angle_deg),
        residual_friction_angle_deg=phi_r,
        modulus=modulus,
        lattice_modulus=e_lat,
        lattice_shear_modulus=g,
        kn=kn,
        ks=ks,
        bond_area=area,
        bond_tensile_force=fn_max,
        bond_shear_force=fs_max,
        jcfpm_young=kn / R,
        jcfpm_poisson=ks / kn,
        jcfpm_tensile_strength=fn_max / disc,
        jcfpm_cohesion=fs_max / disc,
        jcfpm_density=mass / (4.0 / 3.0 * math.pi * R**3),
        mass_scaling=s,
        particle_mass=mass,
        break_strain=sig_t / e_lat,
        first_crack_shrinkage=-3.0 * sig_t / e_lat,
        bond_fracture_energy=sig_t**2 * dx / (2.0 * e_lat),
        matching_spacing=2.0 * e_lat * float(material.G_I) / sig_t**2,
        critical_timestep=dt_crit,
        timestep_safety=safety,
        timestep=safety * dt_crit,
        p_wave_speed=math.sqrt(e_lat / (rho * s)),
    )
