"""A row-stochastic correspondence kept sparse: the entries of each row that carry weight.

CSR layout: row n's entries are ``indices[indptr[n]:indptr[n + 1]]`` (column numbers, ascending)
with ``weights`` at the same positions. Kept: the entries that are at least ``min_weight`` of
their row, and each column's largest entry (a training node no test node is near still has its
best match). Rows are renormalised over their kept entries, so each sums to 1 to rounding;
``dropped`` is the largest weight a row lost before that.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray


class RowSparse(NamedTuple):
    """An (N, M) matrix with rows summing to 1: the entries >= ``min_weight`` of their row, and
    each column's largest entry (so argmax over rows or over columns is that of the full one)."""

    shape: tuple[int, int]
    indptr: IntArray  # (N + 1,) start of each row in indices / weights
    indices: IntArray  # (nnz,) column of each entry, ascending within a row
    weights: FloatArray  # (nnz,) in (0, 1]
    min_weight: float  # entries below this share of their row were dropped
    dropped: float  # largest share of a row that was dropped (before renormalising)

    @property
    def rows(self) -> IntArray:
        """(nnz,) row of each entry."""
        counts = np.diff(self.indptr)
        out: IntArray = np.repeat(np.arange(self.shape[0], dtype=np.int64), counts)
        return out

    def dense(self) -> FloatArray:
        """The (N, M) array, zeros where nothing is stored."""
        out = np.zeros(self.shape)
        out[self.rows, self.indices] = self.weights
        return out

    def reversed_rows(self) -> "RowSparse":
        """The same matrix with its rows in the opposite order (row n becomes row N - 1 - n)."""
        order = np.argsort(self.shape[0] - 1 - self.rows, kind="stable")
        indptr = np.zeros_like(self.indptr)
        np.cumsum(np.diff(self.indptr)[::-1], out=indptr[1:])
        return self._replace(
            indptr=indptr, indices=self.indices[order], weights=self.weights[order]
        )

    def times(self, values: FloatArray) -> FloatArray:
        """``C @ values`` for values (M,) or (M, K), without the dense matrix."""
        products = self.weights.reshape((-1,) + (1,) * (values.ndim - 1)) * values[self.indices]
        out: FloatArray = np.add.reduceat(products, self.indptr[:-1], axis=0)
        empty = self.indptr[:-1] == self.indptr[1:]
        out[empty] = 0.0  # reduceat repeats the next entry for an empty row
        return out


def assemble(
    shape: tuple[int, int],
    rows: IntArray,
    cols: IntArray,
    values: FloatArray,
    min_weight: float,
) -> RowSparse:
    """RowSparse from unsorted (row, column, value) triples, each row renormalised to sum 1.

    values : (nnz,) shares of their rows (each row's full sum is 1 before dropping); a triple
    given twice counts once.
    """
    order = np.lexsort((cols, rows))
    rows, cols, values = rows[order], cols[order], values[order]
    if rows.size:
        first = np.r_[True, (rows[1:] != rows[:-1]) | (cols[1:] != cols[:-1])]
        rows, cols, values = rows[first], cols[first], values[first]
    counts = np.bincount(rows, minlength=shape[0])
    indptr = np.zeros(shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    kept = np.bincount(rows, weights=values, minlength=shape[0])
    dropped = float(np.max(1.0 - kept)) if shape[0] else 0.0
    safe = np.where(kept > 0.0, kept, 1.0)
    weights = values / safe[rows]
    return RowSparse(
        shape=shape,
        indptr=indptr,
        indices=cols.astype(np.int64, copy=False),
        weights=weights,
        min_weight=min_weight,
        dropped=max(0.0, dropped),
    )
