"""The scene and its camera images, from the project's own C++ (esm-render-poses), so the viewer draws
exactly what the simulated camera saw: one renderer, one scene parser."""
import json
import subprocess

import numpy as np


class SceneClient:
    """Starts esm-render-poses once; describe() comes from its first line, render() from its frames."""

    def __init__(self, binary, scene=None):
        cmd = [str(binary)] + (["--scene", str(scene)] if scene else [])
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        line = self.proc.stdout.readline()
        if not line:
            raise SystemExit(f"view: {binary} gave no scene (exit code {self.proc.wait()})")
        self.scene = json.loads(line)
        self.width, self.height = self.scene["width"], self.scene["height"]

    def render(self, position, quaternion_wxyz):
        """The 8-bit grey image seen from T_world_camera (position in m, R_world_camera as w, x, y, z)."""
        self.proc.stdin.write((" ".join(repr(float(x)) for x in (*position, *quaternion_wxyz)) + "\n").encode())
        self.proc.stdin.flush()
        size = self.width * self.height
        data = self.proc.stdout.read(size)
        if len(data) != size:
            raise SystemExit("view: esm-render-poses stopped mid-frame")
        return np.frombuffer(data, dtype=np.uint8).reshape(self.height, self.width)

    def close(self):
        if self.proc.poll() is None:
            self.proc.stdin.close()
            self.proc.wait(timeout=5)


def describe(binary, scene=None):
    out = subprocess.run([str(binary), "--describe"] + (["--scene", str(scene)] if scene else []),
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[0])
