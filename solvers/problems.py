"""The problem types that formulations build and solvers solve: a CasADi NLP (`NlpProblem`,
with its receding-horizon shift) and a mixed-integer QP as matrices (`MiqpProblem`). Both
sides import them from here; the solvers know no formulation.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class StageBlock:
    """Copies of one stage of an NLP: the stage's constraints g(z; p) and cost f(z; p) in its own
    variables z, and where each copy sits in the whole problem: copy i takes z = w[w_index[i]]
    and gives the rows g[g_rows[i]]. Lets a solver compile one stage's derivatives and assemble
    the whole problem's from them (solvers.compiled_stages)."""

    z: ca.SX
    p: ca.SX
    g: ca.SX
    f: ca.SX
    w_index: np.ndarray  # (copies, len(z)) int
    g_rows: np.ndarray  # (copies, len(g)) int


@dataclass(frozen=True)
class StageStructure:
    """An NLP as stage blocks plus the rest: the rows in no block and `rest_cost`, the part of
    the cost in no block (f = rest_cost + the blocks' costs)."""

    blocks: tuple[StageBlock, ...]
    rest_cost: ca.SX


@dataclass
class NlpProblem:
    """A CasADi NLP  min f(w; p)  s.t.  lbw <= w <= ubw,  lbg <= g(w; p) <= ubg, from guess w0.

    `p` are parameters with values `p_value` (initial state, reference): problems that differ
    only in them share `structure_key`, so a solver built once is reused. `equality[i]` tells
    whether g_i is an equality (Fatrop needs it); `decode` maps a solution vector to named
    numpy trajectories; `stages`, where the builder knows it, is the problem as copies of one
    stage.
    """

    w: ca.SX
    p: ca.SX
    p_value: np.ndarray
    structure_key: str
    f: ca.SX
    g: ca.SX
    lbw: np.ndarray
    ubw: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    w0: np.ndarray
    equality: list[bool]
    decode: Callable[[np.ndarray], dict[str, np.ndarray]]
    var_index: dict[str, list[tuple[int, int]]]
    param_shapes: dict[str, tuple[int, int]]
    row_groups: dict[str, list[np.ndarray]]
    meta: dict = field(default_factory=dict)
    stages: StageStructure | None = None  # set by builders that repeat a stage template
    lam_x0: np.ndarray | None = None
    lam_g0: np.ndarray | None = None
    # index matrices made once from var_index and row_groups (and carried by `replace`):
    # each variable's positions in w as (size, occurrences); each tag's rows as (rows,
    # stages) where every stage has as many
    var_columns: dict[str, np.ndarray] | None = field(default=None, repr=False)
    row_columns: dict[str, np.ndarray] | None = field(default=None, repr=False)
    # the same as one gather each (variables, rows), so that a shift moves every repeated
    # entry at once (one `advance` per variable or tag cost the real-time step 0.24 ms)
    shift_columns: "KnotShift | None" = field(default=None, repr=False)
    shift_rows: "KnotShift | None" = field(default=None, repr=False)

    def __post_init__(self):
        if self.var_columns is None:
            self.var_columns = variable_columns(self.var_index)
        if self.row_columns is None:
            self.row_columns = {tag: np.stack(groups, axis=-1)
                                for tag, groups in self.row_groups.items()
                                if len({rows.size for rows in groups}) == 1}
        if self.shift_columns is None:
            self.shift_columns = KnotShift.of(c for c in self.var_columns.values()
                                              if c.shape[1] > 1)
        if self.shift_rows is None:
            self.shift_rows = KnotShift.of(c for c in self.row_columns.values()
                                           if c.shape[1] > 1)

    def encode(self, values: dict[str, np.ndarray], base: np.ndarray | None = None) -> np.ndarray:
        """A primal vector from named trajectories (as `decode` returns them); variables not
        named keep their value in `base` (default: the initial guess)."""
        w = (self.w0 if base is None else base).copy()
        for name, arr in values.items():
            cols = self.var_columns[name]
            w[cols] = np.asarray(arr, dtype=float).reshape(cols.shape)
        return w

    def pack_params(self, values: dict[str, np.ndarray]) -> np.ndarray:
        """The parameter vector from named values, in declaration order (column-major)."""
        out = []
        for name, shape in self.param_shapes.items():
            v = np.asarray(values[name], dtype=float).reshape(shape, order="F")
            out.append(v.ravel(order="F"))
        return np.concatenate(out)

    def with_values(self, params: dict[str, np.ndarray],
                    guess: dict[str, np.ndarray] | None = None) -> "NlpProblem":
        """The same NLP (same structure, so a built solver is reused) at other parameter values
        and initial guess."""
        return replace(self, p_value=self.pack_params(params),
                       w0=self.encode(guess) if guess else self.w0)

    def started_from(self, w: np.ndarray, lam_x: np.ndarray | None = None,
                     lam_g: np.ndarray | None = None, stages: float = 0.0) -> "NlpProblem":
        """The same problem started from a point of its own layout (primal and, if given,
        multipliers), moved `stages` stages on first (a receding-horizon warm start: the
        elapsed time over the step h, interpolated between knots)."""
        if stages:
            move = self.shift_columns.move(stages)  # the same for w and lam_x
            w = self.shift_columns.apply(w, move)
            if lam_x is not None:
                lam_x, lam_g = self.shift_columns.apply(lam_x, move), \
                    self.shift_constraints(lam_g, stages)
        return replace(self, w0=np.array(w, float), lam_x0=lam_x, lam_g0=lam_g)

    def shift_variables(self, w: np.ndarray, stages: float = 1.0) -> np.ndarray:
        """A vector in the variables' layout (a primal solution or lam_x) moved `stages` on:
        occurrence j of every repeated variable takes the value at j + stages, interpolated
        linearly between occurrences, the last one held."""
        return self.shift_columns.apply(w, self.shift_columns.move(stages))

    def shift_constraints(self, lam_g: np.ndarray, stages: float = 1.0) -> np.ndarray:
        """Constraint multipliers moved `stages` on: the rows of each tag in stage k take
        those at stage k + stages (interpolated, the last stage held) where those stages have
        as many rows; the rest are kept."""
        lam_g = np.asarray(lam_g, float)
        out = self.shift_rows.apply(lam_g, self.shift_rows.move(stages))
        for tag, groups in self.row_groups.items():
            if tag in self.row_columns:
                continue
            for k, rows in enumerate(groups):
                lo, hi, weight = _bracket(k + stages, len(groups) - 1)
                if groups[lo].size == rows.size and (weight == 0 or groups[hi].size == rows.size):
                    out[rows] = _blend(lam_g[groups[lo]], lam_g[groups[hi]], weight)
        return out


def variable_columns(var_index: dict[str, list[tuple[int, int]]]) -> dict[str, np.ndarray]:
    """Each variable's positions in w, (size, occurrences), from its spans (start, size)."""
    return {name: np.array([np.arange(i, i + n) for i, n in spans]).T
            for name, spans in var_index.items()}


@dataclass(frozen=True)
class KnotShift:
    """Moves the repeated entries of a vector (a variable's occurrences, a tag's stages) knots
    on, all in one gather: entry e sits at `dest[e]`, is occurrence `occurrence[e]` of a
    sequence whose last occurrence is `last[e]`, and that sequence's occurrence k sits at
    `dest[start[e] + k]` (the entries are stored sequence by sequence). The arithmetic is
    `advance`'s, entry by entry, so the values are the same."""

    dest: np.ndarray
    occurrence: np.ndarray  # float, so that occurrence + stages is advance's knot position
    last: np.ndarray
    start: np.ndarray

    @classmethod
    def of(cls, matrices) -> "KnotShift":
        """From index matrices (size, occurrences): row r of one holds where one entry's
        occurrences sit."""
        rows = [row for m in matrices for row in np.asarray(m, int)]
        sizes = np.array([row.size for row in rows], int)
        return cls(dest=np.concatenate(rows + [np.zeros(0, int)]),
                   occurrence=np.concatenate([np.arange(n, dtype=float) for n in sizes]
                                             + [np.zeros(0)]),
                   last=np.repeat(sizes - 1, sizes),
                   start=np.repeat(np.cumsum(sizes) - sizes, sizes))

    def move(self, stages: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Where each entry takes its value from `stages` knots on: the lower and upper
        source positions and the upper one's weight (0 past the end: the last one held)."""
        pos = self.occurrence + stages
        lo = np.floor(pos).astype(int)
        past = lo >= self.last
        weight = np.where(past, 0.0, pos - lo)
        lo = np.where(past, self.last, lo)
        hi = np.where(past, self.last, lo + 1)
        return self.dest[self.start + lo], self.dest[self.start + hi], weight

    def apply(self, v: np.ndarray, move: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """A copy of v with its repeated entries moved as `move` says."""
        v = np.asarray(v, float)
        lo, hi, weight = move
        out = v.copy()
        with np.errstate(invalid="ignore", over="ignore"):  # held entries may be infinite
            blended = (1 - weight) * v[lo] + weight * v[hi]
        out[self.dest] = np.where(weight == 0, v[lo], blended)
        return out


def _bracket(pos: float, last: int) -> tuple[int, int, float]:
    """The entries around position `pos` of a sequence ending at `last`, and the weight of the
    upper one; past the end, the last entry alone."""
    lo = int(np.floor(pos))
    if lo >= last:
        return last, last, 0.0
    return lo, lo + 1, pos - lo


def _blend(a: np.ndarray, b: np.ndarray, weight: float) -> np.ndarray:
    """(1 - weight) a + weight b, exactly a at weight 0 (b may hold infinities)."""
    return np.array(a, float) if weight == 0 else (1 - weight) * np.asarray(a) + weight * b


def advance(seq: np.ndarray, stages: float) -> np.ndarray:
    """A trajectory's knots (along the last axis) taken `stages` knots later, interpolated
    linearly between knots, the last knot held: `_bracket` and `_blend` for every knot at
    once (the same arithmetic, so the same values; a loop over knots cost the real-time
    controller 4 ms a step)."""
    seq = np.asarray(seq, float)
    last = seq.shape[-1] - 1
    pos = np.arange(last + 1) + stages
    lo = np.floor(pos).astype(int)
    past = lo >= last
    hi = np.where(past, last, lo + 1)
    lo = np.where(past, last, lo)
    weight = np.where(past, 0.0, pos - lo)
    with np.errstate(invalid="ignore", over="ignore"):  # the held columns may hold infinities
        blended = (1 - weight) * seq[..., lo] + weight * seq[..., hi]
    return np.where(weight == 0, seq[..., lo], blended)


@dataclass
class MiqpProblem:
    """min 0.5 v'Hv + f'v + c  s.t.  lo <= A v <= hi,  lb <= v <= ub,  v[binary] in {0, 1}.

    Binary variables come last and carry no quadratic cost; `decode` maps a solution v to
    named trajectories ('x' (4, N+1), 'u' (3, N), 'modes' per section).
    """

    h: np.ndarray
    f: np.ndarray
    c: float
    a: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    binary: np.ndarray
    decode: Callable[[np.ndarray], dict[str, np.ndarray]]
    meta: dict

    def objective(self, v: np.ndarray) -> float:
        return float(0.5 * v @ self.h @ v + self.f @ v + self.c)

    def violation(self, v: np.ndarray) -> float:
        """Largest violation of the rows, the bounds and integrality at v."""
        av = self.a @ v
        parts = [self.lo - av, av - self.hi, self.lb - v, v - self.ub,
                 np.abs(v[self.binary] - np.round(v[self.binary]))]
        return float(max(0.0, *(np.max(p, initial=0.0) for p in parts)))

    def to_cvxpy(self):
        """(cvxpy problem, function returning v from its solved variables)."""
        import cvxpy as cp
        nc = int(np.sum(~self.binary))
        if np.any(self.h[nc:]) or np.any(self.h[:, nc:]):
            raise ValueError("binary variables must come last and have no quadratic cost")
        vc = cp.Variable(nc, name="continuous")
        vb = cp.Variable(self.binary.size - nc, boolean=True, name="binary")
        v = cp.hstack([vc, vb])
        hcc = 0.5 * (self.h[:nc, :nc] + self.h[:nc, :nc].T)
        cost = 0.5 * cp.quad_form(vc, cp.psd_wrap(hcc)) + self.f @ v + self.c
        eq = self.lo == self.hi
        up, down = ~eq & np.isfinite(self.hi), ~eq & np.isfinite(self.lo)
        cons = [self.a[eq] @ v == self.hi[eq], self.a[up] @ v <= self.hi[up],
                self.a[down] @ v >= self.lo[down]]
        for bound, sign in ((self.lb, 1), (self.ub, -1)):
            fin = np.isfinite(bound[:nc])
            cons.append(sign * vc[np.flatnonzero(fin)] >= sign * bound[:nc][fin])
        problem = cp.Problem(cp.Minimize(cost), cons)
        return problem, lambda: np.concatenate([vc.value, vb.value])
