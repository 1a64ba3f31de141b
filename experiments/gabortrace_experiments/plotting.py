"""Matplotlib set-up shared by the figures: a non-interactive backend and reproducible SVG."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({
    "svg.hashsalt": "gabortrace",  # stable ids, so identical figures give identical files
    "svg.fonttype": "path",  # text as outlines: the SVG needs no font
    "font.size": 9,
    "axes.titlesize": 9,
})

PNG_METADATA = {"Software": None}
SVG_METADATA = {"Date": None, "Creator": "gabortrace report"}
