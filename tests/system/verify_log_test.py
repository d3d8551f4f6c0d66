"""verify-log recomputes the twists of a run with a law that has memory (BFGS) bit for bit, and it
does notice a twist that differs from what the configuration and features give."""
import struct
import subprocess
import time

from system_harness import System, check, main


def test(build, port):
    with System(build, port, "verify_log") as s:
        s.logger()
        s.sim()
        s.vision()
        time.sleep(0.3)
        s.controller(law="bfgs", gain=1.0)
        time.sleep(2.5)
        s.stop()
        v = s.verify_log()
        check(v.get("recomputed", 0) > 20, f"verify-log recomputed {v.get('recomputed')} steps")
        s.check_log_verifies(v)

        # The same run, checked against another law's configuration: every moving twist must differ.
        tampered = s.dir / "tampered.lcmlog"
        tamper = str(s.tools.parent / "tests" / "system" / "esm-log-tamper-config")
        subprocess.run([tamper, str(s.log), str(tampered), "law", "jp-current"], check=True)
        w = s.verify_log(tampered)
        check(w.get("mismatches", 0) > 20, f"with the wrong law, verify-log finds {w.get('mismatches')} mismatches")
        # The twists' velocities as logged, their status not: a twist is its status too.
        subprocess.run([tamper, str(s.log), str(tampered), "status", "1"], check=True)
        w = s.verify_log(tampered)
        check(w.get("mismatches", 0) > 20, f"with moving twists marked rank-deficient, verify-log finds "
                                           f"{w.get('mismatches')} mismatches")


if __name__ == "__main__":
    main(test)
