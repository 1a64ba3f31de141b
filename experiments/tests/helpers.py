"""Running report.py the way the C++ command will: a subprocess with this interpreter."""

import os
import subprocess
import sys

REPORT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "report.py")


def run_report(directory, python_args=(), timeout=300):
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    env.pop("GABORTRACE_TRACEBACK", None)
    return subprocess.run([sys.executable, *python_args, REPORT, str(directory)],
                          capture_output=True, text=True, timeout=timeout, env=env)
