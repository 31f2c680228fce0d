"""Materials for the desiccation tests, in SI units (the method: doc/physics.md).

- Werribee clay (bar tests) from its gravimetric water content GWC [%], with the
  empirical laws of Tran et al. (2020), the paper's eqs. 10a-c:
  E = 1256 exp(-0.1029 GWC) MPa, G_I = 3063 exp(-0.1469 GWC) N/m,
  sig_t = 5331.9 exp(-0.111 GWC) kPa; phi = 30 deg, nu = 0.3, C = sig_t, G_II = G_I.
- The disc material of Rodriguez et al. (2007): E = 4 MPa, nu = 0.2, sig_t = 4 kPa,
  G_I = 0.4 N/m; C = sig_t, G_II = G_I, phi = 30 deg (a choice made here: the paper
  gives nothing else), and the disc's shrinkage profile, 2 % at the top layer to 1 % at
  the bottom.

Density. Neither source gives one. Both materials use the density of a saturated slurry
at water content w = GWC/100 with solids of specific gravity Gs = 2.7:
rho = rho_w (1 + w) / (w + 1/Gs), rho_w = 1000 kg/m^3; at GWC = 80 % this is
1538.0 kg/m^3 (the value used for the bars, and for the disc by default).

Units: stresses and moduli in Pa, fracture energies in N/m (J/m^2), density in kg/m^3,
the friction angle in degrees (``friction_angle_deg``), water content in percent.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from numbers import Real

import numpy as np

__all__ = [
    "Material",
    "GWC_RANGE",
    "RHO_WATER",
    "GS_WERRIBEE",
    "SMOOTHING_RATIO",
    "werribee_clay",
    "slurry_density",
    "gwc_from_shrinkage",
    "werribee_clay_at_shrinkage",
    "disc_material",
    "linear_shrinkage",
    "disc_shrinkage",
    "p_wave_speed",
    "characteristic_length",
    "first_crack_strain",
    "weibull_modulus",
    "strength_field",
]

#: Density of water [kg/m^3].
RHO_WATER = 1000.0

#: Specific gravity of the solids assumed for Werribee clay (and the disc material).
GS_WERRIBEE = 2.7

#: Smoothing length over particle spacing, h/dx [-]: the default of
#: FracturingSphMat.smoothingRatio, which :mod:`hmsph.runs` uses to estimate the time
#: step before the scene is built (tests/yade/test_constants.py checks that they agree).
SMOOTHING_RATIO = 1.3

#: Water contents [%] for which :func:`werribee_clay` evaluates the empirical laws.
#: The laws of Tran et al. (2020) describe Werribee clay drying from the prepared
#: slurry (GWC about 80 %) towards air-dry. This range is a choice made here, not a
#: range quoted by the source: 100 % leaves room above the preparation state (a wetter
#: slurry), 5 % stops before the near-dry end where the exponentials extrapolate to
#: E > 0.75 GPa, far outside the soft states a desiccation run goes through. Outside it
#: the laws are extrapolations and are refused.
GWC_RANGE = (5.0, 100.0)


@dataclass(frozen=True)
class Material:
    """Elastic and crack properties of a fracturing clay, SI units.

    Attributes:
        name: a label.
        young: Young's modulus E [Pa].
        poisson: Poisson's ratio nu [-].
        tensile_strength: tensile strength sig_t [Pa].
        cohesion: cohesion C [Pa].
        friction_angle_deg: friction angle phi [degrees].
        G_I: mode I fracture energy [N/m].
        G_II: mode II fracture energy [N/m].
        density: mass density rho [kg/m^3].
        gwc: gravimetric water content [%] the properties belong to (None if not
            defined by a water content).
    """

    name: str
    young: float
    poisson: float
    tensile_strength: float
    cohesion: float
    friction_angle_deg: float
    G_I: float
    G_II: float
    density: float
    gwc: float | None = None

    def __post_init__(self):
        for key in ("young", "tensile_strength", "cohesion", "G_I", "G_II", "density"):
            value = getattr(self, key)
            if not (isinstance(value, Real) and math.isfinite(value) and value > 0):
                raise ValueError(f"{key} must be a positive finite number, got {value!r}")
        if not (isinstance(self.poisson, Real) and -1.0 < self.poisson < 0.5):
            raise ValueError(f"poisson must be in (-1, 0.5), got {self.poisson!r}")
        if not (isinstance(self.friction_angle_deg, Real) and 0.0 <= self.friction_angle_deg < 90.0):
            raise ValueError(f"friction_angle_deg must be in [0, 90), got {self.friction_angle_deg!r}")

    def as_dict(self) -> dict:
        """All fields as a plain dict (SI units; ``friction_angle_deg`` in degrees),
        e.g. to pass as keywords to a YADE material after renaming."""
        return asdict(self)

    @property
    def friction_angle(self) -> float:
        """Friction angle [rad]."""
        return math.radians(self.friction_angle_deg)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.young / (2.0 * (1.0 + self.poisson))

    @property
    def bulk_modulus(self) -> float:
        """K = E / (3 (1 - 2 nu)) [Pa]."""
        return self.young / (3.0 * (1.0 - 2.0 * self.poisson))

    @property
    def p_wave_modulus(self) -> float:
        """M = K + 4G/3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)) [Pa]."""
        return self.bulk_modulus + 4.0 * self.shear_modulus / 3.0

    @property
    def p_wave_speed(self) -> float:
        """c_p = sqrt(M / rho) [m/s]."""
        return p_wave_speed(self.young, self.poisson, self.density)

    @property
    def characteristic_length(self) -> float:
        """l_ch = E G_I / sig_t**2 [m]."""
        return characteristic_length(self.young, self.G_I, self.tensile_strength)

    @property
    def first_crack_strain(self) -> float:
        """|eps| = sig_t (1 - nu) / E [-]: the restrained shrinkage strain (uniaxial
        restraint along a bar) at which a layer first cracks: the layer's stress
        E eps / (1 - nu) reaches sig_t."""
        return first_crack_strain(self.tensile_strength, self.young, self.poisson)

    def with_density(self, density: float) -> "Material":
        """A copy with another density [kg/m^3] (e.g. for stated mass scaling)."""
        return replace(self, density=density)


# ------------------------------------------------------------------ derived numbers


def p_wave_speed(young: float, poisson: float, density: float) -> float:
    """P-wave speed sqrt((K + 4G/3)/rho) [m/s] from E [Pa], nu [-], rho [kg/m^3]."""
    m = young * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson))
    return math.sqrt(m / density)


def characteristic_length(young: float, G_I: float, tensile_strength: float) -> float:
    """Hillerborg's characteristic length E G_I / sig_t**2 [m] (Pa, N/m, Pa in)."""
    return young * G_I / tensile_strength**2


def first_crack_strain(tensile_strength: float, young: float, poisson: float) -> float:
    """Restrained shrinkage strain magnitude sig_t (1 - nu)/E [-] at first cracking."""
    return tensile_strength * (1.0 - poisson) / young


# ------------------------------------------------------------------- Werribee clay


def _check_gwc(gwc) -> float:
    if isinstance(gwc, bool) or not isinstance(gwc, Real) or not math.isfinite(gwc):
        raise ValueError(f"gwc must be a finite water content in percent, got {gwc!r}")
    lo, hi = GWC_RANGE
    if not lo <= gwc <= hi:
        raise ValueError(
            f"gwc={gwc!r} % is outside the range {lo:g}-{hi:g} % where the Werribee "
            "clay laws are used (GWC is in percent: 80, not 0.8)"
        )
    return float(gwc)


def slurry_density(gwc: float, gs: float = GS_WERRIBEE) -> float:
    """Density [kg/m^3] of a saturated slurry at water content ``gwc`` [%]:
    rho_w (1 + w) / (w + 1/Gs), w = gwc/100 (1538.0 kg/m^3 at 80 %, Gs = 2.7)."""
    if not (isinstance(gwc, Real) and math.isfinite(gwc) and gwc >= 0):
        raise ValueError(f"gwc must be a non-negative water content in percent, got {gwc!r}")
    if not (isinstance(gs, Real) and math.isfinite(gs) and gs > 0):
        raise ValueError(f"gs must be a positive specific gravity, got {gs!r}")
    w = gwc / 100.0
    return RHO_WATER * (1.0 + w) / (w + 1.0 / gs)


def werribee_clay(gwc: float = 80.0, *, density: float | None = None) -> Material:
    """Werribee clay at gravimetric water content ``gwc`` [%] (eqs. 10a-c).

    At 80 %: E = 0.334 MPa, G_I = 0.0241 N/m, sig_t = 0.741 kPa, rho = 1538 kg/m^3,
    c_p = 17.1 m/s, l_ch = 14.7 mm, first-crack strain 0.155 %.

    Args:
        gwc: water content in percent, within :data:`GWC_RANGE`.
        density: override the saturated-slurry density [kg/m^3].

    Raises:
        ValueError: ``gwc`` outside :data:`GWC_RANGE` or not finite.
    """
    gwc = _check_gwc(gwc)
    sig_t = 5331.9e3 * math.exp(-0.111 * gwc)
    g_i = 3063.0 * math.exp(-0.1469 * gwc)
    return Material(
        name=f"Werribee clay, GWC {gwc:g} %",
        young=1256e6 * math.exp(-0.1029 * gwc),
        poisson=0.3,
        tensile_strength=sig_t,
        cohesion=sig_t,
        friction_angle_deg=30.0,
        G_I=g_i,
        G_II=g_i,
        density=slurry_density(gwc) if density is None else density,
        gwc=gwc,
    )


def gwc_from_shrinkage(volumetric_strain, gwc0: float = 80.0, gs: float = GS_WERRIBEE):
    """Water content [%] reached after a volumetric shrinkage strain, saturated soil.

    Assumption (normal shrinkage): the soil stays saturated and every unit volume of
    water lost is a unit volume lost by the sample, so with void ratio e = w Gs,
    eps_v = (e - e0)/(1 + e0) and w = w0 + eps_v (1 + w0 Gs)/Gs. Real clays stop
    following this at their shrinkage limit (air entry), where the volume stops
    changing while water keeps leaving; the relation then overestimates drying.

    A run that ramps the eigenstrain at a constant rate r (as :mod:`hmsph.runs` does) has
    eps_v(t) = r t, so ``gwc_from_shrinkage(r * t)`` is the water content against time.

    Args:
        volumetric_strain: eps_v [-], negative for shrinkage (scalar or array).
        gwc0: initial water content [%].
        gs: specific gravity of the solids.
    """
    w0 = _check_gwc(gwc0) / 100.0
    eps = np.asarray(volumetric_strain, dtype=float)
    if not np.all(np.isfinite(eps)):
        raise ValueError(f"volumetric_strain must be finite, got {volumetric_strain!r}")
    w = w0 + eps * (1.0 + w0 * gs) / gs
    out = 100.0 * w
    return float(out) if out.ndim == 0 else out


def werribee_clay_at_shrinkage(volumetric_strain: float, gwc0: float = 80.0) -> Material:
    """Werribee clay properties after drying by ``volumetric_strain`` (negative) from
    ``gwc0`` [%], along the saturated drying path of :func:`gwc_from_shrinkage`.

    Raises:
        ValueError: the water content reached leaves :data:`GWC_RANGE`.
    """
    return werribee_clay(gwc_from_shrinkage(float(volumetric_strain), gwc0))


# -------------------------------------------------------------------------- disc


def disc_material(*, gwc_for_density: float = 80.0, density: float | None = None) -> Material:
    """The disc material of Rodriguez et al. (2007): E = 4 MPa, nu = 0.2,
    sig_t = 4 kPa, G_I = 0.4 N/m; C = sig_t, G_II = G_I, phi = 30 deg (C, G_II and
    phi are choices made here: the paper gives nothing else).

    Density: not given by the paper. By default the saturated-slurry density at
    ``gwc_for_density`` = 80 % with Gs = 2.7 (1538.0 kg/m^3, as for the bars);
    ``density`` [kg/m^3] overrides it.
    """
    rho = slurry_density(gwc_for_density) if density is None else density
    return Material(
        name="Rodriguez et al. (2007) mining waste",
        young=4.0e6,
        poisson=0.2,
        tensile_strength=4.0e3,
        cohesion=4.0e3,
        friction_angle_deg=30.0,
        G_I=0.4,
        G_II=0.4,
        density=rho,
        gwc=None,
    )


def linear_shrinkage(height, bottom: float, top: float, *, at_bottom: float = -0.01, at_top: float = -0.02):
    """Volumetric shrinkage varying linearly with height.

    Args:
        height: particle heights [m] (array).
        bottom, top: heights [m] of the bottom and top particle layers.
        at_bottom, at_top: volumetric shrinkage strains there (negative = shrinking).

    Returns:
        Array of shrinkage strains; ``at_top`` everywhere if ``top == bottom``.
    """
    z = np.asarray(height, dtype=float)
    if top == bottom:
        return np.full(z.shape, float(at_top))
    s = (z - bottom) / (top - bottom)
    return at_bottom + s * (at_top - at_bottom)


def disc_shrinkage(sample, *, at_top: float = -0.02, at_bottom: float = -0.01) -> np.ndarray:
    """Per-particle target volumetric shrinkage for the disc test.

    Linear from ``at_top`` (2 %) at the top real layer to ``at_bottom`` (1 %) at the
    bottom real layer, by layer index, so the top and bottom layers get exactly those
    values; 0 for virtual particles. The paper words it as the *rate* of shrinkage
    varying from 2 % to 1 %: with a constant-rate ramp these are the profile's values
    when the ramp reaches 1; scale them for another end point.

    Args:
        sample: a :class:`hmsph.samples.Sample` (needs ``layer``, ``nz``,
            ``is_virtual``).
    """
    layer = np.asarray(sample.layer, dtype=float)
    out = linear_shrinkage(layer, 0.0, float(sample.nz - 1), at_bottom=at_bottom, at_top=at_top)
    out[np.asarray(sample.is_virtual)] = 0.0
    return out


# ------------------------------------------------------------------ scatter of strength


def weibull_modulus(scatter: float) -> float:
    """The Weibull modulus m whose distribution has coefficient of variation ``scatter``:
    CoV^2 = Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1 (0.1 -> m = 12.15, 0.2 -> 5.80)."""
    from scipy.optimize import brentq

    cov = float(scatter)
    if not (math.isfinite(cov) and 0.01 <= cov <= 1.0):
        raise ValueError(f"strength scatter must be a coefficient of variation in [0.01, 1], got {scatter!r}")

    def excess(m):
        return math.sqrt(math.gamma(1 + 2 / m) / math.gamma(1 + 1 / m) ** 2 - 1) - cov

    return brentq(excess, 0.9, 200.0, xtol=1e-12)


def strength_field(
    positions, scatter: float, *, correlation_length: float = 0.0, seed: int = 1
) -> np.ndarray:
    """Per-particle strength factors (FracturingSphState.strengthFactor) of a soil whose
    tensile strength scatters: Weibull-distributed with mean 1 and coefficient of
    variation ``scatter`` (weakest-link statistics of a brittle solid; the modulus is
    :func:`weibull_modulus`), spatially correlated over ``correlation_length`` l_c [m]:
    the underlying Gaussian field has the correlation exp(-(r / l_c)^2) at distance r.

    The field is white Gaussian noise (numpy's PCG64 from ``seed``), smoothed with a
    Gaussian kernel of standard deviation l_c / 2 (cut at three of them) and renormalised
    to unit variance, then mapped point by point through the normal CDF onto the Weibull
    quantile: the marginal distribution is exact whatever the smoothing.
    ``correlation_length = 0`` draws every particle independently. The same positions and
    seed give the same field, bit for bit. ``scatter = 0`` gives ones.
    """
    x = np.asarray(positions, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3 or not np.all(np.isfinite(x)):
        raise ValueError("positions must be an N x 3 array of finite coordinates [m]")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    ell = float(correlation_length)
    if not (math.isfinite(ell) and ell >= 0):
        raise ValueError(f"correlation_length must be >= 0 m, got {correlation_length!r}")
    if float(scatter) == 0.0:
        return np.ones(len(x))
    m = weibull_modulus(scatter)
    z = np.random.default_rng(int(seed)).standard_normal(len(x))
    if ell > 0:
        z = _smoothed_normal(x, z, 0.5 * ell)
    from scipy.special import ndtr

    u = np.clip(ndtr(z), 1e-16, 1 - 1e-16)
    return (-np.log1p(-u)) ** (1.0 / m) / math.gamma(1 + 1 / m)


def _smoothed_normal(x, z, ell, *, block_entries=8_000_000):
    """Gaussian-kernel (standard deviation ell) average of the standard normal values z at
    the points x, divided by the square root of the sum of the squared weights: standard
    normal again, with the correlation exp(-r^2 / (4 ell^2)).

    The sums run over consecutive blocks of points with at most about ``block_entries``
    terms each (about 1 GB of temporaries), so that the memory stays near that of the
    pair list (16 bytes a pair) at any size. Each point's terms are added in one fixed
    order, its pairs as the first point, then as the second (each in the pair list's
    order), then itself, whatever the blocks: the same field bit for bit."""
    from scipy.spatial import cKDTree

    n = len(x)
    pairs = cKDTree(x).query_pairs(3.0 * ell, output_type="ndarray")
    first, second = pairs[:, 0], pairs[:, 1]
    ends = np.cumsum(np.bincount(first, minlength=n) + np.bincount(second, minlength=n) + 1)
    num, norm2 = np.empty(n), np.empty(n)
    a = 0
    while a < n:
        done = ends[a - 1] if a > 0 else 0
        b = min(n, max(a + 1, int(np.searchsorted(ends, done + block_entries, side="right"))))
        as_first = (first >= a) & (first < b)
        as_second = (second >= a) & (second < b)
        own = np.arange(a, b)
        i = np.concatenate([first[as_first], second[as_second], own])
        j = np.concatenate([second[as_first], first[as_second], own])
        r2 = np.sum((x[i] - x[j]) ** 2, axis=1)
        wgt = np.exp(-0.5 * r2 / ell**2)
        num[a:b] = np.bincount(i - a, weights=wgt * z[j], minlength=b - a)
        norm2[a:b] = np.bincount(i - a, weights=wgt**2, minlength=b - a)
        a = b
    return num / np.sqrt(norm2)
