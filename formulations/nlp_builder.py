"""A small builder for CasADi NLPs: variables with bounds and guesses, constraints, cost.

Variables are kept in the order they are added. Constraints are ordered per stage as Fatrop's
structure detection needs: a stage's gap-closing (dynamics) constraints first, then its path
constraints. Path constraints wait until `end_stage()`; `gap()` goes in at once. Every
constraint row carries a tag and its stage, so multipliers can be shifted by one stage for a
receding-horizon warm start.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from solvers.problems import NlpProblem


class NlpBuilder:
    """Collects variables, constraints and cost terms, then emits an NlpProblem."""

    def __init__(self) -> None:
        self._w: list[ca.SX] = []
        self._lbw: list[float] = []
        self._ubw: list[float] = []
        self._w0: list[float] = []
        self._g: list[ca.SX] = []
        self._lbg: list[float] = []
        self._ubg: list[float] = []
        self._eq: list[bool] = []
        self._rows: dict[str, dict[int, list[int]]] = {}
        self._stage = 0
        self._pending: list[tuple] = []
        self.cost: ca.SX = ca.SX(0)
        self._p: list[ca.SX] = []
        self._p_value: list[float] = []
        self._index: dict[str, list[tuple[int, int]]] = {}
        self._param_shapes: dict[str, tuple[int, int]] = {}
        self._count = 0

    def var(self, name: str, size: int, lb=-np.inf, ub=np.inf, init=0.0) -> ca.SX:
        """A new vector variable; repeated names are stacked as columns by `decode`."""
        v = ca.SX.sym(name, size)
        self._w.append(v)
        self._lbw += list(np.broadcast_to(lb, size).astype(float))
        self._ubw += list(np.broadcast_to(ub, size).astype(float))
        self._w0 += list(np.broadcast_to(init, size).astype(float))
        self._index.setdefault(name, []).append((self._count, size))
        self._count += size
        return v

    def param(self, name: str, value: np.ndarray) -> ca.SX:
        """A parameter with its value for this instance; shape follows `value` (column-major)."""
        value = np.atleast_1d(np.asarray(value, dtype=float))
        shape = value.shape if value.ndim == 2 else (value.size, 1)
        sym = ca.SX.sym(name, *shape)
        self._param_shapes[name] = shape
        self._p.append(ca.vec(sym))
        self._p_value += list(value.ravel(order="F"))
        return sym

    def constrain(self, expr, lb, ub, tag: str = "path") -> None:
        """Path constraint lb <= expr <= ub of the current stage; lb == ub marks an equality.
        Rows with the same tag in consecutive stages correspond (for shifting multipliers)."""
        self._pending.append((expr, lb, ub, tag))

    def gap(self, expr) -> None:
        """Gap-closing constraint expr == 0 of the current stage (x_{k+1} - F(x_k, u_k))."""
        self._append(expr, 0.0, 0.0, "gap")

    def end_stage(self) -> None:
        """Emit the current stage's path constraints after its gap-closing constraints."""
        for args in self._pending:
            self._append(*args)
        self._pending = []
        self._stage += 1

    def _append(self, expr, lb, ub, tag: str) -> None:
        expr = ca.vertcat(expr)
        n = expr.shape[0]
        lb = np.broadcast_to(lb, n).astype(float)
        ub = np.broadcast_to(ub, n).astype(float)
        start = len(self._lbg)
        self._rows.setdefault(tag, {}).setdefault(self._stage, []).extend(range(start, start + n))
        self._g.append(expr)
        self._lbg += list(lb)
        self._ubg += list(ub)
        self._eq += [bool(a == b) for a, b in zip(lb, ub)]

    def equal(self, expr, value=0.0, tag: str = "path") -> None:
        self.constrain(expr, value, value, tag)

    def at_most(self, expr, value=0.0) -> None:
        self.constrain(expr, -np.inf, value)

    def at_least(self, expr, value=0.0) -> None:
        self.constrain(expr, value, np.inf)

    def build(self, structure_key: str, meta: dict | None = None) -> NlpProblem:
        """The NLP; `structure_key` must identify everything but the parameter values."""
        self.end_stage()
        index = dict(self._index)

        def decode(wsol: np.ndarray) -> dict[str, np.ndarray]:
            wsol = np.asarray(wsol).ravel()
            out = {}
            for name, spans in index.items():
                cols = np.stack([wsol[i:i + n] for i, n in spans], axis=-1)  # (size, count)
                out[name] = cols[0] if cols.shape[0] == 1 else cols
            return out

        return NlpProblem(
            w=ca.vertcat(*self._w), p=ca.vertcat(*self._p), p_value=np.array(self._p_value),
            structure_key=structure_key, f=self.cost, g=ca.vertcat(*self._g),
            lbw=np.array(self._lbw), ubw=np.array(self._ubw),
            lbg=np.array(self._lbg), ubg=np.array(self._ubg), w0=np.array(self._w0),
            equality=list(self._eq), decode=decode, var_index=index,
            param_shapes=dict(self._param_shapes),
            row_groups={tag: [np.array(rows[k]) for k in sorted(rows)]
                        for tag, rows in self._rows.items()},
            meta=meta or {})
