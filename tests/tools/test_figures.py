"""The figures a reviewer reads: every panel's labels inside the canvas (the tight bounding box
of each axes within the figure), the damage maps with the same limits in the panels of one
specimen, the spalling map with damage and velocity on the same current positions and the
rupture planes drawn where they are now, the spalling history over the active window with
the experiment's sigma_td and the paper's V_e as reference lines and the legends off the data.
The runs are the synthetic ones of test_spall.py (known planes, known velocities)."""

import numpy as np
import pytest

from concretedem import cli, figures, spall
from concretedem.commands import spall as spall_command
from concretedem.lammpsio import read_ave_chunk, read_dump, read_thermo, sorted_by_id
from concretedem.spall_reference import EXPERIMENTS, SIMULATIONS

from test_spall import AREA, PLANE_A, PLANE_B, write_chunk, write_dump, write_log

plt = figures.pyplot()

SHIFT = 4e-3    # the free side of plane B has moved 4 mm along +z in the last snapshot


@pytest.fixture
def spall_run(tmp_path):
    prefix = tmp_path / "BE12-rate"
    write_dump(f"{prefix}.dump")
    write_chunk(f"{prefix}.chunk")
    write_log(tmp_path / "BE12-rate.log")
    frames = read_dump(f"{prefix}.dump")
    last = frames[-1]["columns"]
    last["z"] = np.where(last["z"] > PLANE_B["z"], last["z"] + SHIFT, last["z"])
    text = (tmp_path / "BE12-rate.log").read_text()
    r = spall.analyse(frames, read_ave_chunk(f"{prefix}.chunk"),
                      read_thermo(tmp_path / "BE12-rate.log"), text, area=AREA)
    assert len(r["planes"]) == 2
    return frames, r


def labels_outside_canvas(fig):
    """The axes (with their labels, ticks, titles, legends) that stick out of the figure."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    canvas = fig.bbox
    out = []
    for ax in fig.axes:
        box = ax.get_tightbbox(renderer)
        if (box.x0 < canvas.x0 - 1 or box.y0 < canvas.y0 - 1 or box.x1 > canvas.x1 + 1
                or box.y1 > canvas.y1 + 1):
            out.append((ax.get_title() or ax.get_ylabel(), box.bounds, canvas.bounds))
    return out


def test_the_labels_check_sees_a_label_cut_off():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.set_ylabel("a long label\nover lines\nthat does not fit", fontsize=30)
    assert labels_outside_canvas(fig)
    plt.close(fig)


def test_spall_map_damage_and_velocity_on_the_same_current_positions(spall_run):
    frames, r = spall_run
    fig = spall_command.map_figure("BE12-rate", frames, r)
    damage_ax, velocity_ax = fig.axes[0], fig.axes[1]     # [2] and [3]: their colour bars
    assert damage_ax.get_xlim() == velocity_ax.get_xlim()
    assert damage_ax.get_ylim() == velocity_ax.get_ylim()
    d_offsets = damage_ax.collections[0].get_offsets()
    v_offsets = velocity_ax.collections[0].get_offsets()
    np.testing.assert_array_equal(d_offsets, v_offsets)
    # the current positions: the free piece drawn SHIFT higher than it started
    assert d_offsets[:, 1].max() > 1e3 * sorted_by_id(frames[0])["z"].max() + 3.9
    assert not labels_outside_canvas(fig)
    plt.close(fig)


def test_spall_map_draws_the_rupture_planes_where_they_are_now(spall_run):
    frames, r = spall_run
    fig = spall_command.map_figure("BE12-rate", frames, r)
    first, last = sorted_by_id(frames[0]), sorted_by_id(frames[-1])
    expected = []
    for plane in (PLANE_A, PLANE_B):     # the slice of 2 mm around the plane, by initial z
        inside = np.abs(first["z"] - plane["z"]) < 1e-3
        m = last["radius"][inside] ** 3
        expected.append(1e3 * np.sum(m * last["z"][inside]) / np.sum(m))
    for ax in (fig.axes[0], fig.axes[1]):
        lines = sorted(line.get_ydata()[0] for line in ax.get_lines()
                       if line.get_gid() == "rupture plane")
        np.testing.assert_allclose(lines, sorted(expected), rtol=1e-12)
        lo, hi = ax.get_ylim()
        assert all(lo < z < hi for z in lines)
    # plane B's slice is split by the move: its line is between the pieces, above its start
    assert max(expected) > 1e3 * PLANE_B["z"] + 0.5
    plt.close(fig)


def test_spall_history_over_the_active_window_with_the_references(spall_run):
    frames, r = spall_run
    fig = spall_command.history_figure("BE12-rate", r)
    links_ax, stress_ax, velocity_ax = fig.axes[0], fig.axes[2], fig.axes[3]
    # the windows, not past the run's end: the links' 1.5 x the later of the last rupture
    # (70 us) and the time 95 % of them have broken; the stresses' 1.5 x the later of 300 us
    # and the last rupture
    t, broken = r["link_time"], r["link_broken"]
    end = max(t[-1], r["chunk_times"].max())
    t95 = t[np.argmax(broken >= 0.95 * broken[-1])]
    assert links_ax.get_xlim() == pytest.approx((0.0, 1e6 * min(1.5 * max(70e-6, t95), end)))
    assert stress_ax.get_xlim() == pytest.approx((0.0, 1e6 * min(1.5 * 300e-6, end)))
    sigma_td = [line.get_ydata()[0] for line in stress_ax.get_lines()
                if line.get_gid() == "reference sigma_td"]
    assert sigma_td == [pytest.approx(1e-6 * EXPERIMENTS["BE12"]["sigma_td"])]
    v_e = sorted(line.get_ydata()[0] for line in velocity_ax.get_lines()
                 if line.get_gid() == "reference V_e")
    assert v_e == sorted(SIMULATIONS[("BE12", "rate")]["V_e"])
    # the reference lines are within the axes
    assert stress_ax.get_ylim()[1] > sigma_td[0]
    assert velocity_ax.get_ylim()[1] > max(v_e)
    # legends off the data: outside their axes
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in (stress_ax, velocity_ax):
        legend = ax.get_legend()
        assert legend is not None
        box, frame = legend.get_window_extent(renderer), ax.get_window_extent(renderer)
        assert box.y1 <= frame.y0, f"{ax.get_title()}: the legend overlaps the axes"
    assert not labels_outside_canvas(fig)
    plt.close(fig)


def test_spall_profile_labels_inside(spall_run):
    frames, r = spall_run
    fig = spall_command.profile_figure("BE12-rate", frames, r)
    assert not labels_outside_canvas(fig)
    plt.close(fig)


def test_damage_map_sections_share_their_limits_and_labels_fit(tmp_path, monkeypatch):
    """cdem map of a cylinder that bulges at one end: the three sections have the same axes,
    which hold the widest one."""
    rng = np.random.default_rng(1)
    n = 600
    z = rng.uniform(0, 0.036, n)
    widening = 1.0 + 0.3 * (z > 0.025)
    phi = rng.uniform(0, 2 * np.pi, n)
    rad = 0.018 * np.sqrt(rng.uniform(0, 1, n)) * widening
    x, y = rad * np.cos(phi), rad * np.sin(phi)
    rows = "\n".join(f"{i + 1} 1 0.001 {x[i]:.9g} {y[i]:.9g} {z[i]:.9g} {rng.uniform():.4g}"
                     for i in range(n))
    (tmp_path / "a.dump").write_text(
        f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff ff\n"
        "-0.03 0.03\n-0.03 0.03\n0 0.036\nITEM: ATOMS id type radius x y z c_damage\n"
        + rows + "\n")
    shown = []
    monkeypatch.setattr(figures, "save", lambda fig, path: shown.append(fig) or path)
    args = cli.build_parser().parse_args(["map", str(tmp_path / "a.dump"), "--half-width",
                                          "3e-3", "-o", str(tmp_path / "map.png")])
    args.func(args)
    fig = shown[0]
    panels = [ax for ax in fig.axes if ax.get_title().startswith("section")]
    assert len(panels) == 3
    assert len({ax.get_xlim() for ax in panels}) == 1
    assert len({ax.get_ylim() for ax in panels}) == 1
    lo, hi = panels[0].get_xlim()
    widest = 1e3 * np.abs(x[(z > 0.025)]).max()
    assert hi >= widest and lo <= -widest
    cuts = [ax for ax in fig.axes if ax.get_title().startswith(("section", "axial"))]
    assert len(cuts) == 4
    assert all((ax.collections[0].norm.vmin, ax.collections[0].norm.vmax) == (0, 1)
               for ax in cuts)
    assert not labels_outside_canvas(fig)
    plt.close(fig)


def test_share_limits_takes_the_union():
    fig, axes = plt.subplots(1, 2)
    axes[0].set_xlim(0, 1)
    axes[0].set_ylim(-1, 2)
    axes[1].set_xlim(-2, 0.5)
    axes[1].set_ylim(0, 5)
    figures.share_limits(axes)
    assert all(ax.get_xlim() == (-2, 1) and ax.get_ylim() == (-1, 5) for ax in axes)
    plt.close(fig)
