"""Hand-made arm plans for the tests."""
import numpy as np

from formulations.arm.ur3e import dynamics
from pipeline.tasks import arm_pushing


def free_motion(task) -> tuple[np.ndarray, dict]:
    """A plan that pans the arm away from the box and back without touching it, with the
    torques of its own backward Euler steps: (x0, traj), the box at rest at its start and no
    pair carrying force."""
    x0 = arm_pushing.start_state(task)
    n, h = task.horizon.n, task.horizon.h
    t = np.arange(n + 1) * h
    q = x0[:6, None] + np.outer([0.3, 0.0, 0.0, 0.1, 0.2, 0.0], np.sin(np.pi * t / t[-1]) ** 2)
    v = np.c_[np.zeros(6), np.diff(q, axis=1) / h]
    inv = dynamics().inverse_dynamics
    tau = np.array([np.asarray(inv(q[:, k + 1], v[:, k + 1], (v[:, k + 1] - v[:, k]) / h)).ravel()
                    for k in range(n)]).T
    n_box = x0.size // 2 - 6
    traj = {"q": q, "v": v, "tau": tau, "q_box": np.repeat(x0[12:12 + n_box, None], n + 1, 1),
            "v_box": np.zeros((n_box, n + 1))}
    for c in range(len(task.scene.pairs)):
        traj[f"fn_{c}"], traj[f"ft_{c}"] = np.zeros(n), np.zeros((2, n))
    return x0, traj
