"""The Python side of `gabortrace compare`: metrics, error maps, plots and the HTML report.

Everything is driven by the manifest the C++ command writes (docs/compare-manifest.md).
"""

PROGRAM = "gabortrace report"
