"""Shared pieces of the viewer tests: their arguments, the project's Python packages on sys.path, the
system harness of tests/system, and the demo log that viewer.demo_log records once."""
import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path[:0] = [str(ROOT / "tests" / "system"), str(ROOT / "tools" / "py"), str(ROOT / "tools" / "view")]

import system_harness  # noqa: E402
from system_harness import Failure, check, wait_for  # noqa: E402,F401


class Demo:
    """The demo run's files: a log with images, and the same log with its IMAGE events removed."""

    def __init__(self, folder):
        self.dir = Path(folder)
        self.log = self.dir / "run.lcmlog"
        self.log_without_images = self.dir / "run_without_images.lcmlog"


def run(test):
    """Runs test(args) with --build, --port and --demo; a Failure becomes exit code 1."""
    p = argparse.ArgumentParser()
    p.add_argument("--build", required=True)
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--demo", required=True, help="folder of the demo log (viewer.demo_log)")
    a = p.parse_args()
    a.build = Path(a.build)
    a.demo = Demo(a.demo)
    try:
        test(a)
    except Failure:
        sys.exit(1)


def rerun_environment(build):
    import os
    from esmpy import rerun_env
    return dict(os.environ, **rerun_env.environment(build))
