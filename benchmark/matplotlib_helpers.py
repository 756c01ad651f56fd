"""matplotlib helpers shared by the benchmarks' make_report.py and scripts/make_pictures."""


def set_scales(ax, xs, ys):
    """Log scale on an axis whose data span at least a decade, linear otherwise; log ticks at
    1, 2 and 5 times the powers of ten, labelled as plain numbers."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    for axis, values, set_scale in ((ax.xaxis, xs, ax.set_xscale), (ax.yaxis, ys, ax.set_yscale)):
        values = [v for v in values if v > 0]
        if values and max(values) >= 10 * min(values):
            set_scale("log")
            axis.set_major_locator(LogLocator(subs=(1, 2, 5)))
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(NullFormatter())


def save_png(fig, path):
    """The figure as a 256-colour PNG at its own dpi: plots and flat-shaded meshes need no more
    colours, and the files are 2-3 times smaller than matplotlib's RGBA ones. (Pillow is a
    dependency of matplotlib.)"""
    import numpy as np
    from PIL import Image
    fig.canvas.draw()
    Image.fromarray(np.asarray(fig.canvas.buffer_rgba())).convert("RGB").quantize(256).save(path, optimize=True)
