"""A planner written in Python for conisim's `planner.type: python` (docs/python.md): the FOA
point-mass field (Eqs. 5-7 and 13 of the CoNi-OA paper, the point-mass form of Eq. 4) in numpy.

Each of the H steps: the weights w_j = (D_scal / D_j)^2 of the LiDAR points, D_j their distance
to the robot sphere (horizontal, as planner.coni_oa.planar); r the weighted sum of the unit
directions away from them, normalised by min(sum w, w_max) when that exceeds 1 (Eq. 6); the
initial velocity v_task + k_p (goal - xi) (Eq. 13, at most V_MAX); and, when it points into the
field (r . v < 0), the modulation M = E diag(1 - |r|, 1 + |r|, 1 + |r|) E^T with E's first column
along r. The positions and velocities go back to conisim, which adds the attitude and thrust by
the baselines' flatness step.

    planner:
      type: python
      python: {module: foa_numpy, callable: plan, path: examples}
"""
import numpy as np

D_SCAL = 0.1122   # m, as planner.coni_oa.d_scal_m
RADIUS = 0.2      # m, the UAV's collision sphere
W_MAX = 3.0       # Eq. 6
K_P = 5.0         # 1/s, Eq. 13
V_MAX = 2.0       # m/s
D_MIN = 1e-3      # m: the floor of D_j (FOA's)


def _modulate(v, r):
    n = np.linalg.norm(r)
    if n < 1e-9 or r @ v >= 0.0:
        return v
    e1 = r / n
    helper = np.array([0.0, 0.0, 1.0]) if abs(e1[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e2 = np.cross(helper, e1)
    e2 /= np.linalg.norm(e2)
    e3 = np.cross(e1, e2)
    E = np.column_stack([e1, e2, e3])
    m = min(n, 1.0)
    return E @ np.diag([1.0 - m, 1.0 + m, 1.0 + m]) @ E.T @ v


def plan(obs):
    pts = obs["points_N"]                      # (n, 3) float32, read-only
    dt, H = obs["dt_s"], obs["horizon"]
    xi = np.array(obs["p_NB_N"], dtype=float)
    task_p, task_v = obs["task_p_N"], obs["task_v_N"]
    p_out, v_out = np.empty((H, 3)), np.empty((H, 3))
    q = pts.astype(float) if len(pts) else np.zeros((0, 3))
    for i in range(H):
        v = task_v[i] + K_P * (task_p[i] - xi)
        speed = np.linalg.norm(v)
        if speed > V_MAX:
            v *= V_MAX / speed
        if len(q):
            d = xi - q
            d[:, 2] = 0.0                          # planar: each point stands for a column
            dist = np.linalg.norm(d, axis=1)
            D = np.maximum(dist - RADIUS, D_MIN)
            w = (D_SCAL / D) ** 2
            unit = d / np.maximum(dist, 1e-9)[:, None]
            r = (w[:, None] * unit).sum(axis=0)
            s = w.sum()
            if min(s, W_MAX) > 1.0:
                r /= min(s, W_MAX)
            v = _modulate(v, r)
        xi = xi + v * dt
        p_out[i], v_out[i] = xi, v
    return {"p": p_out, "v": v_out}
