"""Small pose helpers of the viewer (numpy). Frames as in math/include/esm/se3.hpp."""
import numpy as np


def quaternion_xyzw(R):
    """Rerun's (x, y, z, w) of a rotation matrix (Shepperd's method, the largest pivot)."""
    t = np.trace(R)
    if t > 0:
        s = 2 * np.sqrt(t + 1)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * np.sqrt(1 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0] * 4
        q[i] = s / 4
        q[j] = (R[j, i] + R[i, j]) / s
        q[k] = (R[k, i] + R[i, k]) / s
        q[3] = (R[k, j] - R[j, k]) / s
    return np.array(q)


def fit_pose(points_camera, points_world):
    """T_world_camera (R, t) with points_world ~ R points_camera + t, by least squares (Kabsch), or None
    for fewer than three points or points on a line."""
    P, Q = np.asarray(points_camera, float), np.asarray(points_world, float)
    if len(P) < 3:
        return None
    p0, q0 = P.mean(axis=0), Q.mean(axis=0)
    H = (P - p0).T @ (Q - q0)
    U, S, Vt = np.linalg.svd(H)
    if S[1] < 1e-9 * max(S[0], 1e-12):
        return None
    D = np.diag([1, 1, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, q0 - R @ p0
