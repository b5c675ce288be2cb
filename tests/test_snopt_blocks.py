"""The constraint's row blocks for SNOPT: they partition the rows and the nonzeros, bind only
the columns their rows use, make one block in CasADi's order when wide enough, and refuse a
point the cost was not evaluated at."""

import numpy as np
import pytest

from solvers.snopt_blocks import row_blocks


def _banded(n_rows: int, n_cols: int, width: int, seed: int = 0):
    """A random pattern in CasADi's column-major order, each row within `width` columns."""
    rng = np.random.default_rng(seed)
    dense = np.zeros((n_rows, n_cols), bool)
    for r in range(n_rows):
        start = min(r * n_cols // n_rows, n_cols - width)
        dense[r, start + rng.choice(width, size=rng.integers(1, width), replace=False)] = True
    cols, rows = np.nonzero(dense.T)
    return rows, cols, dense


def test_row_blocks_partition_the_rows_and_the_nonzeros():
    rows, cols, dense = _banded(300, 200, 20)
    blocks = row_blocks(rows, cols, 300, min_columns=40)
    assert len(blocks) > 1
    assert [b.rows.start for b in blocks] == [0] + [b.rows.stop for b in blocks[:-1]]
    assert blocks[-1].rows.stop == 300
    assert sorted(np.concatenate([b.nz for b in blocks]).tolist()) == list(range(rows.size))
    for b in blocks:
        assert b.cols.size <= 40 and np.all(np.diff(b.cols) > 0)
        rebuilt = np.zeros((b.rows.stop - b.rows.start, 200), bool)
        rebuilt[b.local[0], b.cols[b.local[1]]] = True
        np.testing.assert_array_equal(rebuilt, dense[b.rows])
        assert b.sparsity() == list(zip(b.local[0].tolist(), b.local[1].tolist()))


def test_a_row_wider_than_the_cap_gets_a_block_as_wide():
    rows, cols, _ = _banded(50, 100, 90)
    widest = max(np.unique(cols[rows == r]).size for r in range(50))
    assert all(b.cols.size <= widest for b in row_blocks(rows, cols, 50, min_columns=8))


def test_a_cap_as_wide_as_the_jacobian_makes_one_block_in_casadis_order():
    """constraint_block_columns: 0 (SNOPT's default) passes the Jacobian's width: the one
    binding's entries then reach SNOPT in CasADi's order, whose iterates the shipped SNOPT
    rows hold (another order changes SNOPT's path)."""
    rows, cols, _ = _banded(300, 200, 20)
    (block,) = row_blocks(rows, cols, 300, min_columns=200)
    assert block.rows == slice(0, 300)
    np.testing.assert_array_equal(block.nz, np.arange(rows.size))
    np.testing.assert_array_equal(block.cols[block.local[1]], cols)
    np.testing.assert_array_equal(block.local[0], rows)


def test_no_rows_no_blocks():
    assert row_blocks(np.zeros(0, int), np.zeros(0, int), 0, min_columns=8) == []


def test_a_block_refuses_a_point_the_cost_was_not_evaluated_at():
    from pydrake.autodiffutils import InitializeAutoDiff
    rows, cols, dense = _banded(30, 20, 5)
    block = row_blocks(rows, cols, 30, min_columns=8)[0]
    x = np.arange(20.0)
    at = {"x": x, "g": np.arange(30.0), "nz": np.arange(rows.size, dtype=float)}
    constraint = block.evaluator(at)
    out = constraint(InitializeAutoDiff(x[block.cols]).ravel())
    assert [o.value() for o in out] == at["g"][block.rows].tolist()
    jac = np.array([o.derivatives() for o in out])
    expected = np.zeros((30, 20))
    expected[rows, cols] = at["nz"]
    np.testing.assert_array_equal(jac, expected[block.rows][:, block.cols])
    with pytest.raises(RuntimeError, match="before the cost"):
        constraint(InitializeAutoDiff(x[block.cols] + 1.0).ravel())
