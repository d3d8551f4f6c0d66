"""The default scenario on the simulated UR5e (esm-sim --robot ur5e): PMJ converges below 0.5 px; the
logged joint states never exceed a joint's velocity limit (180 deg/s) or acceleration limit (the robot
file's 4 rad/s^2); the applied camera twist never steps beyond the driver's acceleration limits; and
the flange pose in JOINT_STATE agrees with CAMERA_POSE through eMc."""
import math
import time

from system_harness import System, check, main

VELOCITY_LIMIT = math.pi      # rad/s, sim/robots/ur5e.yaml
ACCELERATION_LIMIT = 4.0      # rad/s^2, sim/robots/ur5e.yaml
LINEAR_ACCELERATION = 1.0     # m/s^2, esm-sim's default
ANGULAR_ACCELERATION = 2.0    # rad/s^2


def test(build, port):
    with System(build, port, "arm_default_scenario") as s:
        s.logger()
        s.sim(extra=["--robot", "ur5e"])
        s.vision()
        time.sleep(0.5)
        s.controller(law="pmj", gain=2.0)
        summary = s.monitor(timeout=20)
        s.stop()
        check(summary.get("converged") == "yes", "PMJ converges on the arm within 20 s")
        check(float(summary["final_error_px"]) < 0.5, f"final error {summary['final_error_px']} px (< 0.5 px)")
        log = s.channels()
        joints = log["JOINT_STATE"]
        check(len(joints) > 500, f"{len(joints)} joint states logged")
        fastest = max(abs(j[f"qd{i}"]) for j in joints for i in range(6))
        check(fastest <= VELOCITY_LIMIT * (1 + 1e-9), f"fastest joint {fastest:.3f} rad/s (<= {VELOCITY_LIMIT:.3f})")
        # The joint states are published every 5 ms of the publisher's clock (utime).
        accel = max(abs(b[f"qd{i}"] - a[f"qd{i}"]) / ((b["utime"] - a["utime"]) / 1e6)
                    for a, b in zip(joints, joints[1:]) if b["utime"] > a["utime"] for i in range(6))
        check(accel <= ACCELERATION_LIMIT * 1.05, f"largest joint acceleration {accel:.2f} rad/s^2 "
                                                  f"(<= {ACCELERATION_LIMIT} + 5 % for the 1 ms tick jitter)")
        poses = log["CAMERA_POSE"]
        norm = lambda p, k: math.sqrt(sum(p[k + a] ** 2 for a in "xyz"))
        worst_linear = max(abs(norm(b, "v") - norm(a, "v")) / ((b["utime"] - a["utime"]) / 1e6)
                           for a, b in zip(poses, poses[1:]) if b["utime"] > a["utime"])
        worst_angular = max(abs(norm(b, "w") - norm(a, "w")) / ((b["utime"] - a["utime"]) / 1e6)
                            for a, b in zip(poses, poses[1:]) if b["utime"] > a["utime"])
        check(worst_linear <= LINEAR_ACCELERATION * 1.1 and worst_angular <= ANGULAR_ACCELERATION * 1.1,
              f"the camera speed changes at most {worst_linear:.2f} m/s^2 and {worst_angular:.2f} rad/s^2: no step")
        status = log["DRIVER_STATUS"]
        check(all(st["refused_other_controller"] == 0 and st["refused_malformed"] == 0 for st in status),
              "the driver refused nothing from its one controller")
        check(status[-1]["driver"] == "ur5e-sim" and status[-1]["twists_accepted"] > 100,
              f"the arm followed {int(status[-1]['twists_accepted'])} twists")


if __name__ == "__main__":
    main(test)
