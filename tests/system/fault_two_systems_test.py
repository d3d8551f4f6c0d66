"""Two systems started on one URL by mistake: a second sim, vision and controller join a running one.
Both visions publish FEATURES for camera 0, so both controllers see two senders' frames interleaved
(NewFrameFilter): each detects it within a few frames and commands zero with STATUS_TWO_SENDERS
(CONTROLLER_STATUS: FAULT, saying why), and neither follows the mixed frames. Both cameras come to
rest and stay at rest while both systems run; the sims say on stderr, at most about once a second,
whose twists they refuse. Once the second system is stopped, the first recovers and converges."""
import time

from fault_harness import (DETECT_S, STATUS_TWO_SENDERS, FaultSystem, evidence_of_two_senders, main_with_case,
                           moving_pose, path, safe_stop, split_poses, stderr_of)
from system_harness import check

STATE_FAULT = 4          # controller_status_t
SECOND_START = "-0.1,0.05,-1.2,0,0,-1.0"
OVERLAP_S = 2.5          # how long both systems run (the second needs about 0.8 s to publish its first frame)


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

        # Evidence of a second sender (NewFrameFilter): a FEATURES seq that goes back while its time goes on.
        # The first is the second sender's first frame (alone, it could be a restart); the second decides.
        frames = sorted({(r["log_utime"], r["seq"], r["utime"]) for r in log["FEATURES"] if r["log_utime"] >= second_at})
        evidence = evidence_of_two_senders(frames)
        check(len(evidence) >= 2, f"the log shows two senders ({len(evidence)} regressions of seq)")
        seen_at, decided_at = evidence[0], evidence[1]
        twists = log["TWIST"]
        ids = sorted({t["controller_id"] for t in twists})
        check(len(ids) == 2, f"two controllers published ({ids})")
        for cid in ids:
            mine = [t for t in twists if t["controller_id"] == cid and seen_at <= t["utime"] < gone_at]
            first = next((t for t in mine if t["status"] == STATUS_TWO_SENDERS), None)
            check(first is not None, f"controller {cid:.0f} detects two senders")
            delay = (first["utime"] - decided_at) / 1e6
            check(delay < DETECT_S, f"... {delay * 1000:.0f} ms after the frame that shows it (< {DETECT_S * 1000:.0f} ms), "
                                    f"{(first['utime'] - seen_at) / 1000:.0f} ms after the second sender's first frame")
            later = [t for t in mine if t["utime"] >= first["utime"]]
            odd = [t for t in later if t["status"] != STATUS_TWO_SENDERS or moving_pose(t)]
            check(not odd, f"... and commands zero, STATUS_TWO_SENDERS, in all {len(later)} twists while both systems run"
                  + (f" ({len(odd)} not: the first with status {odd[0]['status']:.0f}, "
                     f"{(odd[0]['utime'] - first['utime']) / 1000:.0f} ms after the first)" if odd else ""))
            status = [st for st in log["CONTROLLER_STATUS"] if st["controller_id"] == cid and first["utime"] < st["utime"] < gone_at]
            check(status and all(st["state"] == STATE_FAULT and "two senders" in st["message"] for st in status),
                  f"... and reports FAULT: '{status[-1]['message'] if status else ''}'")
            print(f"FIGURE two_systems controller {cid:.0f} detected {(first['utime'] - seen_at) / 1000:.0f} ms after the "
                  f"second sender's first frame")
        first_poses, second_poses = split_poses(log["CAMERA_POSE"], second_at)
        check(len(second_poses) > 100, f"the second sim's poses are told apart ({len(second_poses)})")
        # The first camera was servoing: it stops as after any fault, from the second sender's first frame.
        safe_stop(first_poses, seen_at, gone_at, trigger_s=(decided_at - seen_at) / 1e6 + DETECT_S)
        overlap = [p for p in second_poses if p["utime"] < gone_at]
        moved, turned = path(overlap)
        rest = next((p for p in overlap if not moving_pose(p) and p["utime"] > seen_at), None)
        check(rest is not None and all(not moving_pose(p) for p in overlap if p["utime"] >= rest["utime"]),
              f"the second camera is at rest while both run (it moved {moved * 1000:.1f} mm, {turned * 1000:.1f} mrad)")
        print(f"FIGURE two_systems second camera moved {moved * 1000:.1f} mm {turned * 1000:.1f} mrad")
        for sim in ("sim", "sim2"):
            lines = [l for l in stderr_of(s, sim).splitlines() if "refusing twists of controller" in l]
            check(0 < len(lines) <= OVERLAP_S + 3, f"{sim} said {len(lines)} times whose twists it refuses (rate-limited)")
        check("two senders publish features" in stderr_of(s, "controller"), "the first controller says why it stopped")


if __name__ == "__main__":
    main_with_case(["two_systems"], test)
