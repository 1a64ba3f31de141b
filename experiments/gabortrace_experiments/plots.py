"""The time-to-quality curve: error (RMSE, HDR FLIP) against render time, one series for
unfiltered and one for filtered, log-log, each point labelled with its spp."""

import textwrap

from matplotlib.ticker import FormatStrFormatter, LogLocator

from .plotting import PNG_METADATA, SVG_METADATA, plt

SERIES = [("unfiltered", "#d62728", "o"), ("filtered", "#1f77b4", "s")]


def _points(entries, mode, metric):
    pts = []
    for e in sorted((e for e in entries if e["mode"] == mode), key=lambda e: e["spp"]):
        v = e["metrics"]["all"].get(metric)
        # A log axis cannot show 0; such points (identical images, untimed runs) are left out.
        if v is not None and v > 0 and e["time_s"] > 0:
            pts.append((e["time_s"], v, e["spp"]))
    return pts


def write_time_quality(png_path, svg_path, entries, title):
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), constrained_layout=True)
    # A plane run's scene is its whole command line: wrap it rather than cut it at the edges.
    fig.suptitle(textwrap.fill(title, 110), fontsize=10 if len(title) > 110 else None)
    for ax, metric, label in ((axes[0], "rmse", "RMSE"), (axes[1], "flip_hdr", "HDR FLIP (mean)")):
        drawn = False
        for mode, colour, marker in SERIES:
            pts = _points(entries, mode, metric)
            if not pts:
                continue
            drawn = True
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, marker=marker,
                    label=mode)
            for t, v, spp in pts:
                ax.annotate(f"{spp} spp", (t, v), textcoords="offset points", xytext=(5, 4),
                            fontsize=8, color=colour)
        filtered = _points(entries, "filtered", metric)
        if filtered:
            ax.axhline(filtered[0][1], color="#1f77b4", linestyle=":", linewidth=1,
                       label=f"filtered {filtered[0][2]} spp level")
        if drawn:
            ax.set_xscale("log")
            ax.set_yscale("log")
            # Plain seconds at 1, 2, 3, 5 of each decade: the default 3x10^-2 labels run together.
            ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
            ax.xaxis.set_minor_locator(LogLocator(subs=(2.0, 3.0, 5.0)))
            ax.xaxis.set_minor_formatter(FormatStrFormatter("%g"))
            ax.legend(loc="best", fontsize=8)
        ax.set_xlabel("render time (s)")
        ax.set_ylabel(label)
        ax.set_title(f"{label} against render time")
        ax.grid(True, which="both", alpha=0.3)
    fig.savefig(png_path, dpi=120, metadata=PNG_METADATA)
    fig.savefig(svg_path, metadata=SVG_METADATA)
    plt.close(fig)
