"""The figures a referee reads: every axis label, title, legend entry and colour-bar label of
the figures the subcommands make names quantities in words or symbols, without an underscore
shown, a code name (F_in, sigma, edot, v_..., c_...) or an equation number as a label; the
SHPB damage panel "nearest the peak" is the dump frame nearest the table's time of the peak,
and its title gives that frame's time; the DIF figure's log axis has plain tick labels over
the data only. The runs are the synthetic ones of test_shpb_lab.py, test_cli.py and
test_spall.py."""

import re

import numpy as np
import pytest

from concretedem import cli, figures, shpb_lab, shpb_signals
from concretedem.commands import spall as spall_command

from test_cli import LOG, dump_linear_in_z
from test_figures import spall_run  # noqa: F401 (a fixture)
from test_shpb_lab import DT, FOOT, T_P, run_dir, write_dump  # noqa: F401 (run_dir: a fixture)

plt = figures.pyplot()

# words that are code, not names of quantities, wherever they stand outside mathtext
CODE = re.compile(r"\b(sigma|edot|eps|fcs?|fc_ref|mu|Eq\.\s*\d+|[vcf]_\w+|F_in|F_out|V_in|"
                  r"V_out)\b")


def shown_texts(fig):
    """Every text of the figure a reader sees as a label: (what, text)."""
    texts = [("suptitle", fig._suptitle.get_text())] if fig._suptitle is not None else []
    axes = list(fig.axes)
    for ax in fig.axes:
        axes += list(ax.child_axes)
    for ax in axes:
        texts += [("xlabel", ax.xaxis.get_label().get_text()),
                  ("ylabel", ax.yaxis.get_label().get_text()),
                  ("title", ax.title.get_text())]
        legend = ax.get_legend()
        if legend is not None:
            texts += [("legend", t.get_text()) for t in legend.get_texts()]
            texts.append(("legend title", legend.get_title().get_text()))
    return [(what, text) for what, text in texts if text]


def code_in(text):
    """What in a label is code: an underscore outside mathtext ($...$, where it is a
    subscript), or a code name."""
    plain = re.sub(r"\$[^$]*\$", " ", text)
    found = ["_"] if "_" in plain else []
    return found + CODE.findall(plain)


def assert_referee_labels(fig, name):
    texts = shown_texts(fig)
    assert texts, f"{name}: no label at all"
    bad = [(what, text, code_in(text)) for what, text in texts if code_in(text)]
    assert not bad, f"{name}: labels with code: {bad}"


def test_the_check_sees_code_and_lets_symbols_pass():
    assert code_in("R = F_out / F_in (-)")
    assert code_in("axial stress, Eq. 8 (MPa)") == ["Eq. 8"]
    assert code_in("sigma = 50 MPa") == ["sigma"]
    assert code_in("SHPB stress-strain: ms2b_inertia") == ["_"]
    assert code_in("fcs = 60.3 MPa") == ["fcs"]
    assert not code_in("force ratio $F_\\mathrm{out}/F_\\mathrm{in}$ (-)")
    assert not code_in("static strength $f_\\mathrm{c}$ = 60.3 MPa")


@pytest.fixture
def captured(monkeypatch):
    """The figures the subcommands save, kept open instead of written."""
    shown = []
    monkeypatch.setattr(figures, "save", lambda fig, path: shown.append((path, fig)) or path)
    yield shown
    for _, fig in shown:
        plt.close(fig)


def add_regular_dumps(folder, every_steps):
    """PREFIX.atoms.dump as in.shpb writes it: a frame every `every_steps` from the foot on,
    and the .info's `dumps` naming it. Returns the frames' steps."""
    steps = list(range(int(round(FOOT / DT)), int(round((FOOT + 2 * T_P) / DT)), every_steps))
    text = ""
    for k in steps:
        write_dump(folder / "frame.dump", k, min(1.0, k * DT / (FOOT + T_P)))
        text += (folder / "frame.dump").read_text()
    (folder / "ms9x_inertia.atoms.dump").write_text(text)
    with open(folder / "ms9x_inertia.info", "a") as fh:
        fh.write("dumps ms9x_inertia.atoms.dump\n")
    return steps


def test_shpb_figures_name_quantities_and_the_damage_panel_is_at_the_tables_peak(
        run_dir, captured, monkeypatch):
    """The triggered peak dump 60 steps (8 µs) after the peak, as in.shpb's 98 % drop can be,
    and regular dumps every 33 steps: the panel "nearest the peak" is the regular frame
    nearest the table's time of the peak, within half a dump interval, and says its time."""
    folder, known = run_dir
    every = 33
    add_regular_dumps(folder, every)
    k_peak = int(np.argmax(known["s"]))
    write_dump(folder / "ms9x_inertia.peak.dump", k_peak + 60, 0.5)
    monkeypatch.chdir(folder)
    assert cli.main(["shpb", "ms9x_inertia", "--maps", "ms9x_inertia", "--prefix", "lab"]) == 0
    figs = dict(captured)
    assert set(figs) == {f"lab_{n}.png" for n in
                         ("stress_strain", "history", "dif", "links", "damage")}
    for name, fig in figs.items():
        assert_referee_labels(fig, name)

    (row,) = shpb_lab.read_table_csv(folder / "lab_results.csv")
    t_peak = float(row["time to peak (µs)"])
    interval = 1e6 * every * DT
    t_panel = float(row["time of the dump nearest the peak (µs)"])
    assert abs(t_panel - t_peak) <= 0.5 * interval + 1e-9
    titles = [ax.get_title() for ax in figs["lab_damage.png"].axes if "peak" in ax.get_title()]
    (title,) = titles
    shown = float(re.search(r"t = ([0-9.]+) µs", title).group(1))
    assert abs(shown - t_peak) <= interval
    assert shown == pytest.approx(t_panel, abs=0.05)
    assert f"(peak {float(row['peak stress (MPa)']):.1f} MPa at {t_peak:.1f} µs)" in title


def test_the_dif_figure_has_plain_ticks_over_the_data_and_one_strength(run_dir, captured,
                                                                          monkeypatch):
    """Rates of 249 to 541 1/s: the log axis within a factor 1.25 of them, every tick label
    a plain number within the limits; the strength written one way in title and legend."""
    from concretedem.commands import shpb as command
    folder, _ = run_dir
    run = shpb_lab.load_run(folder / "ms9x_inertia")
    base = shpb_lab.results_row(run, 60.31e6, None)
    rows = [dict(base, plateau_rate=r, dif=d) for r, d in ((248.5, 5.149), (369.2, 6.251),
                                                             (540.9, 7.514))]
    fig, ax = command.dif_axes([run] * 3, rows, 60.31e6, "measured on the assembly")
    fig.canvas.draw()
    lo, hi = ax.get_xlim()
    assert lo == pytest.approx(248.5 / 1.25) and hi == pytest.approx(540.9 * 1.25)
    labels = [(t.get_loc(), t.label1.get_text()) for t in ax.xaxis.get_major_ticks()
              if lo <= t.get_loc() <= hi]
    assert len(labels) >= 3
    assert all(re.fullmatch(r"\d+", text) and float(text) == pytest.approx(loc)
               for loc, text in labels), labels
    assert not any(t.label1.get_text() for t in ax.xaxis.get_minor_ticks())
    strength = "$f_\\mathrm{c}$ = 60.3 MPa"
    assert strength in ax.get_title()
    ceb = [t.get_text() for t in ax.get_legend().get_texts() if t.get_text().startswith("CEB")]
    assert len(ceb) == 1 and strength in ceb[0]
    assert_referee_labels(fig, "dif")
    plt.close(fig)


def test_the_other_subcommands_figures_name_quantities(tmp_path, captured):
    (tmp_path / "log").write_text(LOG)
    (tmp_path / "the_run.dump").write_text(dump_linear_in_z())
    for argv in (["curve", "log"], ["links", "log", "--initial", "c_links[1]"],
                 ["profile", "the_run.dump"], ["map", "the_run.dump"]):
        argv = [argv[0]] + [str(tmp_path / a) if (tmp_path / a).exists() else a
                            for a in argv[1:]]
        assert cli.main(argv + ["-o", str(tmp_path / f"{argv[0]}.png")]
                        + (["--csv", str(tmp_path / "p.csv")] if argv[0] == "profile"
                           else [])) == 0
    assert len(captured) == 4
    for path, fig in captured:
        assert_referee_labels(fig, path)


def test_the_signals_figure_names_quantities(tmp_path, captured):
    from test_shpb_signals import C_B, args_for, gauge_record
    record = gauge_record(tmp_path / "rec.txt", lambda f: np.full(f.shape, C_B))
    assert shpb_signals.main(args_for(record, "--no-dispersion", "--plot",
                                      "--out", str(tmp_path / "fig"))) == 0
    ((_, fig),) = captured
    assert_referee_labels(fig, "signals")


def test_the_spall_figures_name_quantities(spall_run):
    frames, r = spall_run
    for name, fig in (("map", spall_command.map_figure("BE12-rate", frames, r)),
                      ("history", spall_command.history_figure("BE12-rate", r)),
                      ("profile", spall_command.profile_figure("BE12-rate", frames, r))):
        assert_referee_labels(fig, name)
        plt.close(fig)


def test_run_names_show_underscores_as_spaces():
    assert figures.run_name(["ms2b_inertia", "ms5b_rate"]) == "ms2b inertia, ms5b rate"
