"""The default scenario (pi/2 about the optical axis plus an offset) converges with PMJ to under
0.5 px, within a bounded time, with the camera staying within 1 cm of the goal's depth; and every
logged twist is reproduced bit for bit by esm-verify-log."""
import time

from system_harness import System, check, main


def test(build, port):
    with System(build, port, "default_scenario") as s:
        s.logger()
        s.sim()
        s.vision()
        time.sleep(0.3)
        s.controller(law="pmj", gain=2.0)
        summary = s.monitor(timeout=15)
        s.stop()
        check(summary.get("converged") == "yes", "PMJ converges within 15 s")
        check(float(summary["time_to_converge_s"]) < 10.0, f"in {summary['time_to_converge_s']} s (< 10 s)")
        check(float(summary["final_error_px"]) < 0.5, f"final error {summary['final_error_px']} px (< 0.5 px)")
        check(float(summary["max_abs_tz_m"]) < 0.01, f"max |tz| {summary['max_abs_tz_m']} m (< 1 cm)")
        v = s.verify_log()
        check(v.get("twists", 0) > 100 and v.get("recomputed", 0) > 30, f"verify-log checked {v}")
        check(v.get("mismatches") == 0 and v.get("unverifiable") == 0, "verify-log: 0 mismatches")


if __name__ == "__main__":
    main(test)
