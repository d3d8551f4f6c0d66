#!/usr/bin/env python3
"""Fixture of the viewer tests: a short demo run of the real processes over LCM (sim, vision with its
images published, controller, lcm-logger) until the controller reports convergence, and a copy of its
log without the IMAGE events, for the re-rendering paths."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from viewer_test_support import check, run, system_harness  # noqa: E402


def test(a):
    import lcm
    a.demo.dir.mkdir(parents=True, exist_ok=True)
    with system_harness.System(a.build, a.port, "viewer_demo") as s:
        s.logger(a.demo.log)
        s.sim()
        s.vision(extra=["--publish-images"])
        s.controller()
        summary = s.monitor(timeout=20)
        s.stop()
    check(summary.get("converged") == "yes", "the demo run converged")
    source, stripped = lcm.EventLog(str(a.demo.log), "r"), lcm.EventLog(str(a.demo.log_without_images), "w",
                                                                         overwrite=True)
    kept = dropped = 0
    for event in source:
        if event.channel == "IMAGE":
            dropped += 1
            continue
        stripped.write_event(event.timestamp, event.channel, event.data)
        kept += 1
    source.close()
    stripped.close()
    check(dropped > 30, f"the log holds {dropped} images (more than 30)")
    print(f"wrote {a.demo.log} and {a.demo.log_without_images} ({kept} events, {dropped} images left out)")


if __name__ == "__main__":
    run(test)
