# A peer for doc/compression.md: YADE's CPM concrete model (Smilauer; pkg/dem/ConcretePM.cpp)
# in the same quasi-static uniaxial test as examples/calibration/in.uniaxial runs with the
# shipped files (platens one largest radius thick moved at opposite axial speeds, free across
# the axis; axial strain over the inner gauge: slices at 1/4 and 3/4 of the height; lateral
# strain of the surface band in the middle half), on the same LAMMPS data file.
#
#   CPM_MODE=compression CPM_DATA=examples/specimens/spalling.data CPM_OUT=cpm_c.curve \
#     yade -n -j1 -x tools/peers/yade_cpm_uniaxial.py
#
# Environment: CPM_MODE (compression | tension), CPM_DATA, CPM_OUT, CPM_RATE (1/s, 0.5),
# CPM_LENGTH, CPM_RADIUS, CPM_AREA (the specimen: 0.12 m, 0.02 m, pi 0.02^2 m2), CPM_RECORD
# (steps between rows, 100),
# CPM_MAX_STRAIN (8e-3 compression, 1.5e-3 tension), CPM_STOP (stop once the stress falls
# below this fraction of its peak: 0.4 compression, 0.03 tension), and the CpmMat values
# CPM_YOUNG 26.5e9, CPM_POISSON 0.2, CPM_EPS0 7.76e-5 (epsCrackOnset), CPM_SIGMAT 3.0e6,
# CPM_DUCTILITY 30, CPM_TANPHI 0.8 (the recipe of shared notes: measured E 34.6 GPa, ft 3.99 MPa
# on spalling.data), CPM_DAMPING 0.4. Output columns: time, strain (inner gauge), stress,
# lateral strain, damaged links (omega > 0), links with omega > 0.99, strain of the platens,
# links. A LAMMPS atom_style sphere data file: id type diameter density x y z.
import math
import os
import sys

from yade import O
from yade.wrapper import (CpmMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_CpmMat_CpmMat_CpmPhys,
                          Law2_ScGeom_CpmPhys_Cpm, NewtonIntegrator, PyRunner)
from yade import utils

env = os.environ.get
mode = env("CPM_MODE", "compression")
if mode not in ("compression", "tension"):
    sys.exit(f"yade_cpm_uniaxial.py: CPM_MODE '{mode}' must be compression or tension")
data = env("CPM_DATA")
if not data or not os.path.isfile(data):
    sys.exit(f"yade_cpm_uniaxial.py: CPM_DATA '{data}' is not a file")
out = env("CPM_OUT", f"cpm_{mode}.curve")
rate = float(env("CPM_RATE", "0.5"))
max_strain = float(env("CPM_MAX_STRAIN", "8e-3" if mode == "compression" else "1.5e-3"))
stop = float(env("CPM_STOP", "0.4" if mode == "compression" else "0.03"))
sign = 1.0 if mode == "compression" else -1.0

mat = O.materials.append(CpmMat(
    young=float(env("CPM_YOUNG", "26.5e9")), poisson=float(env("CPM_POISSON", "0.2")),
    epsCrackOnset=float(env("CPM_EPS0", "7.76e-5")), sigmaT=float(env("CPM_SIGMAT", "3.0e6")),
    relDuctility=float(env("CPM_DUCTILITY", "30")),
    frictionAngle=math.atan(float(env("CPM_TANPHI", "0.8"))), density=2350))

# the data file's atoms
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
radius = {int(a[0]): 0.5 * a[2] for a in atoms}
for a in atoms:
    r = 0.5 * a[2]
    b = utils.sphere((a[4], a[5], a[6]), r, material=mat)
    b.state.mass = a[3] * 4.0 / 3.0 * math.pi * r ** 3
    b.state.inertia = (0.4 * b.state.mass * r * r,) * 3
    O.bodies.append(b)

zs = [b.state.pos[2] for b in O.bodies]
zlo, zhi = min(zs), max(zs)
rmax = max(b.shape.radius for b in O.bodies)
length = float(env("CPM_LENGTH", "0.12"))    # the specimen's nominal length (m)
area = float(env("CPM_AREA", str(math.pi * 0.02 ** 2)))
R = float(env("CPM_RADIUS", "0.02"))
bot = [b.id for b in O.bodies if b.state.pos[2] <= zlo + rmax]
top = [b.id for b in O.bodies if b.state.pos[2] >= zhi - rmax]
zq1, zq3 = 0.75 * zlo + 0.25 * zhi, 0.25 * zlo + 0.75 * zhi
q1 = [b.id for b in O.bodies if abs(b.state.pos[2] - zq1) <= 0.5 * rmax]
q3 = [b.id for b in O.bodies if abs(b.state.pos[2] - zq3) <= 0.5 * rmax]
zmid = 0.5 * (zlo + zhi)
xc = sum(b.state.pos[0] for b in O.bodies) / len(O.bodies)
yc = sum(b.state.pos[1] for b in O.bodies) / len(O.bodies)
surface = [b.id for b in O.bodies
           if math.hypot(b.state.pos[0] - xc, b.state.pos[1] - yc) > R - 4.0 * rmax
           and abs(b.state.pos[2] - zmid) < 0.25 * length]
ref = {b.id: tuple(b.state.pos) for b in O.bodies}

vmax = 0.5 * rate * length
ramp = 2e-4 / rate if mode == "compression" else 2e-5 / rate
for i in bot + top:
    O.bodies[i].state.blockedDOFs = "zXYZ"

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5, label="aabb")]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5, label="geom")],
                    [Ip2_CpmMat_CpmMat_CpmPhys()], [Law2_ScGeom_CpmPhys_Cpm()]),
    NewtonIntegrator(damping=float(env("CPM_DAMPING", "0.4"))),
    PyRunner(iterPeriod=1, command="drive()"),
    PyRunner(iterPeriod=int(env("CPM_RECORD", "100")), command="record()"),
]
O.dt = 0.8 * utils.PWaveTimeStep()
O.step()
# links within 1.5 (Ra + Rb) at the start, contacts only afterwards (CPM's usual practice)
aabb.aabbEnlargeFactor = -1
geom.interactionDetectionFactor = 1.0
nlinks = sum(1 for i in O.interactions if i.isReal)
print(f"yade_cpm_uniaxial: {len(O.bodies)} spheres, {nlinks} links, dt {O.dt:.4g} s")

gauge0 = (sum(ref[i][2] for i in q3) / len(q3)) - (sum(ref[i][2] for i in q1) / len(q1))
peak = 0.0
outf = open(out, "w")
outf.write("# time strain stress lateral damaged omega>0.99 strain_platens links\n")


def drive():
    t = O.time
    v = vmax * min(t / ramp, 1.0)
    for i in bot:
        O.bodies[i].state.vel = (O.bodies[i].state.vel[0], O.bodies[i].state.vel[1], sign * v)
    for i in top:
        O.bodies[i].state.vel = (O.bodies[i].state.vel[0], O.bodies[i].state.vel[1], -sign * v)


def record():
    global peak
    fb = sum(O.forces.f(i)[2] for i in bot)
    ft = sum(O.forces.f(i)[2] for i in top)
    stress = sign * (ft - fb) / (2.0 * area)
    zb = sum(O.bodies[i].state.pos[2] - ref[i][2] for i in bot) / len(bot)
    zt = sum(O.bodies[i].state.pos[2] - ref[i][2] for i in top) / len(top)
    strain_platens = sign * (zb - zt) / length
    g = (sum(O.bodies[i].state.pos[2] for i in q3) / len(q3)) - \
        (sum(O.bodies[i].state.pos[2] for i in q1) / len(q1))
    strain = sign * (gauge0 - g) / gauge0
    lat = 0.0
    for i in surface:
        x0, y0, _ = ref[i]
        p = O.bodies[i].state.pos
        dx, dy = x0 - xc, y0 - yc
        lat += ((p[0] - x0) * dx + (p[1] - y0) * dy) / (dx * dx + dy * dy + 1e-30)
    lat /= len(surface)
    damaged = broken = 0
    for I in O.interactions:
        if not I.isReal:
            continue
        w = I.phys.omega
        if w > 0.0:
            damaged += 1
        if w > 0.99:
            broken += 1
    outf.write(f"{O.time:.8g} {strain:.8g} {stress:.8g} {lat:.8g} {damaged} {broken} "
               f"{strain_platens:.8g} {nlinks}\n")
    outf.flush()
    peak = max(peak, stress)
    past_ramp = O.time > ramp
    if strain_platens >= max_strain or (past_ramp and peak > 0 and stress < stop * peak):
        outf.close()
        O.pause()


O.run()
O.wait()
print(f"yade_cpm_uniaxial: {mode} peak {peak / 1e6:.3f} MPa")
