"""The paper's claim in the running system (Sec. VI): from the same start, the Gauss-Newton law with
the current interaction matrix (jp-current) retreats along the optical axis far more than PMJ."""
import time

from system_harness import System, check, main


def run(build, port, law):
    with System(build, port, f"retreat_{law}") as s:
        s.logger()
        s.sim()
        s.vision()
        time.sleep(0.3)
        s.controller(law=law, gain=2.0)
        summary = s.monitor(timeout=15)
        s.stop()
        return summary


def test(build, port):
    pmj = run(build, port, "pmj")
    jp = run(build, port, "jp-current")
    check(jp.get("converged") == "yes", "jp-current converges too")
    retreat_pmj, retreat_jp = float(pmj["max_retreat_m"]), float(jp["max_retreat_m"])
    check(retreat_jp > 0.05, f"jp-current retreats {retreat_jp:.4f} m (> 5 cm)")
    check(retreat_jp > 10 * max(retreat_pmj, 1e-3), f"... more than 10x PMJ's {retreat_pmj:.5f} m")


if __name__ == "__main__":
    main(test)
