"""Killing the controller mid-run stops the camera within 150 ms: the simulator's watchdog zeroes the
velocity 100 ms after the last twist."""
import time

from system_harness import System, check, main, wait_for


def test(build, port):
    with System(build, port, "watchdog") as s:
        s.logger()
        s.sim()
        s.vision()
        time.sleep(0.3)
        s.controller(law="pmj", gain=1.0)
        time.sleep(1.5)
        killed_at = s.kill("controller")
        time.sleep(0.6)
        s.stop()
        log = s.channels()
        poses = log["CAMERA_POSE"]
        moving = lambda p: any(p[k] != 0.0 for k in ("vx", "vy", "vz", "wx", "wy", "wz"))
        before = [p for p in poses if p["utime"] < killed_at]
        after = [p for p in poses if p["utime"] >= killed_at]
        check(len(before) > 0 and moving(before[-1]), "the camera was moving when the controller was killed")
        stopped = next((p for p in after if not moving(p)), None)
        check(stopped is not None, "the camera stops after the kill")
        delay_ms = (stopped["utime"] - killed_at) / 1000
        check(delay_ms < 150, f"it stopped {delay_ms:.1f} ms after the kill (< 150 ms)")
        check(all(p["watchdog"] == 1 for p in after if p["utime"] >= stopped["utime"]), "... by the watchdog")
        still = [p for p in after if p["utime"] >= stopped["utime"]]
        check(all((p["x"], p["y"], p["z"]) == (still[0]["x"], still[0]["y"], still[0]["z"]) for p in still),
              "and stays still")


if __name__ == "__main__":
    main(test)
