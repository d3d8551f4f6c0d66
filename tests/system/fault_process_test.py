"""A process dies (kill -9) or freezes (SIGSTOP) mid-run, and comes back (restarted, or SIGCONT) a
second later. While it is gone the camera stops safely; afterwards the run recovers and converges.
  vision, controller: the sim's camera comes to rest (stale features make the controller command
    zero; a silent controller trips the sim's watchdog), and stays still until the recovery. The
    time to rest and the distance moved are measured from the sim's own CAMERA_POSE stamps.
  sim: the robot itself is gone, so nothing can move it; what must stop is the command stream: the
    controller commands zero (stale: no poses, so no images) until the sim is back.
A restarted sim starts again from the start pose; a restarted controller is a new controller_id,
which the sim (armed for the first controller heard) follows once the old one was silent past its
watchdog."""
import signal

from fault_harness import FaultSystem, first_zero_twist, kill_restart, main_with_case, safe_stop
from system_harness import check

CASES = [f"{how}_{name}" for how in ("kill", "stop") for name in ("vision", "controller", "sim")]
STALE_S = 0.1      # the controller's stale threshold: 3 camera periods at 30 Hz
TICK_S = 0.01      # its loop period
CAMERA_S = 1 / 30  # vision's period
WATCHDOG_S = 0.1   # the sim's watchdog


def test(build, port, case):
    how, name = case.split("_")
    with FaultSystem(build, port, f"fault_{case}") as s:
        s.logger()
        s.sim()
        s.vision()
        s.controller(law="pmj", gain=1.0)
        starts = {"vision": s.vision, "controller": lambda: s.controller(law="pmj", gain=1.0), "sim": s.sim}
        if how == "kill":
            fault_at, recovered_at = kill_restart(s, name, starts[name])
        else:
            fault_at, recovered_at = kill_restart(s, name, lambda: s.procs[name].send_signal(signal.SIGCONT),
                                                  sig=signal.SIGSTOP)
        s.converges(timeout=15, check_tz=False)
        s.stop()
        log = s.channels()
        twists = log["TWIST"]
        if name == "sim":
            # No pose, no image: the features end with the last image vision rendered before the fault
            # (it may arrive well after the fault on a loaded machine, and be stepped once more).
            last = max(f["log_utime"] for f in log["FEATURES"] if f["log_utime"] < recovered_at)
            delay, first = first_zero_twist(twists, last, recovered_at)
            # The logger hears the last features before the controller's LCM thread does on a loaded
            # machine: 21 ms later was measured, so 5 ticks are allowed over the threshold.
            check(delay <= STALE_S + 5 * TICK_S, f"the controller commanded zero {delay * 1000:.0f} ms after the last "
                                                 f"features (<= {STALE_S * 1000:.0f} ms + 5 ticks)")
            print(f"FIGURE time_to_safe_stop_ms {(first['utime'] - fault_at) / 1000:.0f} (zero twist; last features "
                  f"{(last - fault_at) / 1000:.0f} ms after the fault) distance_mm 0.0 rotation_mrad 0.0")
        elif name == "vision":
            _, first = first_zero_twist(twists, fault_at, recovered_at)
            # The stale threshold runs from the last frame, which may still be in flight at the kill.
            safe_stop(log["CAMERA_POSE"], fault_at, recovered_at, trigger_s=STALE_S + CAMERA_S, stop_began=first["utime"])
        else:
            tripped = next(p for p in log["CAMERA_POSE"] if p["utime"] >= fault_at and p["watchdog"] == 1)
            safe_stop(log["CAMERA_POSE"], fault_at, recovered_at, trigger_s=WATCHDOG_S, stop_began=tripped["utime"])
        resumed = [t for t in log["TWIST"] if t["utime"] >= recovered_at]
        check(any(t["status"] in (0, 1, 2) for t in resumed), "it commands motion again after the recovery")


if __name__ == "__main__":
    main_with_case(CASES, test)
