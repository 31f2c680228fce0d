"""The DEM run's default options (SI units), shared by its modules and the command line."""

#: Defaults of the command line and of :func:`run` (SI units).
DEFAULTS = {
    "length": 0.25,  # m
    "width": 0.03,  # m
    "thickness": 0.008,  # m
    "spacing": 0.002,  # m
    "shrinkage": -0.02,  # final volumetric eigenstrain, negative
    "duration": 0.5,  # s, ramp time
    "hold": 0.0,  # s, held at the final shrinkage afterwards
    "gwc": 80.0,  # % water content of the Werribee clay
    "damping": 0.7,  # NewtonIntegrator local damping
    "scatter": 0.02,  # relative std of the bond strengths
    "seed": 1,
    "density_scale": 1.0,  # mass scaling: density multiplier (dt x its square root)
    "timestep_safety": 0.7,  # fraction of the critical time step
    "modulus": "biaxial",  # lattice modulus E/(1-nu) ("biaxial") or E ("young")
    "shrink_every": 10,  # iterations between radius updates
    "new_contacts": False,  # keep the collider running after bonding
    "threads": None,
    "out": "out/dem_werribee",
    "vtk": True,
    "progress_period": 10.0,  # s of wall time between progress lines
}
