#!/usr/bin/env python3
"""Starts a logged run of the system: lcm-logger, esm-sim, esm-vision, esm-controller, and esm-monitor
for the summary. Stops them all cleanly (SIGINT, controller first so that its last twist is zero) on
Ctrl-C, on convergence with --until-converged, or at the timeout. Prints the summary and the log's path.

The simulator starts disarmed (docs/drivers.md); launch arms it once valid FEATURES have been seen
(esm-driver-command arm --wait-features), or at once with --arm-at-start, for this run's controller
only (--controller-id, by default one launch picks from the clock): a controller of another system on
the same URL is never followed. A host that runs the sim without the controller (--only) arms for the
--controller-id given, or else for the first controller heard. --robot ur5e runs the simulated arm
instead of the free camera.

--only PART (repeatable: vision, controller, sim, logger; default all) starts part of the system, for a
cell whose camera, controller and robot are on different hosts: each host runs its own part with the
same --lcm-url, whose ttl must then be 1 (docs/system.md, "Multi-host"). The sim part includes the
arming tool, the controller part the monitor (it follows this host's controller); a host without
the controller runs until --timeout, Ctrl-C or the exit of one of its own processes.

Scenario files (scenarios/*.conf) hold 'name: value' lines whose names are launch's own flags (scene,
start, desired, law, gain, timeout, desired-file, ...); flags given on the command line override them. teach.py and replay.py reuse the process handling below.
"""
import argparse
import datetime
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "py"))
from esmpy.lcm_url import default_url, with_receive_buffer  # noqa: E402
from esmpy.processes import ProcessGroup  # noqa: E402

# Below esm-controller's default 80: the loop that commands the robot comes first.
LOGGER_PRIORITY = 50


def realtime_logger(logger):
    """The logger under SCHED_FIFO when this user may have it, else as it is, with a warning."""
    if os.geteuid() == 0 or resource.getrlimit(resource.RLIMIT_RTPRIO)[0] >= LOGGER_PRIORITY:
        return ["chrt", "--fifo", str(LOGGER_PRIORITY)] + logger
    print(f"launch: warning: SCHED_FIFO {LOGGER_PRIORITY} not allowed (root or RLIMIT_RTPRIO); the logger runs "
          "unprioritised and may lose messages on a busy machine", file=sys.stderr)
    return logger


# The parts of the system, each runnable on its own host (--only).
PARTS = ("vision", "controller", "sim", "logger")
# Vision renders each frame on a pose's arrival, so it makes no more frames than the simulator sends
# poses (200 Hz by default), and it waits up to a pose period for each. A camera asked to run as fast
# as it can, or above FAST_CAMERA_HZ, gets poses at the simulator's integration rate.
FAST_CAMERA_HZ = 50
FAST_POSE_HZ = 1000


def read_scenario(name):
    path = Path(name)
    if not path.exists():
        path = Path(__file__).parent / "scenarios" / (name + ".conf")
    if not path.exists():
        known = sorted(p.stem for p in (Path(__file__).parent / "scenarios").glob("*.conf"))
        sys.exit(f"launch: no scenario '{name}' (known: {', '.join(known)})")
    # The grammar of every --config file of the processes (common/flag_parser.hpp): "name: value" or
    # "name = value", '#' comments, a key at most once; the names are launch's own flag names.
    values = {}
    for number, line in enumerate(path.read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        cut = min((i for i in (line.find(":"), line.find("=")) if i >= 0), default=-1)
        if cut < 0:
            sys.exit(f"launch: {path}:{number}: expected 'name: value'")
        key, value = line[:cut].strip().removeprefix("--"), line[cut + 1:].strip().strip('"')
        if key in values:
            sys.exit(f"launch: {path}:{number}: '{key}' is set twice")
        values[key] = (value, number)
    return path, values


def negatives_as_values(argv):
    """['--start', '-0.1,0,...'] -> ['--start=-0.1,0,...']: argparse takes a value that starts with '-'
    and is not a plain number for a flag, so a pose whose first number is negative would be refused."""
    out = []
    for arg in argv:
        if out and out[-1].startswith("--") and "=" not in out[-1] and len(arg) > 1 and arg[0] == "-" and \
                (arg[1].isdigit() or arg[1] == "."):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def parse_args(argv):
    p = argparse.ArgumentParser(prog="tools/esm launch", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default="default", help="a name in tools/launch/scenarios or a file")
    p.add_argument("--law", help="control law (esm-controller --help lists them)")
    p.add_argument("--start", help="initial camera pose TX,TY,TZ,RX,RY,RZ")
    p.add_argument("--desired", help="goal camera pose TX,TY,TZ,RX,RY,RZ")
    p.add_argument("--desired-file", help="desired features saved by 'tools/esm teach'")
    p.add_argument("--gain", type=float, help="controller gain, 1/s")
    p.add_argument("--until-converged", action="store_true", help="stop when the controller reports convergence")
    p.add_argument("--timeout", type=float, help="seconds before stopping")
    p.add_argument("--lcm-url", default=default_url())
    p.add_argument("--log-dir", default=str(ROOT / "logs"), help="where the log goes (default logs/)")
    p.add_argument("--log", help="the log file (default LOG_DIR/<time>.lcmlog)")
    p.add_argument("--publish-images", action="store_true", help="log the camera images too (about 300 KB each)")
    p.add_argument("--controller-rate", type=float, help="controller loop rate, Hz")
    p.add_argument("--camera-rate", type=float,
                   help="vision frame rate, Hz; 0: as fast as it can (0 or above 50 Hz: the simulator sends poses "
                        "at 1 kHz). The controller's stale threshold follows the real frame interval either way; a "
                        "rate also sets its step period and the threshold's ceiling (3 periods), 0 leaves them at 30 Hz")
    p.add_argument("--supersampling", type=int,
                   help="vision's render: samples per pixel along each axis (esm-vision --supersampling)")
    p.add_argument("--quad-decimate", type=float, help="vision's AprilTag quad_decimate (esm-vision --quad-decimate)")
    p.add_argument("--realtime", action="store_true",
                   help="controller loop at SCHED_FIFO with mlockall; lcm-logger at SCHED_FIFO "
                        f"{LOGGER_PRIORITY}, below the controller, so that a busy machine does not make it lose messages")
    p.add_argument("--summary", help="also write the summary to this file")
    p.add_argument("--robot", help="simulate this arm (sim/robots/NAME.yaml, e.g. ur5e); default: the free camera")
    p.add_argument("--robot-file", help="simulate the arm of this robot file")
    p.add_argument("--arm-at-start", action="store_true",
                   help="arm the simulator at start instead of once valid FEATURES have been seen")
    p.add_argument("--arm-min-points", type=int, default=4, help="valid feature points needed before arming")
    p.add_argument("--controller-id", type=int, default=0,
                   help="the controller's id, which the monitor follows and the sim is armed for (default 0: launch "
                        "picks one; with --only and no controller part, the sim follows the first controller heard)")
    p.add_argument("--build", default=os.environ.get("ESM_BUILD_DIR") or str(ROOT / "build"),
                   help="build folder holding bin/esm-* (default ESM_BUILD_DIR or build/)")
    p.add_argument("--quiet", action="store_true", help="send the processes' stderr to files beside the log")
    p.add_argument("--scene", default="scene/scenes/default.yaml", help="scene file (relative to the repository)")
    p.add_argument("--only", action="append", choices=PARTS, metavar="PART",
                   help=f"start only this part ({', '.join(PARTS)}; repeatable; default all): one host's share")
    argv = negatives_as_values(argv)
    # The scenario file holds defaults for launch's own flags, under the same names; flags override it.
    path, scenario = read_scenario(p.parse_known_args(argv)[0].scenario)
    flags = {a.option_strings[0].removeprefix("--"): a for a in p._actions if a.option_strings}
    defaults = {}
    for key, (value, number) in scenario.items():
        action = flags.get(key)
        if action is None or key == "scenario":
            sys.exit(f"launch: {path}:{number}: unknown setting '{key}' (one of launch's flags: tools/esm launch --help)")
        try:
            defaults[action.dest] = action.type(value) if action.type else value
        except ValueError:
            sys.exit(f"launch: {path}:{number}: '{value}' is not a valid --{key}")
    p.set_defaults(**defaults)
    args = p.parse_args(argv)
    args.law = args.law or "pmj"
    args.start = args.start or "0,0,-1,0,0,0"
    args.desired = args.desired or "0,0,-1,0,0,0"
    args.gain = 0.5 if args.gain is None else args.gain
    args.timeout = 60.0 if args.timeout is None else args.timeout
    args.only = [part for part in PARTS if part in (args.only or PARTS)]
    if args.controller_id < 0:
        sys.exit("launch: --controller-id must be positive (0: launch picks one)")
    if args.controller_id == 0 and "controller" in args.only:
        args.controller_id = time.time_ns() // 1000
    scene = Path(args.scene)
    args.scene = str(scene if scene.is_absolute() else ROOT / scene)
    return args


class Run:
    def __init__(self, args):
        self.args = args
        self.bin = Path(args.build) / "bin"
        self.processes = ProcessGroup()
        stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
        self.log = Path(args.log) if args.log else Path(args.log_dir) / f"{stamp}.lcmlog"
        self.stamp = stamp
        self.log.parent.mkdir(parents=True, exist_ok=True)

    def start(self, name, cmd):
        exe = Path(cmd[0])
        if not exe.is_absolute() and "/" in cmd[0]:
            exe = Path.cwd() / exe
        if "/" in cmd[0] and not exe.exists():
            sys.exit(f"launch: {exe} is missing; build first (tools/esm build)")
        err = open(self.log.with_suffix(f".{name}.err"), "w") if self.args.quiet else None
        return self.processes.start(name, cmd, stderr=err,
                                    stdout=subprocess.PIPE if name == "monitor" else subprocess.DEVNULL, text=True)

    def stop(self):
        self.processes.stop()

    def run(self):
        a = self.args
        url = a.lcm_url
        parts = a.only
        missing = [part for part in PARTS if part not in parts]
        if missing:
            print(f"launch: starting {', '.join(parts)} only; not starting {', '.join(missing)} "
                  f"(expected on other hosts, on {url})", file=sys.stderr)
            if "ttl=0" in url or "ttl=" not in url:
                print("launch: warning: this URL's ttl is 0, so nothing leaves this host; other hosts need "
                      "?ttl=1 (docs/system.md, Multi-host)", file=sys.stderr)
        try:
            if "logger" in parts:
                logger = ["lcm-logger", "--quiet", "--force", f"--lcm-url={with_receive_buffer(url)}", str(self.log)]
                self.start("logger", realtime_logger(logger) if a.realtime else logger)
            if "sim" in parts:
                self.start_sim(url)
            if "vision" in parts:
                vision = [str(self.bin / "esm-vision"), "--lcm-url", url, "--scene", a.scene]
                if a.publish_images:
                    vision.append("--publish-images")
                if a.camera_rate is not None:
                    vision += ["--rate", str(a.camera_rate)]
                if a.supersampling is not None:
                    vision += ["--supersampling", str(a.supersampling)]
                if a.quad_decimate is not None:
                    vision += ["--quad-decimate", str(a.quad_decimate)]
                self.start("vision", vision)
            if "controller" in parts:
                summary, code = self.run_controller(url)
            else:
                summary, code = "", self.wait_for_own_processes()
            # The arming tool's work is done once it exits 0.
            crashed = [n for n in self.processes.exited("monitor")
                       if not (n == "arming" and self.processes.procs[n].returncode == 0)]
        finally:
            self.stop()
        print(summary, end="")
        if "logger" in parts:
            print(f"log: {self.log}")
        if a.summary:
            Path(a.summary).write_text(summary + (f"log: {self.log}\n" if "logger" in parts else ""))
        if crashed:
            print(f"launch: stopped early: {', '.join(crashed)}", file=sys.stderr)
            return 1
        return code

    def start_sim(self, url):
        a = self.args
        sim = [str(self.bin / "esm-sim"), "--lcm-url", url, "--scene", a.scene, "--start", a.start]
        if a.robot:
            sim += ["--robot", a.robot]
        if a.robot_file:
            sim += ["--robot-file", a.robot_file]
        if a.camera_rate is not None and (a.camera_rate == 0 or a.camera_rate > FAST_CAMERA_HZ):
            sim += ["--publish-rate", str(FAST_POSE_HZ)]
        self.start("sim", sim)
        arming = [str(self.bin / "esm-driver-command"), "arm", "--lcm-url", url, "--sender", "launch",
                  "--controller-id", str(a.controller_id), "--timeout", str(a.timeout), "--confirm-timeout", "10"]
        if not a.arm_at_start:
            arming += ["--wait-features", str(a.arm_min_points)]
        self.start("arming", arming)

    def run_controller(self, url):
        """Starts the controller and its monitor; returns the monitor's summary and exit code once it ends."""
        a = self.args
        # One id for the controller, the monitor and the sim's arming: each follows this run's controller only.
        controller_id = str(a.controller_id)
        controller = [str(self.bin / "esm-controller"), "--lcm-url", url, "--scene", a.scene, "--law", a.law,
                      "--gain", str(a.gain), "--controller-id", controller_id]
        controller += ["--desired-file", a.desired_file] if a.desired_file else ["--desired-pose", a.desired]
        if a.controller_rate:
            controller += ["--rate", str(a.controller_rate)]
        if a.camera_rate:  # 0 (as fast as vision can) is no rate to plan on: the threshold follows the frames
            controller += ["--camera-rate", str(a.camera_rate)]
        if a.realtime:
            controller.append("--realtime")
        self.start("controller", controller)
        monitor = [str(self.bin / "esm-monitor"), "--lcm-url", url, "--desired-pose", a.desired,
                   "--timeout", str(a.timeout), "--controller-id", controller_id]
        if a.until_converged:
            monitor.append("--until-converged")
        mon = self.start("monitor", monitor)
        try:
            summary, _ = mon.communicate()
            return summary, mon.returncode
        except KeyboardInterrupt:
            mon.send_signal(signal.SIGINT)
            summary, _ = mon.communicate()
            return summary, 130

    def wait_for_own_processes(self):
        """Without the controller here, nothing local tells convergence: runs until the timeout, Ctrl-C,
        or the exit of one of this host's processes (the arming tool's exit 0 is its work done)."""
        end = time.monotonic() + self.args.timeout
        try:
            while time.monotonic() < end:
                ended = [n for n in self.processes.exited()
                         if not (n == "arming" and self.processes.procs[n].returncode == 0)]
                if ended:
                    return 1
                time.sleep(0.1)
        except KeyboardInterrupt:
            return 130
        return 0


def main(argv):
    return Run(parse_args(argv)).run()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
