"""The arm of a JOINT_STATE, drawn where it is: a robot file (the simulator's, sim/robots/*.yaml:
standard DH rows dh_a, dh_alpha, dh_d and the base's pose T_world_base) gives the links' joint
origins for the message's joint angles, in the world. Without a robot file only the joint angles
are plotted: the flange pose is in the base frame, and the base's place in the world is not on the bus."""
import re
from pathlib import Path

import numpy as np

KEYS = ("dh_a", "dh_alpha", "dh_d", "T_world_base")


def rotation_from_vector(r):
    """Rodrigues: the rotation about r by |r| (se3.hpp's rotation vectors)."""
    theta = float(np.linalg.norm(r))
    if theta < 1e-12:
        return np.eye(3)
    k = np.asarray(r, float) / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def pose_from_vector(v):
    T = np.eye(4)
    T[:3, :3] = rotation_from_vector(v[3:6])
    T[:3, 3] = v[:3]
    return T


class ArmModel:
    def __init__(self, path):
        """Reads the keys it needs from an OpenCV YAML robot file ('key: [ numbers ]' lines)."""
        text = Path(path).read_text()
        values = {}
        for key in KEYS:
            m = re.search(rf"^{key}:\s*\[([^\]]*)\]", text, re.M)
            if not m:
                raise SystemExit(f"view: robot file {path} has no '{key}: [...]'")
            values[key] = np.array([float(x) for x in m.group(1).split(",")])
        self.a, self.alpha, self.d = values["dh_a"], values["dh_alpha"], values["dh_d"]
        if not (len(self.a) == len(self.alpha) == len(self.d)) or len(values["T_world_base"]) != 6:
            raise SystemExit(f"view: robot file {path}: the DH rows or T_world_base have the wrong length")
        self.T_world_base = pose_from_vector(values["T_world_base"])
        self.joints = len(self.a)

    def joint_origins(self, q):
        """The base and each DH frame's origin, in the world, for joint angles q (rad); None when q
        does not fit the robot or is not finite."""
        q = np.asarray(q, float)
        if q.shape != (self.joints,) or not np.isfinite(q).all():
            return None
        T = self.T_world_base.copy()
        points = [T[:3, 3].copy()]
        for qi, a, alpha, d in zip(q, self.a, self.alpha, self.d):
            # Standard DH: RotZ(q) TransZ(d) TransX(a) RotX(alpha).
            c, s, ca, sa = np.cos(qi), np.sin(qi), np.cos(alpha), np.sin(alpha)
            T = T @ np.array([[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s], [0, sa, ca, d], [0, 0, 0, 1]])
            points.append(T[:3, 3].copy())
        return np.array(points), T
