"""The house style of the figures: matplotlib's Agg backend (no display needed), axis labels
with units, a title saying what and which run, 300 dpi."""

from pathlib import Path

DPI = 300
DAMAGE_LABEL = "damage (broken / initial links)"


def pyplot():
    """matplotlib.pyplot on the Agg backend, imported only when a figure is drawn."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def run_name(paths):
    """The run(s) a figure shows, for its title: the file names, an underscore of a run id
    shown as a space (ms2b_inertia: 'ms2b inertia')."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    return ", ".join(Path(p).name.replace("_", " ") for p in paths)


# the symbols of the figures (matplotlib's mathtext: the underscore is a subscript there)
STRENGTH = "$f_\\mathrm{c}$"


def strength_text(fc):
    """The static strength as every figure and table comment writes it: 'f_c = 60.3 MPa'."""
    return f"{STRENGTH} = {fc / 1e6:.1f} MPa"


def plain_log_axis(ax, axis="x"):
    """A log axis labelled with plain numbers (200, 300, 500, not 2x10^2): the major ticks at
    1, 2, 5 x 10^n, or at every integer x 10^n when fewer than three of those fall within the
    limits; the minor ticks unlabelled."""
    import numpy as np
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    side = ax.xaxis if axis == "x" else ax.yaxis
    lo, hi = sorted(ax.get_xlim() if axis == "x" else ax.get_ylim())
    for subs in ((1.0, 2.0, 5.0), tuple(range(1, 10))):
        decades = np.arange(np.floor(np.log10(lo)), np.ceil(np.log10(hi)) + 1)
        ticks = [m * 10 ** d for d in decades for m in subs]
        if sum(lo <= t <= hi for t in ticks) >= 3:
            break
    side.set_major_locator(LogLocator(base=10, subs=subs))
    side.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    side.set_minor_formatter(NullFormatter())


def save(fig, path):
    """Writes the figure at DPI and closes it; returns the path."""
    fig.savefig(path, dpi=DPI)
    pyplot().close(fig)
    return path


def draw_elements(ax, xy, radius, values, norm, cmap="viridis"):
    """Elements as circles of their true size (xy and radius in the axes' units) coloured by
    values on the colour scale norm; the axes fit them with equal scales. Returns the
    collection (for a colour bar)."""
    import numpy as np
    from matplotlib.collections import EllipseCollection
    radius = np.asarray(radius, dtype=float)
    collection = EllipseCollection(2 * radius, 2 * radius, np.zeros_like(radius), units="xy",
                                   offsets=xy, offset_transform=ax.transData, cmap=cmap,
                                   norm=norm, edgecolors="none")
    collection.set_array(np.asarray(values, dtype=float))
    ax.add_collection(collection)
    pad = radius.max()
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    return collection


def draw_axial_cut(ax, x, radius, values, norm, half_width=None, cmap="viridis"):
    """The elements on the axial cut y = mean(y) (concretedem.damage.on_cut: those the plane
    cuts, or with half_width those whose centre is within it) drawn by draw_elements in mm, x
    across and z up, coloured by values; x is (n, 3) in m. Returns the collection."""
    import numpy as np
    from .damage import on_cut
    x = np.asarray(x, dtype=float)
    mask, r = on_cut(x, radius, 1, float(np.mean(x[:, 1])), half_width)
    collection = draw_elements(ax, 1e3 * x[mask][:, [0, 2]], 1e3 * r,
                               np.asarray(values)[mask], norm, cmap)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    return collection


def share_limits(axes):
    """The same x and y limits on every panel of axes: the union of their limits (so that
    panels of one specimen line up and compare at a glance)."""
    import numpy as np
    axes = list(np.ravel(axes))
    xs = [ax.get_xlim() for ax in axes]
    ys = [ax.get_ylim() for ax in axes]
    x = (min(min(v) for v in xs), max(max(v) for v in xs))
    y = (min(min(v) for v in ys), max(max(v) for v in ys))
    for ax in axes:
        ax.set_xlim(*x)
        ax.set_ylim(*y)
