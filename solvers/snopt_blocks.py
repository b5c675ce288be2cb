"""The NLP's constraint cut into row blocks for Drake's SNOPT, each bound to only the columns
its rows use.

Drake hands a Python constraint AutoDiffXd arguments with one derivative per bound variable
and reads back one derivative vector per row, so one binding over all n variables moves
rows x n numbers through pybind at every call (57% of SNOPT's time on the activation task).
A block of contiguous rows bound to its own columns moves rows x (its columns). The values
and the Jacobian's nonzeros are computed once a point, by the cost's evaluation, which Drake
makes first at every point SNOPT asks for; each block checks that it is asked at that point.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RowBlock:
    """Rows `rows` (a slice of g) and the columns `cols` (ascending) they use; the block's
    nonzeros are the Jacobian's `nz` (indices into its nonzeros, CasADi's order) at local
    (row, column) `local`."""

    rows: slice
    cols: np.ndarray
    nz: np.ndarray
    local: tuple[np.ndarray, np.ndarray]

    def sparsity(self) -> list[tuple[int, int]]:
        return list(zip(*(a.tolist() for a in self.local)))

    def evaluator(self, at: dict):
        """The block's constraint for Drake: its rows of g and their Jacobian, read from `at`
        ('x', 'g', 'nz': the point, g there and its Jacobian's nonzeros)."""
        from pydrake.autodiffutils import InitializeAutoDiff
        shape = (self.rows.stop - self.rows.start, self.cols.size)
        seeded: list[bool] = []

        def constraint(z):
            x = np.fromiter((zi.value() for zi in z), float, len(z))
            if "x" not in at or not np.array_equal(x, at["x"][self.cols]):
                raise RuntimeError("a constraint block was evaluated before the cost at its "
                                   "point; the blocks need Drake to evaluate the cost first")
            jac = np.zeros(shape)
            jac[self.local] = at["nz"][self.nz]
            return InitializeAutoDiff(at["g"][self.rows], chain(jac, z, seeded)).ravel()
        return constraint


def _unit(d: np.ndarray, i: int, n: int) -> bool:
    """Whether d is the i-th unit vector of length n."""
    return d.size == n and d[i] == 1.0 and np.count_nonzero(d) == 1


def chain(jac: np.ndarray, z, seeded: list[bool]) -> np.ndarray:
    """jac (rows, len(z)) times dz/dw. Drake's SNOPT wrapper seeds a binding's variables
    with the identity: checked in full at the first call (`seeded` then holds True), then
    at three entries (extracting the whole seed at every call was 10% of SNOPT's time), and
    the product skipped."""
    from pydrake.autodiffutils import ExtractGradient
    n = len(z)
    if seeded and all(_unit(z[i].derivatives(), i, n) for i in (0, n // 2, n - 1)):
        return jac
    dz = ExtractGradient(z)
    if dz.shape == (n, n) and np.array_equal(dz, np.eye(n)):
        seeded.append(True)
        return jac
    return jac @ dz


def row_blocks(rows: np.ndarray, cols: np.ndarray, n_rows: int,
               min_columns: int) -> list[RowBlock]:
    """Contiguous row blocks of a Jacobian with nonzeros at (rows, cols): each grows while its
    rows use at most max(min_columns, the widest row's columns) columns. With min_columns at
    least the Jacobian's width there is one block, its nonzeros in CasADi's order."""
    by_row = [set() for _ in range(n_rows)]
    for r, c in zip(rows.tolist(), cols.tolist()):
        by_row[r].add(c)
    cap = max([min_columns, *map(len, by_row)])
    starts, used = [0], set()
    for r, row_cols in enumerate(by_row):
        if len(used | row_cols) > cap:
            starts.append(r)
            used = set()
        used |= row_cols
    blocks = []
    for start, stop in zip(starts, starts[1:] + [n_rows]) if n_rows else ():
        nz = np.flatnonzero((rows >= start) & (rows < stop))
        block_cols = np.unique(cols[nz])
        blocks.append(RowBlock(slice(start, stop), block_cols, nz,
                               (rows[nz] - start, np.searchsorted(block_cols, cols[nz]))))
    return blocks
