#!/usr/bin/env python3
"""Fixture of the viewer tests: a short demo run of the real processes over LCM (sim, vision with its
images published, controller, lcm-logger) until the controller reports convergence; a copy of its log
without the IMAGE events, for the re-rendering paths; and a copy with hostile messages added halfway:
a FEATURES with corners at NaN and 1e300 px, an IMAGE of an unknown pixel format, one of another
size (320x240), one whose rows overrun its data."""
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
    hostile_copy(a)


def hostile_copy(a):
    from esmpy import build, lcm_log
    esm = build.lcm_types(a.build)
    events = list(lcm_log.events(a.demo.log))
    t = events[len(events) // 2][0]
    features = esm.features_t()
    features.seq, features.n = 10 ** 9, 2
    for u in (float("nan"), 1e300):
        p = esm.feature_point_t()
        p.u, p.v, p.z = u, 100.0, 1.0
        features.points.append(p)

    def image(width, height, fmt, size):
        m = esm.image_t()
        m.seq, m.width, m.height, m.stride, m.pixel_format, m.size, m.data = 10 ** 9, width, height, width, fmt, size, bytes(size)
        return m.encode()
    extra = [(t, "FEATURES", features.encode()), (t, "IMAGE", image(640, 480, 9, 640 * 480)),
             (t, "IMAGE", image(320, 240, 1, 320 * 240)), (t, "IMAGE", image(640, 480, 1, 1000))]
    lcm_log.write_log(a.demo.hostile_log, sorted(events + extra, key=lambda e: e[0]))
    print(f"wrote {a.demo.hostile_log} (4 hostile messages added)")


if __name__ == "__main__":
    run(test)
