"""Two simulators started on one URL by mistake: a second esm-sim, at a start pose of its own, joins a
running system (one vision, one controller). Both publish CAMERA_POSE, so the one vision would render
whichever pose came last, interleaving two cameras' views. Vision finds two senders in the poses'
(seq, utime) (SecondSenderEvidence) within a few poses and renders neither while both run: no pose
heard after the evidence is rendered, FEATURES stop, the controller's stale rule commands zero, and
both cameras come to rest. Vision says why on stderr and counts the refused poses in VISION_STATUS
(poses_second_sender), which its first status after the second sim is stopped shows. Then a whole
window without evidence passes, vision renders the first sim's poses again, and the system converges."""
import time

from fault_harness import (FaultSystem, first_zero_twist, main_with_case, moving_pose, path, safe_stop, split_poses,
                           stderr_of, two_pose_senders)
from system_harness import check

SECOND_START = "-0.1,0.05,-1.2,0,0,-1.0"
OVERLAP_S = 2.5     # how long both sims run
STALE_S = 0.1       # esm-controller's default --stale-after: zero once no new frame came for it
# From the pose that is the second evidence to the last FEATURES vision sends: a frame rendered from a
# pose heard just before it (one camera period, 33 ms at 30 Hz) plus its render, detection and delivery
# on a loaded machine (vision_status_test: up to about 30 ms). 0-35 ms measured (3 runs): 3x.
LAST_FEATURES_S = 0.1
WINDOW_S = 1.0      # SecondSenderEvidence::kWindowNs
# The second sim starts at rest and follows the controller's twists until they are zero: at most what
# the first camera needs to stop (safe_stop's budget: about 0.65 s from 0.08 m/s, 0.6 rad/s).
SECOND_REST_S = 0.8


def test(build, port, case):
    with FaultSystem(build, port, "fault_two_sims") as s:
        s.servoing(gain=1.0)
        second_at = time.time_ns() // 1000
        s.start("sim2", ["esm-sim", "--lcm-url", s.url, "--start", SECOND_START, "--arm"])
        time.sleep(OVERLAP_S)  # the fault's duration
        gone_at = time.time_ns() // 1000
        s.stop("sim2")
        s.converges(timeout=15, check_tz=False)
        s.stop()
        log = s.channels()

        seen_at, decided_at = two_pose_senders(log, second_at)
        print(f"FIGURE two_sims evidence {(decided_at - seen_at) / 1000:.1f} ms after the second sim's first pose")

        # FEATURES are stamped with the rendered pose's utime: none renders a pose stamped after the decision.
        decided_pose = next(p for p in log["CAMERA_POSE"] if p["log_utime"] == decided_at)
        during = [f for f in log["FEATURES"] if seen_at <= f["log_utime"] < gone_at]
        mixed = [f for f in during if f["utime"] >= decided_pose["utime"]]
        check(not mixed, f"no pose heard after the evidence is rendered ({len(mixed)} FEATURES"
                         + (f", the first {(mixed[0]['log_utime'] - decided_at) / 1000:.0f} ms after it)" if mixed else ")"))
        last = max((f["log_utime"] for f in during), default=seen_at)
        check(last - decided_at < LAST_FEATURES_S * 1e6,
              f"FEATURES stop {(last - decided_at) / 1000:.0f} ms after the evidence (< {LAST_FEATURES_S * 1000:.0f} ms)")
        print(f"FIGURE two_sims last FEATURES {(last - decided_at) / 1000:.0f} ms after the evidence, "
              f"{(last - seen_at) / 1000:.0f} ms after the second sim's first pose")

        # The controller: zero (stale) from then until the first sim is rendered again.
        recovered = next((f["log_utime"] for f in log["FEATURES"] if f["log_utime"] >= gone_at), None)
        check(recovered is not None, "vision renders the first sim's poses again once the second is stopped")
        pause = (recovered - gone_at) / 1e6
        check(WINDOW_S * 0.9 < pause < WINDOW_S + 1.0, f"... {pause:.2f} s after it (a whole window without evidence)")
        zero_after, _ = first_zero_twist(log["TWIST"], decided_at, recovered)
        check(zero_after < LAST_FEATURES_S + STALE_S + 0.05,
              f"the controller commands zero (stale) {zero_after * 1000:.0f} ms after the evidence")

        first_poses, second_poses = split_poses(log["CAMERA_POSE"], second_at)
        check(len(second_poses) > 100, f"the second sim's poses are told apart ({len(second_poses)})")
        # The first camera was servoing: it stops as after vision's death, from the evidence.
        _, distance, rotation = safe_stop(first_poses, decided_at, recovered, trigger_s=zero_after)
        print(f"FIGURE two_sims first camera moved {distance * 1000:.1f} mm {rotation * 1000:.1f} mrad after the evidence")
        # The second sim followed the running controller from its first tick (armed for "the first
        # controller heard"): it comes to rest with the first and stays there.
        overlap = [p for p in second_poses if p["utime"] < gone_at]
        after = [p for p in overlap if p["log_utime"] >= decided_at]
        last_moving = max((i for i, p in enumerate(after) if moving_pose(p)), default=-1)
        check(last_moving + 1 < len(after), "the second camera comes to rest while both sims run")
        rest_s = (after[last_moving + 1]["utime"] - decided_at) / 1e6
        check(rest_s < SECOND_REST_S, f"... {rest_s * 1000:.0f} ms after the evidence (< {SECOND_REST_S * 1000:.0f} ms) "
                                      f"and stays there for {(gone_at - after[last_moving + 1]['utime']) / 1e6:.2f} s")
        moved, turned = path(after)
        print(f"FIGURE two_sims second camera moved {moved * 1000:.1f} mm {turned * 1000:.1f} mrad after the evidence, "
              f"{path(overlap)[0] * 1000:.1f} mm in all, at rest {rest_s * 1000:.0f} ms after the evidence")

        # VISION_STATUS: nothing was refused before; the first status after the pause counts the refused poses.
        before = [v for v in log["VISION_STATUS"] if v["utime"] < seen_at]
        check(before and before[-1]["poses_second_sender"] == 0, "no pose refused as a second sender's before")
        back = next(v for v in log["VISION_STATUS"] if v["log_utime"] >= recovered)
        refused = back["poses_second_sender"]
        # Every pose heard from the evidence until a window after the second sim stopped, bar the logger's losses.
        heard = [p["log_utime"] for p in log["CAMERA_POSE"] if p["log_utime"] >= second_at]
        expected = sum(1 for t in heard if decided_at <= t < gone_at)
        check(0.9 * expected <= refused <= len(heard),
              f"VISION_STATUS counts {refused:.0f} poses refused as a second sender's "
              f"(>= 90 % of the {expected} logged while both ran, <= all {len(heard)} logged since)")
        said = [l for l in stderr_of(s, "vision").splitlines() if "two senders publish CAMERA_POSE" in l]
        check(0 < len(said) <= OVERLAP_S + WINDOW_S + 2, f"vision said so {len(said)} times (rate-limited): "
                                                          f"'{said[0].strip() if said else ''}'")


if __name__ == "__main__":
    main_with_case(["two_sims"], test)
