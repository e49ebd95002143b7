"""concretedem.perforation and cdem perforation: the Lambert-Jonas law and its fit, the
modified NDRC formula (its branches meet, its ballistic limit is where the perforation
thickness equals the slab's), the experiment's fit against the ballistic limit Hanchak et al.
report (about 350 m/s), and the command's tables and errors."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from concretedem import perforation as pf

CDEM = Path(__file__).resolve().parents[2] / "tools" / "cdem"


def perforation(cwd, *args):
    """cdem perforation ARGS run in cwd: the finished process (output captured as text)."""
    return subprocess.run([sys.executable, str(CDEM), "perforation", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def test_lambert_jonas_law_and_its_fit_recover_known_parameters():
    vs = np.array([250.0, 300.0, 340.0, 400.0, 500.0, 700.0, 1000.0])
    a, p, vbl = 0.93, 2.4, 330.0
    vr = pf.lambert_jonas(vs, a, p, vbl)
    assert vr[0] == vr[1] == 0.0
    assert vr[3] == pytest.approx(a * (400.0 ** p - vbl ** p) ** (1 / p), rel=1e-14)
    fa, fp, fv = pf.fit_lambert_jonas(vs, vr)
    assert (fa, fp, fv) == pytest.approx((a, p, vbl), rel=1e-4)
    # a and p held: only v_bl is fitted
    vr2 = pf.lambert_jonas(vs, 1.0, 2.0, 310.0)
    assert pf.fit_lambert_jonas(vs, vr2, fix_a=1.0, fix_p=2.0)[2] == pytest.approx(310.0,
                                                                                   rel=1e-6)
    with pytest.raises(ValueError, match="two perforating shots"):
        pf.fit_lambert_jonas([300.0, 400.0], [0.0, 50.0])


def test_the_experiment_s_fit_gives_its_ballistic_limit():
    h = pf.HANCHAK_48
    _, _, vbl = pf.fit_lambert_jonas(h["striking"], h["residual"])
    assert vbl == pytest.approx(h["ballistic_limit"], rel=0.03)
    assert 301.0 < vbl < 360.0         # between the last stop and the first perforation


def test_modified_ndrc_branches_meet_and_its_ballistic_limit_perforates_the_slab():
    d, M, fc, n = 0.0254, 0.5, 48e6, pf.NOSE_FACTORS["sharp"]
    # G as written, at one velocity
    V = 400.0
    G = 3.8e-5 * n * M / (d * math.sqrt(fc)) * (V / d) ** 1.8
    x = pf.ndrc_penetration(M, d, V, fc, n)
    assert x == pytest.approx(d * (G + 1 if G > 1 else 2 * math.sqrt(G)), rel=1e-14)
    # the penetration's branches meet at G = 1 (x = 2 d)
    V1 = d * (1.0 / (3.8e-5 * n * M / (d * math.sqrt(fc)))) ** (1 / 1.8)
    assert pf.ndrc_penetration(M, d, V1 * (1 - 1e-9), fc, n) == pytest.approx(2 * d, rel=1e-6)
    assert pf.ndrc_penetration(M, d, V1 * (1 + 1e-9), fc, n) == pytest.approx(2 * d, rel=1e-6)
    # the perforation thickness's branches nearly meet at x = 1.35 d (as published)
    below = pf.ndrc_perforation_thickness(1.35 * d * (1 - 1e-9), d)
    above = pf.ndrc_perforation_thickness(1.35 * d * (1 + 1e-9), d)
    assert below == pytest.approx(above, rel=2e-3)
    assert pf.ndrc_perforation_thickness(14 * d, d) is None
    vbl = pf.ndrc_ballistic_limit(M, d, 0.178, fc, n)
    e = pf.ndrc_perforation_thickness(pf.ndrc_penetration(M, d, vbl, fc, n), d)
    assert e == pytest.approx(0.178, rel=1e-9)
    _, vr = pf.ndrc_residual([vbl * 0.9, 2 * vbl], M, d, 0.178, fc, n)
    assert vr[0] == 0.0 and vr[1] == pytest.approx(math.sqrt(3) * vbl, rel=1e-9)


def test_cdem_perforation_tabulates_shots_and_stops_on_a_bad_file(tmp_path):
    (tmp_path / "shots.csv").write_text("striking,residual,run time\n360,50,600\n606,470,500\n"
                                        "1058,960,400\n")
    proc = perforation(tmp_path, "--shots", "shots.csv", "--out", "p")
    assert proc.returncode == 0, proc.stderr
    md = (tmp_path / "p.md").read_text()
    assert "| 606 | 449 | 490 | 470 | 500 |" in md
    assert "| predicted |" in md and (tmp_path / "p.png").stat().st_size > 10000
    (tmp_path / "bad.csv").write_text("360 50\n606 x\n")
    proc = perforation(tmp_path, "--shots", "bad.csv")
    assert proc.returncode == 2 and "bad.csv:2" in proc.stderr


def test_cdem_perforation_reads_the_runs_summary_lines(tmp_path):
    for vs, vr in ((434, 180.5), (606, 430.0), (301, -3.0)):
        (tmp_path / f"slab-{vs}.log").write_text(
            f"Loop time of 100.5 on 2 procs for 10 steps\nLoop time of 0.5 on 2 procs\n"
            f"perforation: striking {vs} m/s, residual {vr} m/s, depth 0.3 m\n")
    proc = perforation(tmp_path, "--runs", "slab-434.log", "slab-606.log", "slab-301.log",
                       "--out", "r")
    assert proc.returncode == 0, proc.stderr
    md = (tmp_path / "r.md").read_text()
    assert "| 434 | 214 | 248 | 180 | 101 |" in md or "| 434 | 214 | 248 | 181 | 101 |" in md
    assert "| 301 | 0 | 0 | 0 | 101 |" in md          # a bounce counts as 0
    # two perforating shots: v_bl alone (a = 1, p = 2), within the shots' bracket
    assert "predicted (a = 1, p = 2 held: fewer than three perforating shots) | 1.000 | 2.000" in md
    assert ("between 301 m/s (the fastest shot that stopped) and 434 m/s (the slowest that "
            "perforated)") in md

    def shot_749(name, vr, depth, t, ending):
        """a 749 m/s run's summary line beside the 606 and 434 m/s runs: the cdem process
        and its table"""
        (tmp_path / f"{name}.log").write_text(
            f"perforation: striking 749 m/s, residual {vr} m/s, depth {depth} m, supports held, "
            f"10 steps, {t} s, out of the slab {ending}\n")
        proc = perforation(tmp_path, "--runs", f"{name}.log", "slab-606.log", "slab-434.log",
                           "--out", name[0])
        return proc, (tmp_path / f"{name[0]}.md").read_text()

    # faster than 5 % of its striking velocity: it has not stopped, the run ended at tend:
    # undecided, left out of the fits and the bracket
    proc, md = shot_749("inside", 47.3, 0.16, 0.0012, "no")
    assert proc.returncode == 0 and "still in the slab" in proc.stdout
    assert "| 749 | 615 | 659 | in the slab at the end, moving at 47 |" in md
    assert "between 434 m/s" not in md and "below 434 m/s (every shot perforated)" in md
    proc, md = shot_749("stopped", 20.1, 0.09, 0.0012, "no")
    assert proc.returncode == 0 and "stopped in the slab" in proc.stdout
    assert "| 749 | 615 | 659 | 0 |" in md
    proc, md = shot_749("through", 46.6, 0.25, 0.003, "through")
    assert proc.returncode == 0 and "counted as perforating at 46.6 m/s" in proc.stdout
    assert "| 749 | 615 | 659 | 47 |" in md
    (tmp_path / "unfinished.log").write_text("Loop time of 1 on 1 procs\n")
    proc = perforation(tmp_path, "--runs", "unfinished.log")
    assert proc.returncode == 2 and "unfinished.log: no 'perforation: striking" in proc.stderr


def test_crater_diameter_of_a_damaged_disc_and_a_run_s_dump(tmp_path):
    """A face layer on a 1 mm grid with the elements within 20 mm of the axis detached: the
    crater is 40 mm across to the ring width; elements deeper than `depth` do not count. From
    a run's dump: the first frame's positions, the last frame's damage and displacements."""
    g = np.arange(-0.05, 0.0505, 0.001)
    X, Y = np.meshgrid(g, g)
    x, y = X.ravel(), Y.ravel()
    z = np.zeros_like(x)
    detached = np.hypot(x, y) < 0.020
    assert pf.crater_diameter(x, y, z, detached, 0.0, 0.005, 0.0025) == pytest.approx(0.040,
                                                                                     abs=0.005)
    assert pf.crater_diameter(x, y, z, np.zeros_like(detached), 0.0, 0.005, 0.0025) == 0.0
    with pytest.raises(ValueError, match="no element within"):
        pf.crater_diameter(x, y, z + 1.0, detached, 0.0, 0.005, 0.0025)
    # two frames: a top face at z = 0.1 with a 10 mm crater (damage), an exit face at z = 0
    # with a 30 mm one (the elements moved by 10 mm)
    n = x.size
    ids = np.arange(1, 2 * n + 1)
    X0 = np.concatenate([x, x]); Y0 = np.concatenate([y, y])
    Z0 = np.concatenate([np.full(n, 0.1), np.zeros(n)])
    r = np.hypot(X0, Y0)
    dmg = np.where((Z0 > 0.05) & (r < 0.005), 1.0, 0.0)
    Z1 = Z0 - np.where((Z0 < 0.05) & (r < 0.015), 0.01, 0.0)

    def frame(step, zz, d):
        rows = "\n".join(f"{i} 1 0.0005 {a!r} {b!r} {c!r} 0 0 0 {e!r}"
                         for i, a, b, c, e in zip(ids, X0, Y0, zz, d))
        return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(ids)}\nITEM: BOX BOUNDS "
                "mm mm mm\n-1 1\n-1 1\n-1 1\nITEM: ATOMS id type radius x y z vx vy vz "
                f"c_damage\n{rows}\n")
    (tmp_path / "shot.dump").write_text(frame(0, Z0, np.zeros_like(dmg)) + frame(100, Z1, dmg))
    from concretedem.lammpsio import read_dump
    entrance, exit_ = pf.craters(read_dump(tmp_path / "shot.dump"))
    assert entrance == pytest.approx(0.010, abs=0.005)
    assert exit_ == pytest.approx(0.030, abs=0.005)


def test_forrestal_nose_factor_s_and_the_tunnel_resistance_of_a_synthetic_run(tmp_path):
    """N of an ogive: 1/4 - 1/(24 psi^2) ... at psi = 3: 23/216; S of Frew et al. at 48 MPa.
    A synthetic run whose force is pi a^2 (R0 + N rho V^2) over the whole tunnel, with the
    projectile decelerating by it, gives back R0; a stretch where it coasts with no force
    in a cavity weighs by the distance it travels, not by its time; a run that never
    touches gives None."""
    assert pf.ogive_nose_factor(3.0) == pytest.approx(23.0 / 216.0, rel=1e-14)
    assert pf.ogive_nose_factor(0.5) == pytest.approx(0.5, rel=1e-14)  # a hemisphere
    with pytest.raises(ValueError, match="psi >= 0.5"):
        pf.ogive_nose_factor(0.3)
    assert pf.forrestal_s(48e6) == pytest.approx(82.6 * 48.0 ** -0.544, rel=1e-14)
    assert 9.9 < pf.forrestal_s(48e6) < 10.2
    h = pf.HANCHAK_48
    d, H, rho, crh, m = h["diameter"], h["thickness"], h["rho"], h["crh"], h["mass"]
    area = math.pi * (0.5 * d) ** 2
    n = pf.ogive_nose_factor(crh)
    r0 = 912e6
    # integrate m dv/dt = -A (R0 + N rho v^2) from 800 m/s with a gap of 1 mm before contact
    dt, x, v = 2e-8, 0.0, 800.0
    xs, vs, fs = [], [], []
    while x < 1e-3 + H and v > 0:
        f = -area * (r0 + n * rho * v * v) if x >= 1e-3 else 0.0
        xs.append(x); vs.append(v); fs.append(f)
        v += f / m * dt
        x += v * dt
    mean, std, vmean, depth = pf.tunnel_resistance(xs, vs, fs, d, H, rho, crh)
    assert mean == pytest.approx(r0, rel=1e-9) and std < 1e-6 * r0
    assert depth == pytest.approx(H - 4 * d, abs=2 * 800.0 * dt)
    assert 0 < vmean < 800.0
    # the same with a coasting stretch (zero force, slow) in the middle of the tunnel: by
    # distance it is 10 mm of 76 at R = -N rho V^2, however long it lasts
    k = int(np.searchsorted(xs, 0.08))
    xs2 = xs[:k] + list(xs[k] + np.linspace(0.0, 0.01, 10001)) + list(np.array(xs[k:]) + 0.01)
    vs2 = vs[:k] + [1.0] * 10001 + vs[k:]
    fs2 = fs[:k] + [0.0] * 10001 + fs[k:]
    mean2 = pf.tunnel_resistance(xs2, vs2, fs2, d, H, rho, crh)[0]
    w = 0.01 / (H - 4 * d)
    assert mean2 == pytest.approx((1 - w) * r0 - w * n * rho * 1.0, rel=0.01)
    assert pf.tunnel_resistance([0.0, 0.1], [800.0, 800.0], [0.0, 0.0], d, H, rho, crh) is None
    # cdem perforation --runs: the table beside the log's series (PREFIX.txt)
    rows = "\n".join(f"{10 * i} {i * dt!r} 0.0 {v!r} {f!r} {x!r} 5 0"
                     for i, (x, v, f) in enumerate(zip(xs, vs, fs)))
    (tmp_path / "slab-800-held.txt").write_text(
        "# Time-averaged data for fix series\n# TimeStep v_t f_shot[1] f_shot[2] f_shot[3] "
        f"f_shot[4] f_shot[5] c_links[3]\n{rows}\n")
    (tmp_path / "slab-800-held.log").write_text(
        "perforation: striking 800 m/s, residual 0 m/s, depth 0.1 m, supports held, 10 steps, "
        "0.001 s, out of the slab no\n")
    proc = perforation(tmp_path, "--runs", "slab-800-held.log", "--out", "f")
    assert proc.returncode == 0, proc.stderr
    md = (tmp_path / "f.md").read_text()
    s_fc = pf.forrestal_s(48e6) * 48e6
    assert f"| 912 +- 0 | {r0 / 48e6:.1f} | {r0 / s_fc:.2f} |" in md


def test_the_energy_balance_of_a_run_s_series(tmp_path):
    """pf.energy_balance: the projectile of 0.5 kg at 600 m/s (90 kJ) slows to 200 m/s (10 kJ
    left, 80 kJ lost); the last row's terms, 20 / 1 / 10 / 2 / 3 / 4 / 39 kJ, sum to 79 kJ:
    the error is -1 kJ. A series without the energy columns gives None; cdem perforation
    --runs tabulates the shares in % of the 80 kJ."""
    def row(step, v, terms):
        return [step, 1e-7 * step, 0.1, v, -1e5, 0.01, 3, 100, 0.25 * v * v] + list(terms)
    terms = [20e3, 1e3, 10e3, 2e3, 3e3, 4e3, 39e3]
    rows = [row(10, 600.0, [0.0] * 7), row(20, 400.0, [5e3] * 7), row(30, 200.0, terms)]
    lost, parts, error = pf.energy_balance(rows)
    assert lost == pytest.approx(80e3, rel=1e-12)
    assert parts["friction on the projectile"] == 20e3 and parts["friction in the slab"] == 39e3
    assert error == pytest.approx(-1e3, rel=1e-9)
    assert pf.energy_balance([r[:8] for r in rows]) is None
    (tmp_path / "slab-600-held.txt").write_text(
        "# Time-averaged data for fix series\n"
        + "\n".join(" ".join(repr(x) for x in r) for r in rows) + "\n")
    (tmp_path / "slab-600-held.log").write_text(
        "perforation: striking 600 m/s, residual 200 m/s, depth 0.2 m, supports held, 30 steps, "
        "0.001 s, out of the slab yes\n")
    proc = perforation(tmp_path, "--runs", "slab-600-held.log", "--out", "e")
    assert proc.returncode == 0, proc.stderr
    md = (tmp_path / "e.md").read_text()
    # friction on it 25 %, in the slab 48.8 %, damage 5 %, kinetic 15 %, elastic 5 %, -1.25 %
    assert "| slab-600-held | 600 | 80.0 | 25.0 | 48.8 | 5.0 | 15.0 | 5.0 | -1.25 |" in md, md
