"""A small builder for CasADi NLPs: variables with bounds and guesses, constraints, cost.

Variables are kept in the order they are added. Constraints are ordered per stage as Fatrop's
structure detection needs: a stage's gap-closing (dynamics) constraints first, then its path
constraints. Path constraints wait until `end_stage()`; `gap()` goes in at once. Every
constraint row carries a tag and its stage, so multipliers can be shifted by one stage for a
receding-horizon warm start. A stage written once as its own NLP (a template) can be repeated;
the copies are recorded, so a solver can build the problem's derivatives from one stage's.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from solvers.problems import NlpProblem, StageBlock, StageStructure, variable_columns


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
        self._offset: dict[int, int] = {}  # id of a variable's SX -> its first index in w
        # per template copy: (template, its variables' indices in w, its rows, its cost)
        self._copies: list[tuple[NlpProblem, np.ndarray, list[int], ca.SX]] = []

    def var(self, name: str, size: int, lb=-np.inf, ub=np.inf, init=0.0) -> ca.SX:
        """A new vector variable; repeated names are stacked as columns by `decode`."""
        v = ca.SX.sym(name, size)
        self._w.append(v)
        self._lbw += list(np.broadcast_to(lb, size).astype(float))
        self._ubw += list(np.broadcast_to(ub, size).astype(float))
        self._w0 += list(np.broadcast_to(init, size).astype(float))
        self._index.setdefault(name, []).append((self._count, size))
        self._offset[id(v)] = self._count
        self._count += size
        return v

    def repeat(self, template: NlpProblem, bound: dict[str, list[ca.SX]]) -> dict[str, list]:
        """A copy of the one-stage NLP `template` (built by an NlpBuilder declaring the same
        parameters in the same order) in the current stage. The first occurrences of the
        template's variables named in `bound` are the given variables of this builder (the
        previous stage's end state, say); its other variables are declared here with its bounds
        and guesses, in its order. Its gap-closing rows (`gap()` in the template) are this
        stage's gaps at once, its other rows join this stage's path constraints with their
        tags, its cost the cost. Returns every occurrence of every template variable by name."""
        if template.param_shapes != self._param_shapes:
            raise ValueError(f"the template's parameters {template.param_shapes} are not this "
                             f"problem's {self._param_shapes}")
        spans = sorted((i, n, name, j) for name, occ in template.var_index.items()
                       for j, (i, n) in enumerate(occ))
        out: dict[str, list] = {}
        z, index = [], []
        for i, n, name, j in spans:
            given = bound.get(name, [])
            if j < len(given):
                v = given[j]
                if id(v) not in self._offset or v.shape[0] != n:
                    raise ValueError(f"bound variable {name!r} #{j} must be a variable of this "
                                     f"builder of size {n}")
            else:
                v = self.var(name, n, lb=template.lbw[i:i + n], ub=template.ubw[i:i + n],
                             init=template.w0[i:i + n])
            out.setdefault(name, []).append(v)
            z.append(v)
            index.extend(range(self._offset[id(v)], self._offset[id(v)] + n))
        stage = ca.Function("stage", [template.w, template.p], [template.g, template.f])
        g, f = stage(ca.vertcat(*z), ca.vertcat(*self._p))
        copy = (template, np.array(index), [], f)
        self._copies.append(copy)
        tags = _row_tags(template)
        start = 0
        for end in [k for k in range(1, len(tags)) if tags[k] != tags[k - 1]] + [len(tags)]:
            if tags[start] == "gap":  # the template's own gap-closing rows, in at once
                copy[2].extend(self._append(g[start:end], 0.0, 0.0, "gap"))
            else:
                self._pending.append((g[start:end], template.lbg[start:end],
                                      template.ubg[start:end], tags[start], copy[2]))
            start = end
        return out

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
        self._pending.append((expr, lb, ub, tag, None))

    def gap(self, expr) -> None:
        """Gap-closing constraint expr == 0 of the current stage (x_{k+1} - F(x_k, u_k))."""
        self._append(expr, 0.0, 0.0, "gap")

    def end_stage(self) -> None:
        """Emit the current stage's path constraints after its gap-closing constraints."""
        for expr, lb, ub, tag, copy_rows in self._pending:
            rows = self._append(expr, lb, ub, tag)
            if copy_rows is not None:
                copy_rows.extend(rows)
        self._pending = []
        self._stage += 1

    def _append(self, expr, lb, ub, tag: str) -> range:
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
        return range(start, start + n)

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
        columns = variable_columns(index)

        def decode(wsol: np.ndarray) -> dict[str, np.ndarray]:
            """Each variable's values, (size, occurrences), or (occurrences,) for size 1."""
            wsol = np.asarray(wsol).ravel()
            return {name: wsol[cols[0]] if cols.shape[0] == 1 else wsol[cols]
                    for name, cols in columns.items()}

        return NlpProblem(
            w=ca.vertcat(*self._w), p=ca.vertcat(*self._p), p_value=np.array(self._p_value),
            structure_key=structure_key, f=self.cost + sum(c[3] for c in self._copies),
            g=ca.vertcat(*self._g),
            lbw=np.array(self._lbw), ubw=np.array(self._ubw),
            lbg=np.array(self._lbg), ubg=np.array(self._ubg), w0=np.array(self._w0),
            equality=list(self._eq), decode=decode, var_index=index, var_columns=columns,
            param_shapes=dict(self._param_shapes),
            row_groups={tag: [np.array(rows[k]) for k in sorted(rows)]
                        for tag, rows in self._rows.items()},
            meta=meta or {}, stages=self._stage_structure())

    def _stage_structure(self) -> StageStructure | None:
        if not self._copies:
            return None
        blocks = []
        for template in {id(c[0]): c[0] for c in self._copies}.values():
            copies = [c for c in self._copies if c[0] is template]
            blocks.append(StageBlock(z=template.w, p=template.p, g=template.g, f=template.f,
                                     w_index=np.stack([c[1] for c in copies]),
                                     g_rows=np.array([c[2] for c in copies], dtype=int)))
        return StageStructure(blocks=tuple(blocks), rest_cost=self.cost)


def _row_tags(problem: NlpProblem) -> list[str]:
    """The tag of each of a problem's constraint rows."""
    tags = [""] * problem.g.shape[0]
    for tag, stages in problem.row_groups.items():
        for rows in stages:
            for r in rows:
                tags[r] = tag
    return tags
