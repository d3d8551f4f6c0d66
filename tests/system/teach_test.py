"""Teach-by-showing: esm-teach saves the features seen with the camera held at the goal, and the
controller servoes from the default start to those features (--desired-file), converging under
0.5 px; the camera ends near the pose it was taught at."""
import math
import subprocess
import time

from system_harness import DESIRED, System, check, main


def test(build, port):
    with System(build, port, "teach") as s:
        taught = s.dir / "desired.txt"
        s.sim(start=DESIRED)
        s.vision()
        code = subprocess.run([str(s.tools / "esm-teach"), "--lcm-url", s.url, "--out", str(taught)],
                              timeout=20).returncode
        s.stop("vision", "sim")
        check(code == 0 and taught.exists(), "esm-teach saved the features seen at the goal")
        points = [line.split() for line in taught.read_text().splitlines() if not line.startswith("#")]
        check(len(points) == 4, f"{len(points)} points taught (the tag's 4 corners)")

        s.logger()
        s.sim()
        s.vision()
        time.sleep(0.3)
        s.controller(law="pmj", gain=2.0, extra=["--desired-file", str(taught)])
        summary = s.monitor(timeout=15)
        s.stop()
        check(summary.get("converged") == "yes", "PMJ converges to the taught features")
        check(float(summary["final_error_px"]) < 0.5, f"final error {summary['final_error_px']} px (< 0.5 px)")
        x, y, z = map(float, summary["final_position_m"].split())
        distance = math.dist((x, y, z), (0.0, 0.0, -1.0))
        check(distance < 0.02, f"the camera ends {distance * 1000:.1f} mm from the taught pose (< 2 cm)")
        v = s.verify_log()
        s.check_log_verifies(v)


if __name__ == "__main__":
    main(test)
