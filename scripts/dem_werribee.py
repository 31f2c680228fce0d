"""The drying Werribee bar with YADE's own DEM (bonded JCFpm spheres), for comparison
with the Fracturing SPH bar. Needs only Debian's YADE (no hmsph plugin).

    yade scripts/dem_werribee.py --thickness 8 --spacing 2 --shrinkage -0.02 --duration 1 --out out/dem
    yade -j2 -n -x scripts/dem_werribee.py --help

Lengths on the command line are in mm. Writes summary.json (the schema shared with the
SPH script), dem_crack_maps.png (top and side crack maps) and dem-spheres-*.vtk to --out.
Under yade-batch, the table's columns (option names, dashes as underscores) set the
defaults. The model, its calibration and its limits: doc/dem.md; the code: py/hmsph/dem/.
"""
import os
import sys

# Under `yade script.py`, __file__ is YADE's launcher; the script is sys.argv[0].
_script = next(
    (
        f
        for f in (globals().get("__file__"), sys.argv[0] if sys.argv else None)
        if f and os.path.basename(f) == "dem_werribee.py"
    ),
    None,
)
_here = os.path.dirname(os.path.abspath(_script)) if _script else os.getcwd()
_py = os.path.join(os.path.dirname(_here), "py")
if os.path.isdir(os.path.join(_py, "hmsph")) and _py not in sys.path:
    sys.path.insert(0, _py)

from hmsph import dem  # noqa: E402


dem_summary = dem.main(sys.argv[1:])
