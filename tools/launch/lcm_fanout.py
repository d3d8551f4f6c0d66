#!/usr/bin/env python3
"""What one LCM publish costs the sender against the number of processes listening on its URL.

LCM's udpm transport puts every channel on one multicast group and port, so every LCM process on
the host receives every message, and the kernel's multicast loopback hands each of them a copy
within the sender's call. This publishes a FEATURES-sized message (400 bytes) every 2 ms with 0, 1,
3 and 5 idle listeners (lcm-logger writing to /dev/null) and prints the call's p50 and p99, all in
one run, so that the ratios hold on a noisy machine. A running system has 5: logger, simulator,
vision (its own socket hears what it sends), controller and monitor.

    build/venv/bin/python tools/launch/lcm_fanout.py      # tools/esm venv makes build/venv"""
import argparse
import os
import subprocess
import sys
import time

import lcm


def publish_times_us(url, listeners, count):
    env = dict(os.environ, LCM_DEFAULT_URL=url)
    loggers = [subprocess.Popen(["lcm-logger", "--quiet", "--force", "/dev/null"], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(listeners)]
    try:
        time.sleep(0.5)
        bus, payload, times = lcm.LCM(url), bytes(400), []
        for _ in range(count):
            began = time.perf_counter_ns()
            bus.publish("LCM_FANOUT_PROBE", payload)
            times.append((time.perf_counter_ns() - began) / 1000)
            time.sleep(0.002)
    finally:
        for logger in loggers:
            logger.terminate()
            logger.wait()
    return sorted(times)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--count", type=int, default=3000, help="publishes per measurement")
    parser.add_argument("--lcm-url", default="udpm://239.255.76.67:7913?ttl=0", help="a private port")
    a = parser.parse_args(argv)
    for k in range(1, a.rounds + 1):
        for listeners in (0, 1, 3, 5):
            t = publish_times_us(a.lcm_url, listeners, a.count)
            print(f"round {k}: {listeners} listeners: publish p50 {t[len(t) // 2]:6.1f} us, "
                  f"p99 {t[int(len(t) * 0.99)]:6.1f} us", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
