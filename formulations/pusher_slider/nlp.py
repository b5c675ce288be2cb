"""The direct NLP (9) for quasi-static pushing: absolute states and inputs, friction as STC or CC.

Decision variables per knot k = 0..N-1: state x_k = [x, y, theta, py], normal force fn_k,
tangential components ft_plus_k, ft_minus_k >= 0 (ft = ft_plus - ft_minus), face velocity
dpy_k, and the friction model's slack / auxiliary variables; then x_N. Dynamics by explicit
Euler x_{k+1} = x_k + h f(x_k, u_k) as (9b), or by one RK4 step with u_k held over the step.
The input cost is (9a)'s u'Ru, or (u - u_nom)'R(u - u_nom) about nominal inputs u_nom (a
parameter). Variables and constraints are added stage by stage.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Literal

import casadi as ca
import numpy as np
from pydantic import Field

from formulations.friction import CCFriction, Friction, STCFriction, add_friction, friction_label
from formulations.nlp_builder import NlpBuilder
from formulations.pusher_slider.model import SliderParams, dynamics
from formulations.pusher_slider.scene import PushingLimits, PushingProblem, TrackingWeights
from formulations.registry import FORMULATIONS, FormulationKind
from common.schema import Strict
from solvers.problems import NlpProblem


class QsNlpFormulation(Strict):
    """The direct NLP (9) for quasi-static pushing, friction as STC or CC."""

    kind: Literal["qs_nlp"]
    friction: Friction
    integrator: Literal["euler", "rk4"] = Field(
        "euler", description="dynamics over a step: explicit Euler as (9b), or RK4 with the "
                             "input held")
    input_cost: Literal["absolute", "deviation"] = Field(
        "absolute", description="R weighs the inputs themselves as (9a) (the paper), or their "
                                "deviation from the nominal inputs the task gives (the "
                                "reference's own quasi-static push, as the MIQP baseline's "
                                "cost): a plan on the reference at its nominal costs nothing, "
                                "so it does not lag at speed")


INTEGRATORS = ("euler", "rk4")


def discrete_step(x, u, params: SliderParams, h: float, integrator: str):
    """The state after h seconds (s) from x under input u held constant (CasADi symbols)."""
    def f(z):
        return ca.vertcat(*dynamics(z, u, params, ca))
    if integrator == "euler":
        return x + h * f(x)
    if integrator != "rk4":
        raise ValueError(f"unknown integrator {integrator!r}; known: {', '.join(INTEGRATORS)}")
    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    k4 = f(x + h * k3)
    return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def build_pushing_nlp(params: SliderParams, limits: PushingLimits, weights: TrackingWeights,
                      friction: CCFriction | STCFriction, h: float, x_init: np.ndarray,
                      x_ref: np.ndarray, guess: dict[str, np.ndarray] | None = None,
                      integrator: str = "euler", u_ref: np.ndarray | None = None) -> NlpProblem:
    """NLP tracking `x_ref` (shape (4, N+1)) from `x_init` with step h (s) and `integrator`;
    with `u_ref` (3, N) [N, N, m/s] R weighs the inputs' deviation from it.

    `guess` may give 'x' (4, N+1) and 'u' (3, N) as the initial point; by default the slider and
    pusher are static at x_init with zero inputs (the trivial static guess of section 3.4).
    The symbolic problem is built once per structure and reused with new values.
    """
    n = x_ref.shape[1] - 1
    base = _symbolic_nlp(params, limits, weights, friction, h, n, integrator,
                         u_ref is not None)
    x_guess = np.repeat(np.asarray(x_init, float)[:, None], n + 1, axis=1)
    u_guess = np.zeros((3, n))
    if guess is not None:
        x_guess, u_guess = guess["x"], guess["u"]
    values = {"x_init": x_init, "x_ref": x_ref}
    if u_ref is not None:
        values["u_ref"] = u_ref
    return base.with_values(
        values,
        {"x": x_guess, "fn": u_guess[0], "ft_plus": np.maximum(u_guess[1], 0.0),
         "ft_minus": np.maximum(-u_guess[1], 0.0), "dpy": u_guess[2]})


@lru_cache(maxsize=32)
def _symbolic_nlp(params: SliderParams, limits: PushingLimits, weights: TrackingWeights,
                  friction: CCFriction | STCFriction, h: float, n: int,
                  integrator: str, deviation: bool) -> NlpProblem:
    mu = params.mu_pusher
    q, q_n, r = (np.diag(w) for w in (weights.q, weights.q_n, weights.r))
    x_lb = np.array([-np.inf, -np.inf, -np.inf, -limits.py_max])
    x_ub = -x_lb

    b = NlpBuilder()
    x0 = b.param("x_init", np.zeros(4))
    ref = b.param("x_ref", np.zeros((4, n + 1)))
    u_ref = b.param("u_ref", np.zeros((3, n))) if deviation else ca.SX.zeros(3, n)
    x_k = b.var("x", 4, lb=x_lb, ub=x_ub)
    b.equal(x_k - x0, tag="initial_state")
    for k in range(n):
        fn = b.var("fn", 1, lb=0.0, ub=limits.fn_max)
        ft_plus = b.var("ft_plus", 1, lb=0.0, ub=mu * limits.fn_max)
        ft_minus = b.var("ft_minus", 1, lb=0.0, ub=mu * limits.fn_max)
        dpy = b.var("dpy", 1, lb=-limits.dpy_max, ub=limits.dpy_max)
        add_friction(b, fn, ft_plus, ft_minus, dpy, mu, friction)
        u_k = ca.vertcat(fn, ft_plus - ft_minus, dpy)
        e_k = x_k - ref[:, k]
        du_k = u_k - u_ref[:, k]
        b.cost += ca.bilin(q, e_k, e_k) + ca.bilin(r, du_k, du_k)
        x_next = b.var("x", 4, lb=x_lb, ub=x_ub)
        b.gap(x_next - discrete_step(x_k, u_k, params, h, integrator))
        b.end_stage()
        x_k = x_next
    e_n = x_k - ref[:, n]
    b.cost += ca.bilin(q_n, e_n, e_n)
    key = repr((params, limits, weights, friction, h, n, integrator, deviation))
    return b.build(structure_key=key, meta={"n": n, "h": h, "integrator": integrator,
                                            "input_cost": "deviation" if deviation else
                                            "absolute"})


def inputs_of(sol: dict[str, np.ndarray]) -> np.ndarray:
    """Inputs (3, N) = [fn, ft, dpy] from a decoded solution."""
    return np.vstack([sol["fn"], sol["ft_plus"] - sol["ft_minus"], sol["dpy"]])


def build(cfg: QsNlpFormulation, task: PushingProblem, x_init: np.ndarray, x_ref: np.ndarray,
          u_nominal: np.ndarray | None = None, guess: dict | None = None,
          friction: CCFriction | STCFriction | None = None) -> NlpProblem:
    """The NLP of one solve from the task's parameters (the NLP starts from `guess`, or
    static; the nominal inputs (3, N) enter only the deviation cost, which needs them);
    `friction` overrides the formulation's (a homotopy step's width)."""
    u_ref = None
    if cfg.input_cost == "deviation":
        if u_nominal is None:
            raise ValueError("qs_nlp with input_cost: deviation needs the nominal inputs")
        u_ref = u_nominal
    return build_pushing_nlp(task.slider, task.limits, task.weights, friction or cfg.friction,
                             task.horizon.h, x_init, x_ref, guess, cfg.integrator, u_ref)


def plan(problem: NlpProblem, solution: np.ndarray) -> dict[str, np.ndarray]:
    """States 'x' (4, N+1) and inputs 'u' (3, N) of a solution."""
    sol = problem.decode(solution)
    return {"x": sol["x"], "u": inputs_of(sol)}


def check(cfg: QsNlpFormulation, task) -> None:
    """The deviation cost needs a task whose nominal inputs are the reference's own."""
    if cfg.input_cost == "deviation" and getattr(task, "initial_control", None) != "feasible":
        raise ValueError("formulation.input_cost: deviation weighs the inputs' deviation from "
                         "the task's nominal inputs, so it needs a tracking task with "
                         "initial_control: feasible (the reference's own inputs), not "
                         f"{getattr(task, 'initial_control', 'none')!r}")


FORMULATIONS.register(FormulationKind(
    name="qs_nlp", config=QsNlpFormulation, problem_kind="nlp", build=build, plan=plan,
    check=check, reads_nominal=lambda cfg: cfg.input_cost == "deviation",
    label=lambda cfg: f"qs_nlp/{friction_label(cfg.friction)}"
                      + ("/du" if cfg.input_cost == "deviation" else "")))
