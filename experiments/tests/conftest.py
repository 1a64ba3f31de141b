"""Puts experiments/ on sys.path so the tests import the package as report.py does."""

import os
import sys

EXPERIMENTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if EXPERIMENTS not in sys.path:
    sys.path.insert(0, EXPERIMENTS)


def pytest_configure(config):
    config.addinivalue_line("markers", "browser: needs Debian's chromium (CTest label browser)")
