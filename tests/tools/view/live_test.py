#!/usr/bin/env python3
"""tools/esm view on a live run that publishes no images (the default launch): joined over LCM, it
records one re-rendered camera image per FEATURES message it received (but those whose pose came
before the viewer joined, which it counts) and one camera pose per CAMERA_POSE, and stops cleanly at
--duration."""
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from viewer_test_support import ROOT, check, rerun_environment, rows_by_entity, run, system_harness  # noqa: E402


def test(a):
    out = a.build / "tests" / "tools" / "view"
    out.mkdir(parents=True, exist_ok=True)
    rrd = out / "live.rrd"
    with system_harness.System(a.build, a.port, "viewer_live") as s:
        s.sim()
        s.vision()
        s.controller()
        result = subprocess.run([sys.executable, str(ROOT / "tools" / "view" / "view.py"), "--lcm-url", s.url,
                                 "--save", str(rrd), "--duration", "6", "--build", str(a.build)],
                                capture_output=True, text=True, timeout=60)
        s.stop()
    print(result.stderr, end="")
    check(result.returncode == 0, "the viewer stops by itself after --duration")
    counts = {name: int(n) for n, name in re.findall(r"(\d+) ([A-Z_]+)", result.stderr.split("messages (", 1)[-1])}
    check(counts.get("FEATURES", 0) > 30 and counts.get("IMAGE", 0) == 0,
          f"it received {counts.get('FEATURES', 0)} FEATURES and no IMAGE")
    text = subprocess.run([str(a.build / "venv" / "bin" / "rerun"), "rrd", "print", str(rrd)],
                          env=rerun_environment(a.build), capture_output=True, text=True, timeout=60).stdout
    rows = rows_by_entity(text)
    m = re.search(r"skipped (\d+): FEATURES without an earlier CAMERA_POSE", result.stderr)
    early = int(m.group(1)) if m else 0
    check(early <= 2, f"{early} FEATURES came before the viewer had a pose (at most 2, at the join)")
    check(rows[("/world/camera/image", "EncodedImage")] == counts["FEATURES"] - early,
          f"one re-rendered image per other FEATURES received ({rows[('/world/camera/image', 'EncodedImage')]})")
    check(rows[("/world/camera", "Transform3D")] == counts["CAMERA_POSE"],
          f"one camera pose per CAMERA_POSE received ({rows[('/world/camera', 'Transform3D')]})")


if __name__ == "__main__":
    run(test)
