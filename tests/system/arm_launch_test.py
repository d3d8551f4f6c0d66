"""tools/esm launch --robot ur5e arms the simulated arm only once valid FEATURES have been seen: the
ARM on DRIVER_COMMAND (sender 'launch') comes after the first FEATURES with 4 points, no twist is
applied before it, and the run then converges. The ARM names the run's own controller, so a
controller of another system on the URL would not be followed."""
import subprocess
import sys
from pathlib import Path

from system_harness import System, check, main

ROOT = Path(__file__).resolve().parents[2]


def test(build, port):
    with System(build, port, "arm_launch") as s:
        out = subprocess.run([sys.executable, str(ROOT / "tools" / "launch" / "launch.py"), "--build", str(build),
                              "--robot", "ur5e", "--until-converged", "--timeout", "25", "--lcm-url", s.url,
                              "--log", str(s.log), "--quiet"], capture_output=True, text=True, timeout=60)
        print(out.stdout + out.stderr, end="")
        check(out.returncode == 0 and "converged: yes" in out.stdout, "the launched arm converges")
        log = s.channels()
        arms = [c for c in log["DRIVER_COMMAND"] if c["command"] == 1 and c["sender"] == "launch"]
        check(len(arms) >= 1, "launch sent ARM")
        ids = {t["controller_id"] for t in log["TWIST"]}
        check(len(ids) == 1 and all(c["controller_id"] in ids for c in arms),
              f"for its own controller only (ARM controller_id {arms[0]['controller_id']:.0f}, twists from {ids})")
        seen = min(f["log_utime"] for f in log["FEATURES"] if f["n"] >= 4)
        check(arms[0]["log_utime"] >= seen, f"... {(arms[0]['log_utime'] - seen) / 1000:.1f} ms after the first "
                                            "FEATURES with 4 points")
        before = [st for st in log["DRIVER_STATUS"] if st["log_utime"] < arms[0]["log_utime"]]
        check(len(before) > 0 and all(st["armed"] == 0 and st["twists_accepted"] == 0 for st in before),
              f"the driver was disarmed and applied nothing before it ({len(before)} statuses, "
              f"{max(st['refused_not_armed'] for st in before):.0f} twists refused)")


if __name__ == "__main__":
    main(test)
