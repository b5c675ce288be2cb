"""The receding-horizon controller: one formulation and solver re-solved from each measured state.

Each call builds the formulation's problem for the measured state along the reference over
the horizon and solves it. An NLP starts from the last solution, primal and dual, moved on by
the time elapsed since that solve (`elapsed_s / h` stages, interpolated between knots), with
the measured state put in its first knot (the nominal inputs go to the builds of a formulation
that weighs the deviation from them); the episode's first problem (nothing to move on) may
go to an initial solver and starts from the reference states with the nominal inputs. An MIQP
is built about the reference and the nominal inputs every time. A failed solve is counted by
the caller and answered with the previous plan's input at the elapsed time (None if there is
no plan). Measured states outside the model's state bounds are projected onto them (a round
pusher measured past the face's end would make the problem infeasible).

It knows no clock and no plant: the simulated episodes and the hardware stage both call it.
"""
from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from formulations.registry import FORMULATIONS
from solvers.problems import advance
from solvers.registry import get_solver
from solvers.config import SolverConfig

STAGE_SNAP = 1e-9  # elapsed / h within this of a whole number of stages counts as one


class ControlStep(NamedTuple):
    """One solve: the input to apply (inputs' first column), or None, the solver's result,
    the predicted horizon states (states, N+1) or None, and whether the initial solver made
    it."""

    u0: np.ndarray | None
    result: object
    horizon: np.ndarray | None
    initial: bool


class RecedingHorizonController:
    """`formulation` (a config of a registered formulation kind) on `problem` (the parameters
    its build reads, e.g. a pushing task's slider, limits, weights and horizon), solved by
    `solver` (and the first problem by `initial_solver`, if given). `u_nominal(t)` gives the
    nominal inputs over the horizon from time t (s); `state_lb`, `state_ub` bound the
    measured states."""

    def __init__(self, formulation, problem, solver: SolverConfig,
                 u_nominal: Callable[[float], np.ndarray], state_lb: np.ndarray,
                 state_ub: np.ndarray, initial_solver: SolverConfig | None = None):
        self.kind = FORMULATIONS.get(formulation.kind)
        self.formulation, self.problem = formulation, problem
        self.h = problem.horizon.h
        self.backend, self.settings = get_solver(solver.name), solver
        self.initial = (get_solver(initial_solver.name), initial_solver) \
            if initial_solver is not None else None
        self.u_nominal = u_nominal
        self.state_lb, self.state_ub = np.asarray(state_lb, float), np.asarray(state_ub, float)
        self.plan: tuple[np.ndarray, np.ndarray] | None = None  # states (., N+1), inputs (., N)
        self.warm: tuple | None = None  # NLP start for the next solve: (w, lam_x, lam_g)

    def stages(self, elapsed_s: float) -> float:
        """Stages of h the last solution moves on by after `elapsed_s` seconds."""
        s = elapsed_s / self.h
        return float(round(s)) if abs(s - round(s)) < STAGE_SNAP else s

    def solve(self, x: np.ndarray, x_ref: np.ndarray, t: float, elapsed_s: float,
              time_limit_s: float) -> ControlStep:
        """Solve from the measured state x along the reference states x_ref (states, N+1) at
        time t (s), `elapsed_s` after the previous solve."""
        x = np.clip(np.array(x, dtype=float), self.state_lb, self.state_ub)
        stages = self.stages(elapsed_s)
        if self.kind.problem_kind == "nlp":
            res, plan, initial = self._solve_nlp(x, x_ref, t, stages, time_limit_s)
        else:
            problem = self.kind.build(self.formulation, self.problem, x, x_ref, self.u_nominal(t))
            res = self.backend.solve(problem, self.settings, time_limit_s)
            plan = self.kind.plan(problem, res.solution) if res.success else None
            initial = False
        if plan is None:  # fallback: the previous plan's input at the elapsed time, or none
            if self.plan is None:
                return ControlStep(None, res, None, initial)
            self.plan = (advance(self.plan[0], stages), advance(self.plan[1], stages))
            return ControlStep(self.plan[1][:, 0], res, None, initial)
        self.plan = (plan["x"], plan["u"])
        return ControlStep(plan["u"][:, 0], res, plan["x"], initial)

    def _solve_nlp(self, x, x_ref, t, stages, time_limit_s):
        guess = None
        u_nominal = self.u_nominal(t) if self.warm is None or \
            self.kind.reads_nominal(self.formulation) else None
        if self.warm is None:  # the reference states from the measured state, nominal inputs
            states = x_ref.copy()
            states[:, 0] = x
            guess = {"x": states, "u": u_nominal}
        problem = self.kind.build(self.formulation, self.problem, x, x_ref, u_nominal, guess)
        if self.warm:
            problem = problem.started_from(*self.warm, stages=stages)
            first = problem.var_index["x"][0][0]  # the state variable of the first knot
            problem.w0[first:first + x.size] = x
        initial = self.warm is None and self.initial is not None
        backend, settings = self.initial if initial else (self.backend, self.settings)
        res = backend.solve(problem, settings, time_limit_s)
        plan = self.kind.plan(problem, res.solution) if res.success else None
        if res.success:
            self.warm = (res.solution, res.lam_x, res.lam_g)
        elif self.warm:
            self.warm = (problem.w0, problem.lam_x0, problem.lam_g0)
        return res, plan, initial
