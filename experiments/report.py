#!/usr/bin/env python3
"""gabortrace report DIR: metrics, error maps, montage, time-to-quality plot, results.json,
results.csv and report.html from DIR/manifest.json (docs/compare-manifest.md)."""

import argparse
import importlib
import os
import sys

PROGRAM = "gabortrace report"
# The exit status when a package is missing: `gabortrace compare` tells it from a failed
# report and carries on with its C++ metrics.
EXIT_PACKAGES_MISSING = 3
REQUIRED = (("numpy", "numpy"), ("matplotlib", "matplotlib"), ("OpenImageIO", "OpenImageIO"),
            ("flip_evaluator", "flip-evaluator"))


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="report.py", description="Builds the comparison report from DIR/manifest.json.")
    parser.add_argument("directory", metavar="DIR", help="folder holding manifest.json")
    args = parser.parse_args(argv)

    for module, package in REQUIRED:
        try:
            importlib.import_module(module)
        except ImportError:
            here = os.path.dirname(os.path.abspath(__file__))
            setup = os.path.join(os.path.dirname(here), "scripts", "setup-python")
            print(f"{PROGRAM}: error: Python package '{package}' is missing for {sys.executable};"
                  f" run {setup} and use .venv/bin/python", file=sys.stderr)
            return EXIT_PACKAGES_MISSING

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from gabortrace_experiments import report
    from gabortrace_experiments.errors import ReportError

    try:
        report.run(args.directory)
    except ReportError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except Exception as e:  # noqa: BLE001 - one line, never a traceback, for unexpected failures
        if os.environ.get("GABORTRACE_TRACEBACK"):
            raise
        print(f"{PROGRAM}: error: {type(e).__name__}: {e} (set GABORTRACE_TRACEBACK=1 for "
              "details)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
