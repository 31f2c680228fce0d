# An exploratory study of YADE's PartialSatClayEngine (Debian yade 2023.02a, binaries):
# drying a 60 x 30 x 8 mm section of the Werribee bar, as DEM clay, from its top face.
# Its findings are summarised in doc/validation.md, section "Drying on the DEM side".
# One run at a time, from the repository root, set by the PSAT_* environment variables, e.g.
#   PSAT_MODE=flow    PSAT_HOURS=12                      yade -j1 -n -x scripts/dem_partialsat_bar.py
#   PSAT_MODE=flux    PSAT_HOURS=4                       yade -j1 -n -x scripts/dem_partialsat_bar.py
#   PSAT_MODE=coupled PSAT_HOURS=6 PSAT_TIME_SCALE=1e5   yade -j1 -n -x scripts/dem_partialsat_bar.py
#   PSAT_MODE=coupled PSAT_LAW=cohfrict PSAT_COH=1e6 ... (bonded spheres)
# Modes
#   flow    : flow only (nothing moves, no swelling), physical time, O.dt = flow step
#             (PSAT_DT, 60 s); drying curve S(t) of the bar in hours.
#   coupled : hydro-mechanical: spheres move, shrink with their suction
#             (particleSwelling); PSAT_LAW=mindlin: PartialSatMat + Hertz-Mindlin (+DMT
#             adhesion) + the engine's crack model (crackModelActive,
#             displacementBasedCracks); PSAT_LAW=cohfrict: CohFrictMat bonds (cracks =
#             broken bonds, engine crack model off).  Time compressed: conductivity and
#             1/viscosity x TIME_SCALE, t_phys = TIME_SCALE * t_sim.
#   flux    : all faces sealed, an outflow imposed with imposeFlux() in the top cells
#             (test of an evaporation-flux boundary: it has no effect).
# Bar section 60 x 30 x 8 mm (PSAT_LX), random dense packing r = 1 mm +- 15 % (PSAT_PACK=
# lattice: the project's lattice, jittered), base = fixed bottom layer, top face dried
# by an imposed suction, sides and base sealed.  Units SI.  Other overrides: PSAT_OUT
# (output folder, default out/partialsat-<mode> in the current directory),
# PSAT_MSR (matricSuctionRatio, 0), PSAT_CRACKPERM (none|plate), PSAT_G (gravity, 0),
# PSAT_NFLOW (flow steps per run, 1000), PSAT_NMESH (remeshes per run, 40).
import json
import math
import os
import random
import time

from yade import O
from yade import pack
from yade import utils
from yade.minieigenHP import Vector3
from yade.wrapper import Bo1_Box_Aabb
from yade.wrapper import Bo1_Sphere_Aabb
from yade.wrapper import CohFrictMat
from yade.wrapper import ForceResetter
from yade.wrapper import Ig2_Sphere_Sphere_ScGeom
from yade.wrapper import Ig2_Sphere_Sphere_ScGeom6D
from yade.wrapper import InsertionSortCollider
from yade.wrapper import InteractionLoop
from yade.wrapper import Ip2_CohFrictMat_CohFrictMat_CohFrictPhys
from yade.wrapper import Ip2_PartialSatMat_PartialSatMat_MindlinPhys
from yade.wrapper import Law2_ScGeom6D_CohFrictPhys_CohesionMoment
from yade.wrapper import Law2_ScGeom_MindlinPhys_Mindlin
from yade.wrapper import MindlinPhys
from yade.wrapper import NewtonIntegrator
from yade.wrapper import PartialSatClayEngine
from yade.wrapper import PartialSatMat
from yade.wrapper import PartialSatState
from yade.wrapper import PyRunner
from yade.wrapper import Sphere

MODE = os.environ.get("PSAT_MODE", "flow")
OUT = os.environ.get("PSAT_OUT", os.path.join("out", "partialsat-" + MODE))
os.makedirs(OUT, exist_ok=True)

# ---------------------------------------------------------------- geometry (bar section)
DX = 0.002  # lattice spacing = sphere diameter [m]
LX = float(os.environ.get("PSAT_LX", 0.060))  # bar length used here (project: 0.250)
LY, LZ = 0.030, 0.008  # width, thickness (as the project's bar)
NX, NY, NZ = int(round(LX / DX)), int(round(LY / DX)), int(round(LZ / DX))
JITTER = 0.01  # +- fraction of DX (breaks lattice degeneracy)
RFAC = 1.01  # radius = RFAC*DX/2 -> neighbours overlap

# ---------------------------------------------------------------- hydraulic parameters
S0 = 1.0e4  # initial suction [Pa] (S ~ 0.996)
S_TOP = 2.0e6  # suction imposed on the top face [Pa] (drying boundary)
PO, LMBDA = 2.0e5, 0.3  # van Genuchten Po [Pa], lambda
PORO = 0.40  # clay (micro)porosity assigned to every cell
# Darcy conductivity k/mu [m2/(Pa s)] (k=1e-18 m2); /PORO because the storage term uses
# V_cell*dS/dp
K_OVER_MU = 1.0e-15 / PORO
HOURS = float(os.environ.get("PSAT_HOURS", 12.0))
TIME_SCALE = float(os.environ.get("PSAT_TIME_SCALE", 2.0e4))

# ---------------------------------------------------------------- mechanical parameters
YOUNG, POISSON, FRICT, RHO = 5.0e7, 0.3, math.radians(30), 2000.0
GAMMA = 2.0  # DMT surface energy [J/m2] -> adhesion 4 pi R* gamma (~0.0126 N)
ALPHAM, BETAM = 2.6048e-08, 1.0e-8  # particle shrinkage law (eps_v ~ -2% at 2 MPa)
RESID_AP = 2.0e-5  # residualAperture: opening [m] above which a contact counts as a crack

rng = random.Random(1)
LAW = os.environ.get("PSAT_LAW", "mindlin")  # "mindlin" (PartialSatMat) or "cohfrict"
COH = float(os.environ.get("PSAT_COH", 1.0e5))  # CohFrictMat normal/shear cohesion [Pa]
if LAW == "cohfrict":  # bonded spheres; the engine needs PartialSatState -> set it by hand
    mat = O.materials.append(
        CohFrictMat(
            young=YOUNG,
            poisson=POISSON,
            frictionAngle=FRICT,
            density=RHO,
            isCohesive=True,
            normalCohesion=COH,
            shearCohesion=COH,
            momentRotationLaw=False,
            label="clay",
        )
    )
else:
    mat = O.materials.append(
        PartialSatMat(young=YOUNG, poisson=POISSON, frictionAngle=FRICT, density=RHO, label="clay")
    )


def psat_state(b):
    """give body b a PartialSatState (keeps pos, mass, inertia, blocked DOFs)"""
    if isinstance(b.state, PartialSatState):
        return b
    st = PartialSatState()
    st.pos, st.ori, st.mass, st.inertia = b.state.pos, b.state.ori, b.state.mass, b.state.inertia
    st.blockedDOFs = b.state.blockedDOFs
    st.refPos = b.state.pos
    b.state = st
    return b


# 6 walls first (ids 0..5 = FlowEngine.wallIds default); they only bound the pore mesh
# (mask=0: no mechanical contact).  They sit on the faces of the packing box and
# boundaryUseMaxMin=False keeps the flow boundaries there: with True (default) the planes
# follow the extreme sphere positions, and one sphere ejected by a breaking bond moves the
# drying face away from the bar.
lo = (0.0, 0.0, -DX)
hi = (LX, LY, LZ)
walls = utils.aabbWalls([lo, hi], thickness=0, material=mat)
for w in walls:
    w.mask = 0
wallIds = O.bodies.append(walls)

PACK = os.environ.get("PSAT_PACK", "random")
R = 0.5 * DX * RFAC
ids, base_ids, layer = [], [], {}
if PACK == "lattice":  # the project's lattice, jittered (degenerate Delaunay: slivers)
    spheres = []
    for k in range(-1, NZ):
        for j in range(NY):
            for i in range(NX):
                c = [(i + 0.5) * DX, (j + 0.5) * DX, (k + 0.5) * DX]
                spheres.append(([x + JITTER * DX * (2 * rng.random() - 1) for x in c], R))
else:  # random dense packing (periodic compaction), r = DX/2 +- 15 %
    sp = pack.randomDensePack(
        pack.inAlignedBox((0, 0, -DX), (LX, LY, LZ)),
        radius=0.5 * DX,
        rRelFuzz=0.15,
        returnSpherePack=True,
        spheresInCell=1000,
        seed=1,
    )
    spheres = [(tuple(c), r) for c, r in sp]
for c, r in spheres:
    base = c[2] < 0.0  # bottom layer = fixed base
    bid = O.bodies.append(psat_state(utils.sphere(c, r, material=mat, fixed=base)))
    if base:
        base_ids.append(bid)
    else:
        ids.append(bid)
        layer[bid] = int(c[2] // DX)
R = sum(O.bodies[i].shape.radius for i in ids) / len(ids)  # mean radius (for eps_v)
r0 = {i: O.bodies[i].shape.radius for i in ids}
top_ids = [i for i in ids if O.bodies[i].state.pos[2] > LZ - DX]
print(
    "spheres: bar %d + base %d = %d (grid %dx%dx%d)"
    % (len(ids), len(base_ids), len(ids) + len(base_ids), NX, NY, NZ)
)

flow = PartialSatClayEngine(
    label="flow",
    # partial saturation / retention
    pZero=-S0,
    pAir=0.0,
    Po=PO,
    lmbda=LMBDA,
    meanInitialPorosity=PORO,
    constantPorosity=True,
    phiZero=PORO,
    # Darcy conductivity (permeabilityFactor<0 -> conductance k/mu*A/L, viscosity unused)
    permeabilityFactor=-K_OVER_MU * (TIME_SCALE if MODE == "coupled" else 1.0),
    # viscosity only enters the crack (parallel-plate) conductance a^3/(12 mu): scale it
    # like the matrix conductivity when the time is compressed
    viscosity=1e-3 / (TIME_SCALE if MODE == "coupled" else 1.0),
    # "none": cracked facets keep the matrix conductance (x permAreaFactor); "plate": the
    # engine adds a^3/(12 mu) to them (also when the crack is air-filled)
    changeCrackSaturation=(os.environ.get("PSAT_CRACKPERM", "none") != "plate"),
    # boundaries: order xmin,xmax,ymin,ymax,zmin,zmax; only the top is a pressure b.c.
    wallIds=list(wallIds),
    bndCondIsPressure=[False] * 5 + [MODE != "flux"],
    bndCondValue=[0.0] * 5 + [-S_TOP],
    boundaryUseMaxMin=[False] * 6,
    useSolver=3,
    blockIsoCells=False,  # default True clears Pcondition of every cell (kills the b.c.)
    # mechanics coupling
    particleSwelling=(MODE == "coupled"),
    alpham=ALPHAM,
    betam=BETAM,
    decoupleForces=False,  # True leaves noCache set -> position getters return 0
    crackModelActive=(MODE == "coupled" and LAW == "mindlin"),
    displacementBasedCracks=True,
    residualAperture=RESID_AP,
    # fraction of the suction turned into facet (pore-pressure) forces on the spheres;
    # 1 (default) tears the free top face off -> 0: shrinkage-only coupling
    matricSuctionRatio=float(os.environ.get("PSAT_MSR", 0.0)),
)
flow.ompThreads = 1


def reset_ls():
    # the engine sets the matrix (storage term dS/dp / dt) once per triangulation;
    # rebuild it before every flow step so that dS/dp and dt are current.  Only before a
    # step where the engine will run (it sets noCache, and the position getters read the
    # previous triangulation while noCache is set).
    if flow.partialSatDT == 0 or flow.elapsedIters > int(flow.partialSatDT / O.dt):
        flow.resetLinearSystem()


def cell_stats():
    """volume-weighted mean saturation of the non-boundary cells, and by layer (z)."""
    n = flow.nCells()
    vs = sv = 0.0
    prof = {}
    for c in range(n):
        if flow.getCellPImposed(c):
            continue
        p = flow.getCellBarycenter(c)
        if not (-DX < p[0] < LX + DX and -DX < p[1] < LY + DX and -2 * DX < p[2] < LZ + DX):
            continue  # fictitious cells (centre at "infinity")
        v = abs(flow.getCellVolume(p))
        s = flow.getCellSaturation(p)
        vs += v
        sv += v * s
        kz = int(math.floor(p[2] / DX))
        a = prof.setdefault(kz, [0.0, 0.0])
        a[0] += v
        a[1] += v * s
    water[0] = sv
    return sv / vs, {k: a[1] / a[0] for k, a in sorted(prof.items()) if a[0] > 0}


hist = []
water = [0.0]  # sum of S*V_cell over the inner cells (the solver's stored water)
qcum = [0.0]  # time integral of getBoundaryFlux(top wall)


def accumulate():
    qcum[0] += flow.getBoundaryFlux(wallIds[5]) * O.dt


t_start = time.time()

n_bonds0 = [0]
bonded = set()  # cohfrict: pairs bonded at the start


def lost_bonds():
    out = []
    for a, b in bonded:
        try:
            inter = O.interactions[a, b]
        except Exception:
            inter = None
        if inter is None or not inter.isReal or inter.phys.cohesionBroken:
            out.append((a, b, inter))
    return out


def crack_counts():
    if LAW == "cohfrict":  # broken = bonds lost since bonding; open = unbonded, gap>RESID_AP
        lost = lost_bonds()
        nopen = 0
        for a, b, inter in lost:
            ba, bb = O.bodies[a], O.bodies[b]
            gap = (ba.state.pos - bb.state.pos).norm() - ba.shape.radius - bb.shape.radius
            nopen += gap > RESID_AP
        return len(lost), nopen
    nb = nopen = 0
    for inter in O.interactions:
        if not inter.isReal or not isinstance(inter.phys, MindlinPhys):
            continue
        if inter.phys.isBroken:
            nb += 1
        if inter.geom.penetrationDepth - inter.phys.initD < -RESID_AP:
            nopen += 1
    return nb, nopen


def record(final=False):
    if O.iter < 2 and not final:
        return
    t_sim = O.time - t0[0]
    t_phys = t_sim * (TIME_SCALE if MODE == "coupled" else 1.0)
    Sv, prof = cell_stats()
    row = dict(
        iter=O.iter,
        t_sim=t_sim,
        t_h=t_phys / 3600.0,
        S_vol=Sv,
        S_avg=flow.getAverageSaturation(),
        suction_avg=flow.getAverageSuction(),
        S_top_layer=prof.get(NZ - 1, float("nan")),
        S_bottom_layer=prof.get(0, float("nan")),
        q_top=flow.getBoundaryFlux(wallIds[5]),
        wall=time.time() - t_start,
    )
    if MODE != "coupled":
        row.update(water_SV=water[0], q_top_integral=qcum[0])
    if MODE == "coupled":
        nb, nopen = crack_counts()
        r = [(O.bodies[i].shape.radius / r0[i]) ** 3 - 1 for i in ids]
        rt = [(O.bodies[i].shape.radius / r0[i]) ** 3 - 1 for i in top_ids]
        row.update(
            broken=nb,
            open_contacts=nopen,
            crackArea=flow.getCrackArea(),
            numCracks=flow.getNumCracks(),
            crackVolume=flow.getCrackVolume(),
            eps_v_mean=sum(r) / len(r),
            eps_v_top=sum(rt) / len(rt),
            z_top=sum(O.bodies[i].state.pos[2] for i in top_ids) / len(top_ids),
            unbal=utils.unbalancedForce(),
            frozen=frozen[0],
            nan_fixed=nan_fixed[0],
        )
        if nb > 0 and first_crack[0] is None:
            first_crack[0] = t_phys / 3600.0
        if nopen > 0 and first_open[0] is None:
            first_open[0] = t_phys / 3600.0
    hist.append(row)
    print(
        " ".join("%s=%.5g" % (k, v) if isinstance(v, float) else "%s=%s" % (k, v) for k, v in row.items()),
        flush=True,
    )


first_crack = [None]
first_open = [None]

frozen = [0]
nan_fixed = [0]
last_r = {}


def freeze_loose():
    """hold in place bar spheres that carry no contact force (grains freed by broken
    bonds would otherwise fly off: without contacts nothing damps them); an ejected grain
    moves the drying face (boundaryUseMaxMin=True) or, outside the walls, gets no incident
    cell -> suction 0/0 -> NaN radius -> CGAL error"""
    for i in ids:
        b = O.bodies[i]
        if b.state.blockedDOFs:
            continue
        if any(inter.isReal and inter.phys.normalForce.norm() > 0 for inter in b.intrs()):
            continue
        b.state.blockedDOFs = "xyzXYZ"
        b.state.vel = b.state.angVel = Vector3(0, 0, 0)
        frozen[0] += 1


def nan_guard():
    """after a flow step: a sphere without incident cell gets a NaN radius from
    swellParticles (0/0); restore its last radius"""
    if flow.elapsedIters != 0:
        return
    for i in ids:
        r = O.bodies[i].shape.radius
        if r != r:
            O.bodies[i].shape.radius = last_r.get(i, r0[i])
            nan_fixed[0] += 1
        else:
            last_r[i] = r


def crack_check():
    """cheap, frequent check for the first broken contact / opened contact"""
    if first_crack[0] is not None and first_open[0] is not None:
        return
    nb, nopen = crack_counts()
    t_h = (O.time - t0[0]) * TIME_SCALE / 3600.0
    if nb > 0 and first_crack[0] is None:
        first_crack[0] = t_h
    if nopen > 0 and first_open[0] is None:
        first_open[0] = t_h


def crack_map():
    """broken contacts (isBroken / lost bonds) by height (contact point z, per DX) and
    by x (per 5 mm)"""
    byz, byx = {}, {}
    if LAW == "cohfrict":
        pts = [0.5 * (O.bodies[a].state.pos + O.bodies[b].state.pos) for a, b, inter in lost_bonds()]
    else:
        pts = [
            inter.geom.contactPoint
            for inter in O.interactions
            if inter.isReal and isinstance(inter.phys, MindlinPhys) and inter.phys.isBroken
        ]
    for c in pts:
        kz, kx = int(c[2] // DX), int(c[0] // 0.005)
        byz[kz] = byz.get(kz, 0) + 1
        byx[kx] = byx.get(kx, 0) + 1
    return dict(sorted(byz.items())), dict(sorted(byx.items()))


t0 = [0.0]

if MODE in ("flow", "flux"):
    # flow only: nothing moves; the flow step is O.dt (physical seconds)
    O.engines = [
        ForceResetter(),
        PyRunner(command="reset_ls()", iterPeriod=1),
        flow,
    ]
    O.engines = O.engines + [PyRunner(command="accumulate()", iterPeriod=1)]
    O.dt = float(os.environ.get("PSAT_DT", 60.0))  # s
    nsteps = int(HOURS * 3600 / O.dt)
    if MODE == "flux":
        O.step()  # build the mesh first
        Sv0, _ = cell_stats()
        # evaporation flux 1e-7 m/s (~8.6 mm/day) over the top face, spread on top cells
        q_total = 1e-7 * LX * LY
        tops = [c for c in range(flow.nCells()) if flow.getCellBarycenter(c)[2] > LZ - DX]
        for c in tops:
            flow.imposeFlux(flow.getCellBarycenter(c), -q_total / len(tops))
        print(
            "flux mode: %d top cells, total imposed flux %.3g m3/s, S_vol before %.6f"
            % (len(tops), -q_total, Sv0)
        )
    O.engines = O.engines + [PyRunner(command="record()", iterPeriod=max(1, nsteps // 24))]
    if MODE == "flow":
        O.run(1, True)  # state after the first flow step
        record(final=True)
    O.run(nsteps - O.iter if MODE == "flow" else nsteps, True)
    record(final=True)
else:
    # ----------------------------------------------------------- coupled HM run
    bo1 = Bo1_Sphere_Aabb()
    if LAW == "cohfrict":
        ig2 = Ig2_Sphere_Sphere_ScGeom6D()
        ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False)
        law = Law2_ScGeom6D_CohFrictPhys_CohesionMoment()
    else:
        ig2 = Ig2_Sphere_Sphere_ScGeom()
        ip2 = Ip2_PartialSatMat_PartialSatMat_MindlinPhys(gamma=GAMMA, betan=0.2, betas=0.2)
        law = Law2_ScGeom_MindlinPhys_Mindlin(neverErase=True, includeAdhesion=True)
    # no gravity (as the project's DEM bar): with gravity, grains freed by cracks fall off the
    # bar edges and the cells joining them to the bar act as wet reservoirs
    newton = NewtonIntegrator(damping=0.8, gravity=(0, 0, -float(os.environ.get("PSAT_G", 0.0))))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([bo1, Bo1_Box_Aabb()]),
        InteractionLoop([ig2], [ip2], [law]),
        newton,
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    # settle the packing, then recreate the contacts so that MindlinPhys.initD (reference
    # of the crack apertures) is the settled overlap (cohfrict: bond the neighbours)
    O.run(3000, True)
    O.interactions.clear()
    if LAW == "cohfrict":
        # bond all neighbours with gap < 0.1 (r1+r2) (stress-free: unp = initial overlap)
        import numpy as np

        ip2.setCohesionNow = True
        sph = [b for b in O.bodies if isinstance(b.shape, Sphere)]
        P = np.array([b.state.pos for b in sph])
        Rr = np.array([b.shape.radius for b in sph])
        for a in range(len(sph)):
            d = np.linalg.norm(P[a + 1 :] - P[a], axis=1)
            for k in np.nonzero(d < 1.1 * (Rr[a] + Rr[a + 1 :]))[0]:
                ia, ib = sph[a].id, sph[a + 1 + k].id
                if sph[a].dynamic or sph[a + 1 + k].dynamic:
                    utils.createInteraction(ia, ib)
        ip2.setCohesionNow = False
        for inter in O.interactions:
            if inter.isReal and not inter.phys.cohesionBroken:
                inter.phys.unp = inter.geom.penetrationDepth  # stress-free bonds at the start
                bonded.add((inter.id1, inter.id2))
    O.run(200, True)
    if LAW == "cohfrict":
        n_bonds0[0] = len(bonded)
        print("bonds:", n_bonds0[0], "still bonded after settling:", n_bonds0[0] - len(lost_bonds()))
    print(
        "settled: iter %d unbalanced %.3g contacts %d dt %.3g"
        % (O.iter, utils.unbalancedForce(), sum(1 for inter in O.interactions if inter.isReal), O.dt)
    )
    hours = HOURS
    t_sim_end = hours * 3600 / TIME_SCALE
    flow.partialSatDT = t_sim_end / float(os.environ.get("PSAT_NFLOW", 1000))  # flow step
    flow.meshUpdateInterval = int(t_sim_end / float(os.environ.get("PSAT_NMESH", 40)) / O.dt)
    flow.defTolerance = -1
    O.engines = O.engines[:3] + [
        PyRunner(command="reset_ls()", iterPeriod=1),
        flow,
        PyRunner(command="nan_guard()", iterPeriod=1),
        newton,
        PyRunner(command="freeze_loose()", iterPeriod=200),
        PyRunner(command="record()", iterPeriod=int(t_sim_end / 24 / O.dt)),
        PyRunner(command="crack_check()", iterPeriod=max(1, int(t_sim_end / 400 / O.dt))),
    ]
    t0[0] = O.time
    nsteps = int(t_sim_end / O.dt)
    print(
        "coupled: dt %.3g s, %d steps, flow every %.3g s sim (%d it), remesh every %d it, "
        "time scale %g"
        % (
            O.dt,
            nsteps,
            flow.partialSatDT,
            int(flow.partialSatDT / O.dt),
            flow.meshUpdateInterval,
            TIME_SCALE,
        )
    )
    O.run(nsteps, True)
    record(final=True)
    print(
        "first broken contact at t_phys = %s h; first contact opened > residualAperture "
        "at %s h (checked every 1/400 of the run)" % (first_crack[0], first_open[0])
    )
    cmap = crack_map()
    print("broken contacts by z layer (index = floor(z/DX), -1 = base):", cmap[0])
    print("broken contacts by x (index = floor(x/5 mm)):", cmap[1])
    try:
        flow.saveUnsatVtk(OUT + "/vtk")
    except Exception as e:
        print("saveUnsatVtk failed:", e)

summary = dict(
    mode=MODE,
    n_bar=len(ids),
    n_base=len(base_ids),
    grid=[NX, NY, NZ],
    n_cells=flow.nCells(),
    wall_s=time.time() - t_start,
    history=hist,
    first_crack_h=first_crack[0],
    first_open_h=first_open[0],
    crack_map=crack_map() if MODE == "coupled" else None,
    params=dict(
        law=LAW,
        coh=COH,
        pack=PACK,
        msr=flow.matricSuctionRatio,
        S0=S0,
        S_TOP=S_TOP,
        Po=PO,
        lmbda=LMBDA,
        poro=PORO,
        k_over_mu=K_OVER_MU,
        time_scale=TIME_SCALE,
        young=YOUNG,
        gamma=GAMMA,
        alpham=ALPHAM,
        betam=BETAM,
        resid_ap=RESID_AP,
    ),
)
json.dump(summary, open(OUT + "/summary.json", "w"), indent=1)
print("done: %s, wall %.1f s, cells %d" % (MODE, time.time() - t_start, flow.nCells()))
