"""The drying Werribee bar with YADE's own DEM: bonded spheres with JCFpm (doc/dem.md).

A DEM counterpart of the Fracturing SPH bar, for side-by-side comparison. It uses only
classes of Debian's YADE 2023.02a (no hmsph plugin):

- spheres of diameter dx on the cell centres of the SPH lattice
  (:func:`hmsph.samples.werribee_bar`), one layer of fixed spheres under the base;
- ``JCFpmMat`` / ``JCFpmState``, ``Ip2_JCFpmMat_JCFpmMat_JCFpmPhys`` and
  ``Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM``: linear springs with a brittle
  bond (tension cut-off, Mohr-Coulomb in shear), residual friction once broken;
- shrinkage by reducing the radii of the real spheres, ramped at the rate of the SPH
  eigenstrain: radius factor ``1 + eps_v(t)/3``, ``eps_v`` linear from 0 to the final
  volumetric shrinkage over the duration;
- a particle is *cracked* when it has lost at least one bond; the crack maps and
  measures are those of :mod:`hmsph.analysis`, on the reference positions.

Modules (every public name is importable from ``hmsph.dem``):

- :mod:`~hmsph.dem.defaults` -- :data:`DEFAULTS`, the run's options;
- :mod:`~hmsph.dem.calibration` -- :func:`calibrate`: spring stiffnesses, bond
  strengths, density and time step from a :class:`hmsph.materials.Material` and the
  spacing (pure Python);
- :mod:`~hmsph.dem.scene` -- :func:`bar_layout`, particle centres of the bar and its
  fixed base (numpy); :func:`build_bar` / :func:`build_block`, the YADE scene;
  :class:`DemScene` is the handle (ids, reference positions, the law engine);
- :mod:`~hmsph.dem.drying` -- :func:`shrink`, the drying run; :func:`crack_state`,
  :func:`crack_maps`, :func:`summary` -- results in the schema shared with the SPH
  script;
- :mod:`~hmsph.dem.tension` -- :func:`tension_test`, the direct-tension check of the
  calibration;
- :mod:`~hmsph.dem.cli` -- :func:`parse_options`, :func:`run`, :func:`main`: what
  ``scripts/dem_werribee.py`` calls.

Units: SI everywhere except the command line, which takes millimetres.
Every public function checks its input and raises ValueError naming the parameter.
YADE is imported only inside the functions that build or run a scene.
"""

__all__ = [
    "DEFAULTS",
    "MAX_PARTICLES",
    "RIGID_BOND_FORCE",
    "CRACK_RULE",
    "Calibration",
    "calibrate",
    "BarLayout",
    "bar_layout",
    "DemScene",
    "build_bar",
    "build_block",
    "shrink",
    "crack_state",
    "cracked",
    "crack_maps",
    "maps_from",
    "summary",
    "peak_memory_mb",
    "tension_test",
    "argument_parser",
    "parse_options",
    "table_defaults",
    "run",
    "main",
]

from hmsph.framework.memory import peak_memory_mb

from .defaults import DEFAULTS
from .calibration import Calibration, calibrate
from .scene import MAX_PARTICLES, RIGID_BOND_FORCE, BarLayout, DemScene, bar_layout, build_bar, build_block
from .drying import CRACK_RULE, crack_maps, crack_state, cracked, maps_from, shrink, summary
from .tension import tension_test
from .cli import argument_parser, main, parse_options, run, table_defaults
