# A peer for doc/confinement.md: YADE's CPM concrete model (pkg/dem/ConcretePM.cpp) in the same
# confined compression as examples/calibration/in.triaxial, on the same LAMMPS data file: a
# membrane pressure (radial forces p A_lat r_i^2 / sum r^2 on the bodies within one largest
# radius of the lateral surface, A_lat = 2 PI R H of the current radius and height), ramped
# with the hydrostatic axial strain eps_h = p (1 - 2 nu) / E of the platens (one largest radius
# thick, free across the axis), then axial compression at that pressure; the axial strain over
# the inner gauge (slices at 1/4 and 3/4 of the height), the lateral strain of the surface band
# in the middle half. The curve file has in.triaxial's columns, so that `cdem triaxial --reuse`
# reads it:
#
#   mkdir -p cpm/p-0.1 && cd cpm/p-0.1 && CPM_PRESSURE=4.2e6 CPM_DATA=../../examples/specimens/spalling.data \
#     yade -n -j1 -x ../../tools/peers/yade_cpm_triaxial.py
#
# Environment: CPM_PRESSURE (Pa, 0), CPM_E and CPM_NU (the hydrostatic stage's E and nu:
# 34.6e9 and 0.2, what this recipe measures), CPM_DATA, CPM_OUT (triaxial.curve), CPM_RATE
# (1/s, 1), CPM_LENGTH, CPM_RADIUS (0.12 m, 0.02 m), CPM_RECORD (steps between rows, 100),
# CPM_MAX_STRAIN (1.2e-2), CPM_STOP (0.7 of the peak of sigma1 - sigma3), CPM_MEMBRANE_EVERY
# and CPM_DRIVE_EVERY (steps between renewals of the membrane's forces and of the platens'
# speeds, 10 each: the platens' axial speed is blocked, it holds in between), and the CpmMat
# values of yade_cpm_uniaxial.py.
import math
import os
import sys

from yade import O
from yade.wrapper import (CpmMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_CpmMat_CpmMat_CpmPhys,
                          Law2_ScGeom_CpmPhys_Cpm, NewtonIntegrator, PyRunner)
from yade import utils
from yade import Vector3

env = os.environ.get
data = env("CPM_DATA")
if not data or not os.path.isfile(data):
    sys.exit(f"yade_cpm_triaxial.py: CPM_DATA '{data}' is not a file")
pressure = float(env("CPM_PRESSURE", "0"))
if pressure < 0:
    sys.exit(f"yade_cpm_triaxial.py: CPM_PRESSURE {pressure} Pa must be >= 0")
E_h, nu_h = float(env("CPM_E", "34.6e9")), float(env("CPM_NU", "0.2"))
out = env("CPM_OUT", "triaxial.curve")
rate = float(env("CPM_RATE", "1.0"))
max_strain = float(env("CPM_MAX_STRAIN", "1.2e-2"))
stop = float(env("CPM_STOP", "0.7"))

mat = O.materials.append(CpmMat(
    young=float(env("CPM_YOUNG", "26.5e9")), poisson=float(env("CPM_POISSON", "0.2")),
    epsCrackOnset=float(env("CPM_EPS0", "7.76e-5")), sigmaT=float(env("CPM_SIGMAT", "3.0e6")),
    relDuctility=float(env("CPM_DUCTILITY", "30")),
    frictionAngle=math.atan(float(env("CPM_TANPHI", "0.8"))), density=2350))

atoms, in_atoms = [], False
with open(data) as f:
    for line in f:
        words = line.split("#")[0].split()
        if line.startswith("Atoms"):
            in_atoms = True
            continue
        if in_atoms and words and words[0][0].isalpha():
            break
        if in_atoms and len(words) >= 7:
            atoms.append([float(w) for w in words[:7]])
for a in atoms:
    r = 0.5 * a[2]
    b = utils.sphere((a[4], a[5], a[6]), r, material=mat)
    b.state.mass = a[3] * 4.0 / 3.0 * math.pi * r ** 3
    b.state.inertia = (0.4 * b.state.mass * r * r,) * 3
    O.bodies.append(b)

zs = [b.state.pos[2] for b in O.bodies]
zlo, zhi = min(zs), max(zs)
rmax = max(b.shape.radius for b in O.bodies)
length = float(env("CPM_LENGTH", "0.12"))
R = float(env("CPM_RADIUS", "0.02"))
area = math.pi * R * R
bot = [b.id for b in O.bodies if b.state.pos[2] <= zlo + rmax]
top = [b.id for b in O.bodies if b.state.pos[2] >= zhi - rmax]
zq1, zq3 = 0.75 * zlo + 0.25 * zhi, 0.25 * zlo + 0.75 * zhi
q1 = [b.id for b in O.bodies if abs(b.state.pos[2] - zq1) <= 0.5 * rmax]
q3 = [b.id for b in O.bodies if abs(b.state.pos[2] - zq3) <= 0.5 * rmax]
zmid = 0.5 * (zlo + zhi)
xc = sum(b.state.pos[0] for b in O.bodies) / len(O.bodies)
yc = sum(b.state.pos[1] for b in O.bodies) / len(O.bodies)


def raxis(p):
    return math.hypot(p[0] - xc, p[1] - yc)


reach = max(raxis(b.state.pos) for b in O.bodies)
skin = [b.id for b in O.bodies if raxis(b.state.pos) > reach - rmax]
r2sum = sum(O.bodies[i].shape.radius ** 2 for i in skin)
band = [b.id for b in O.bodies if raxis(b.state.pos) > R - 4.0 * rmax
        and abs(b.state.pos[2] - zmid) < 0.25 * length]
ref = {b.id: tuple(b.state.pos) for b in O.bodies}
zcm = lambda ids: sum(ref[i][2] for i in ids) / len(ids)    # noqa: E731
gauge_platens = zcm(top) - zcm(bot)

eps_h = pressure * (1.0 - 2.0 * nu_h) / E_h
t_h = 2.0 * eps_h / rate
v_h = 0.5 * length * eps_h / t_h if t_h > 0 else 0.0
v_ax = 0.5 * length * rate
t_ramp = 1e-4 / rate
for i in bot + top:
    O.bodies[i].state.blockedDOFs = "zXYZ"

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5, label="aabb")]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5, label="geom")],
                    [Ip2_CpmMat_CpmMat_CpmPhys()], [Law2_ScGeom_CpmPhys_Cpm()]),
    NewtonIntegrator(damping=float(env("CPM_DAMPING", "0.4"))),
    PyRunner(iterPeriod=int(env("CPM_DRIVE_EVERY", "10")), command="drive()"),
    PyRunner(iterPeriod=int(env("CPM_MEMBRANE_EVERY", "10")), command="membrane()"),
    PyRunner(iterPeriod=int(env("CPM_RECORD", "100")), command="record()"),
]
O.dt = 0.8 * utils.PWaveTimeStep()
O.step()
aabb.aabbEnlargeFactor = -1
geom.interactionDetectionFactor = 1.0
nlinks = sum(1 for i in O.interactions if i.isReal)
print(f"yade_cpm_triaxial: {len(O.bodies)} spheres, {nlinks} links, {len(skin)} membrane "
      f"bodies, dt {O.dt:.4g} s, sigma3 {pressure:g} Pa")

gauge0 = (sum(ref[i][2] for i in q3) / len(q3)) - (sum(ref[i][2] for i in q1) / len(q1))
state = {"peak": 0.0, "step": 0}
outf = open(out, "w")
outf.write("# Time-averaged data for fix curve (yade_cpm_triaxial.py)\n# TimeStep v_t v_stage "
           "v_strain_gauge v_strain_platens v_sigma1 v_p v_lateral_strain v_membrane_check "
           "c_links[3] c_links[4] c_links[1]\n")


def displacement(ids):
    return sum(O.bodies[i].state.pos[2] - ref[i][2] for i in ids) / len(ids)


def drive():
    t = O.time
    if t < t_h:
        v = v_h
    else:
        v = v_ax * min((t - t_h) / t_ramp, 1.0)
    for i in bot:
        O.bodies[i].state.vel = (O.bodies[i].state.vel[0], O.bodies[i].state.vel[1], v)
    for i in top:
        O.bodies[i].state.vel = (O.bodies[i].state.vel[0], O.bodies[i].state.vel[1], -v)


def membrane():
    """The membrane's permanent forces, renewed every CPM_MEMBRANE_EVERY steps (10)."""
    t = O.time
    p = pressure * (min(t / t_h, 1.0) if t_h > 0 else 1.0)
    cx = sum(b.state.pos[0] for b in O.bodies) / len(O.bodies)
    cy = sum(b.state.pos[1] for b in O.bodies) / len(O.bodies)
    dr = 0.0
    for i in skin:
        x0, y0, _ = ref[i]
        q = O.bodies[i].state.pos
        r0 = math.hypot(x0 - xc, y0 - yc) + 1e-30
        dr += ((q[0] - x0) * (x0 - xc) + (q[1] - y0) * (y0 - yc)) / r0
    height = length - (displacement(bot) - displacement(top))
    alat = 2.0 * math.pi * (R + dr / len(skin)) * height
    total = 0.0
    for i in skin:
        q = O.bodies[i].state.pos
        rr = math.hypot(q[0] - cx, q[1] - cy) + 1e-30
        f = p * alat * O.bodies[i].shape.radius ** 2 / r2sum
        total += f
        O.forces.setPermF(i, Vector3(-f * (q[0] - cx) / rr, -f * (q[1] - cy) / rr, 0.0))
    state["p"], state["check"] = p, (total / (p * alat) if p > 0 else 1.0)


def record():
    t = O.time
    stage = 1 if t >= t_h else 0
    fb = sum(O.forces.f(i)[2] for i in bot)
    ft = sum(O.forces.f(i)[2] for i in top)
    sigma1 = (ft - fb) / (2.0 * area)
    strain_platens = (displacement(bot) - displacement(top)) / gauge_platens
    g = (sum(O.bodies[i].state.pos[2] for i in q3) / len(q3)) - \
        (sum(O.bodies[i].state.pos[2] for i in q1) / len(q1))
    strain = (gauge0 - g) / gauge0
    lat = 0.0
    for i in band:
        x0, y0, _ = ref[i]
        q = O.bodies[i].state.pos
        dx, dy = x0 - xc, y0 - yc
        lat += ((q[0] - x0) * dx + (q[1] - y0) * dy) / (dx * dx + dy * dy + 1e-30)
    lat /= len(band)
    damaged = broken = 0
    for I in O.interactions:
        if not I.isReal:
            continue
        w = I.phys.omega
        if w > 0.99:
            broken += 1
        elif w > 0.0:
            damaged += 1
    p = state.get("p", 0.0)
    outf.write(f"{O.iter} {t:.8g} {stage} {strain:.8g} {strain_platens:.8g} {sigma1:.8g} "
               f"{p:.8g} {lat:.8g} {state.get('check', 1.0):.8g} {broken} {damaged} {nlinks}\n")
    outf.flush()
    dev = sigma1 - p
    if stage:
        state["peak"] = max(state["peak"], dev)
    if strain_platens >= max_strain + eps_h or \
            (stage and t > t_h + t_ramp and state["peak"] > 0 and dev < stop * state["peak"]):
        outf.close()
        O.pause()


O.run()
O.wait()
print(f"yade_cpm_triaxial: sigma3 {pressure:g} Pa, peak of sigma1 - sigma3 "
      f"{state['peak'] / 1e6:.3f} MPa")
