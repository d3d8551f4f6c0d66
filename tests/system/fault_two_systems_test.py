"""Two systems started on one URL by mistake: a second sim, vision and controller join a running one.
Both sims publish CAMERA_POSE, so each vision hears two senders' poses interleaved and renders
neither (PoseIntake): FEATURES stop within a few poses of the second sim's start, and both
controllers command zero (the first because its features went stale; the second never had any).
Should a vision publish frames from both sims' poses all the same (the second vision's very first
pose, before it has heard the other sim), each controller sees two senders of FEATURES
(NewFrameFilter) and commands zero with STATUS_TWO_SENDERS: either way no controller follows a mix of
two cameras. Both cameras come to rest and stay at rest while both systems run; the sims say on
stderr, at most about once a second, whose twists they refuse. Once the second system is stopped,
the first recovers and converges."""
import time

from fault_harness import (FaultSystem, STATUS_NO_FEATURES, STATUS_STALE, STATUS_TWO_SENDERS, main_with_case,
                           moving_pose, path, safe_stop, split_poses, stderr_of, two_pose_senders)
from system_harness import check

SECOND_START = "-0.1,0.05,-1.2,0,0,-1.0"
OVERLAP_S = 2.5          # how long both systems run (the second needs about 0.8 s to publish its first frame)
# From the pose that shows two senders to the first vision's last frame (0-35 ms measured in
# fault_two_sims_test), then the 100 ms stale threshold and a tick: 97 ms measured; 2.5x.
ZERO_S = 0.25


def test(build, port, case):
    with FaultSystem(build, port, "fault_two_systems") as s:
        s.servoing(gain=1.0)
        second_at = time.time_ns() // 1000
        s.start("sim2", ["esm-sim", "--lcm-url", s.url, "--start", SECOND_START, "--arm"])
        s.vision(name="vision2")
        s.start("controller2", ["esm-controller", "--lcm-url", s.url, "--law", "pmj", "--gain", "1.0",
                                "--desired-pose", "0,0,-1,0,0,0"])
        time.sleep(OVERLAP_S)  # the fault's duration
        gone_at = time.time_ns() // 1000
        s.stop("controller2", "vision2", "sim2")
        s.converges(timeout=15, check_tz=False)
        s.stop()
        log = s.channels()

        seen_at, decided_at = two_pose_senders(log, second_at)
        twists = log["TWIST"]
        ids = sorted({t["controller_id"] for t in twists})
        check(len(ids) == 2, f"two controllers published ({ids})")
        first_zero = {}
        for cid in ids:
            mine = [t for t in twists if t["controller_id"] == cid and decided_at + ZERO_S * 1e6 <= t["utime"] < gone_at]
            odd = [t for t in mine if moving_pose(t) or t["status"] not in (STATUS_NO_FEATURES, STATUS_STALE, STATUS_TWO_SENDERS)]
            check(mine and not odd, f"controller {cid:.0f} commands zero (no features, stale or two senders) in all "
                                    f"{len(mine)} twists from {ZERO_S * 1000:.0f} ms after the evidence while both run"
                  + (f" ({len(odd)} not: the first with status {odd[0]['status']:.0f}, "
                     f"{(odd[0]['utime'] - decided_at) / 1000:.0f} ms after the evidence)" if odd else ""))
            zero = next(t for t in twists if t["controller_id"] == cid and t["utime"] >= seen_at and not moving_pose(t))
            first_zero[cid] = (zero["utime"] - decided_at) / 1e6
            print(f"FIGURE two_systems controller {cid:.0f} zero {first_zero[cid] * 1000:.0f} ms after the evidence "
                  f"(status {zero['status']:.0f})")
        first_poses, second_poses = split_poses(log["CAMERA_POSE"], second_at)
        check(len(second_poses) > 100, f"the second sim's poses are told apart ({len(second_poses)})")
        # The first camera was servoing: it stops as after any fault, from the evidence.
        safe_stop(first_poses, decided_at, gone_at, trigger_s=max(first_zero.values()))
        overlap = [p for p in second_poses if p["utime"] < gone_at]
        moved, turned = path(overlap)
        last_moving = max((i for i, p in enumerate(overlap) if moving_pose(p)), default=-1)
        check(last_moving + 1 < len(overlap) and overlap[last_moving + 1]["utime"] < decided_at + 2 * ZERO_S * 1e6 + 0.5e6,
              f"the second camera is at rest while both run (it moved {moved * 1000:.1f} mm, {turned * 1000:.1f} mrad)")
        print(f"FIGURE two_systems second camera moved {moved * 1000:.1f} mm {turned * 1000:.1f} mrad")
        for sim in ("sim", "sim2"):
            lines = [l for l in stderr_of(s, sim).splitlines() if "refusing twists of controller" in l]
            check(0 < len(lines) <= OVERLAP_S + 3, f"{sim} said {len(lines)} times whose twists it refuses (rate-limited)")
        for vision in ("vision", "vision2"):
            check("two senders publish CAMERA_POSE" in stderr_of(s, vision), f"{vision} says why it renders nothing")


if __name__ == "__main__":
    main_with_case(["two_systems"], test)
