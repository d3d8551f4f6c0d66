"""Starting and stopping the system's processes: one place for launch.py, replay.py, teach.py and the
end-to-end tests.

Each process runs in its own session, so a Ctrl-C reaches the launcher only, which then stops the
processes in order: the controller first (its last twist is zero), the logger last (it records
everyone's last words). A process that does not stop within 3 s of SIGINT is killed."""
import signal
import subprocess
import time

STOP_ORDER = ["monitor", "arming", "teach", "player", "controller", "vision", "sim", "logger"]


class ProcessGroup:
    def __init__(self):
        self.procs = {}  # name -> Popen, in start order

    def start(self, name, cmd, stderr=None, stdout=subprocess.DEVNULL, text=False):
        proc = subprocess.Popen(cmd, stdout=stdout, stderr=stderr, start_new_session=True, text=text)
        self.procs[name] = proc
        return proc

    def exited(self, *ignore):
        """The names of the processes that have already exited, other than `ignore`."""
        return [n for n, p in self.procs.items() if n not in ignore and p.poll() is not None]

    def stop(self, *names):
        """SIGINT to each named process (all, by default) in STOP_ORDER, then the others in start order."""
        wanted = list(names) or list(self.procs)
        ordered = [n for n in STOP_ORDER if n in wanted] + [n for n in wanted if n not in STOP_ORDER]
        for name in ordered:
            proc = self.procs.get(name)
            if proc is None or proc.poll() is not None:
                continue
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=3)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            if name == "controller":
                time.sleep(0.1)  # let the logger catch the final twist
