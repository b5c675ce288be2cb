"""The planner's own model as a simulator, at a finer step (the failure decomposition's
`fine_step` replay, pipeline.tasks.arm_execution): the arm and the box under the plan's joint
torques, each held over its plan step, integrated by the NLP's own backward Euler step and
contact rows (formulations.arm.cito) at the step h / refine.

Each sub-step is the one-stage NLP (`stage_template`) with the state at its start and the
torques fixed and the velocity cost removed, and every slack (the pairs' and the friction
law's) bounded by `slack_max`: the complementarity rows then hold to that tolerance, so no
sub-step buys a force at a distance with slack (a penalised slack alone let IPOPT stop at such
a local minimum: 0.44 N at 1 cm for a slack of 5e-3).
Given the plan's arm path instead, the arm's joints are fixed on it (positions on the line
between knots, the step's velocity) and the torques are free (unbounded): the box and the
forces are then the model's answer to an arm that moves as planned. Rows of the arm's state alone (the tip
above the table, the links' clearance) are then constants no sub-step can change, and are
left out: between knots the path may dip below them by tens of microns. A sub-step the solver
does not solve ends the simulation there.
"""
from __future__ import annotations

from dataclasses import replace

import casadi as ca
import numpy as np

from formulations.arm.cito import ArmCitoFormulation, ArmHorizon, ArmLimits, stage_template
from formulations.arm.scene import ArmScene
from solvers.registry import get_solver


class PlannerModelSim:
    """One formulation's model at the step `h / refine` (s), every slack at most `slack_max`
    (m N for a pair's, the friction law's own unit for its), its sub-steps solved by the NLP
    solver `settings` names (a solvers.config.SolverConfig)."""

    def __init__(self, cfg: ArmCitoFormulation, scene: ArmScene, horizon: ArmHorizon,
                 limits: ArmLimits, refine: int, settings, slack_max: float) -> None:
        self.refine, self.h = refine, horizon.h / refine
        form = cfg.model_copy(update={"velocity_weight": 0.0, "slack_homotopy": ()})
        self.problem = stage_template(form, scene, horizon.model_copy(update={"h": self.h}),
                                      limits)
        self.backend, self.settings = get_solver(settings.name), settings
        self._x = self.problem.var_columns["x"]       # (nx, 2): the step's start and end
        self._tau = self.problem.var_columns["tau"][:, 0]
        n_arm = 2 * self._tau.size
        fixed = np.zeros(self.problem.w.numel(), bool)
        fixed[self._x[:, 0]] = fixed[self._x[:n_arm, 1]] = True
        rows, cols = ca.jacobian(self.problem.g, self.problem.w).sparsity().get_triplet()
        depends = np.zeros(self.problem.g.numel(), bool)
        depends[np.asarray(rows)[~fixed[np.asarray(cols, int)]]] = True
        self._arm_only_rows = ~depends                # constant once the arm is fixed
        self._slacks = np.concatenate([cols.ravel() for name, cols in
                                       self.problem.var_columns.items()
                                       if name == "slack" or name.startswith("s_")])
        self.slack_max = slack_max

    def simulate(self, x_init: np.ndarray, goal: np.ndarray, tau: np.ndarray,
                 arm_path: tuple[np.ndarray, np.ndarray] | None = None
                 ) -> tuple[np.ndarray, int, str]:
        """The states at the plan's knots (nx, N+1) from `x_init` under the torques `tau`
        (6, N, N m), or with the arm on `arm_path` (the plan's q, v (6, N+1), rad, rad/s), the
        number of sub-steps solved and the last solver status; knots past a failed sub-step
        are NaN."""
        n, n_arm = tau.shape[1], tau.shape[0]
        states = np.full((x_init.size, n + 1), np.nan)
        states[:, 0] = x = np.asarray(x_init, float)
        base = self.problem.with_values({"x_init": x_init, "goal": goal, "slack_scale": 1.0})
        ubw = base.ubw.copy()
        ubw[self._slacks] = self.slack_max
        base = replace(base, ubw=ubw)
        w, solved, status = base.w0.copy(), 0, "not run"
        arm_next = self._x[:2 * n_arm, 1]
        if arm_path is not None:
            lbg, ubg = base.lbg.copy(), base.ubg.copy()
            lbg[self._arm_only_rows], ubg[self._arm_only_rows] = -np.inf, np.inf
            base = replace(base, lbg=lbg, ubg=ubg)
        for k in range(n):
            for i in range(1, self.refine + 1):
                lb, ub = base.lbw.copy(), base.ubw.copy()
                lb[self._x[:, 0]] = ub[self._x[:, 0]] = x
                w[self._x[:, 0]], w[self._x[:, 1]], w[self._tau] = x, x, tau[:, k]
                if arm_path is None:
                    lb[self._tau] = ub[self._tau] = tau[:, k]
                else:  # a kinematic arm: whatever torque its path takes
                    lb[self._tau], ub[self._tau] = -np.inf, np.inf
                    s = i / self.refine
                    q, v = arm_path
                    lb[arm_next] = ub[arm_next] = w[arm_next] = np.r_[
                        (1 - s) * q[:, k] + s * q[:, k + 1], v[:, k + 1]]
                res = self.backend.solve(replace(base, w0=w, lbw=lb, ubw=ub), self.settings)
                status = res.status
                if not res.success:
                    return states, solved, status
                solved += 1
                w = res.solution.copy()
                x = w[self._x[:, 1]]
            states[:, k + 1] = x
        return states, solved, status
