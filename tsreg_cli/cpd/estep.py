"""The E-step of CPD: posterior of the mixture centroids, summarised for the M-step.

Exponents come from one product of augmented coordinates,
``-|x - z|^2 / 2 sigma2 = [x, 1, |x|^2] . [z / sigma2, -|z|^2 / 2 sigma2, -1 / 2 sigma2]``,
so no (M, N, D) tensor is formed. The targets are sorted once along their principal axis and
processed in blocks of rows small enough to stay in cache; per block, one pass each computes
the exponents, clamps them (only when the sets' bounding boxes allow an exponent below -540),
exponentiates, sums the rows (a matrix-vector product) and accumulates ``[P X, P 1]``. Blocks
are shared among threads (numpy releases the GIL in all of these).

Accuracy, relative, of every statistic and posterior entry: about ``1e-13`` beyond the
rounding of the product form (``eps (|x|^2 + |z|^2) / sigma2`` per exponent, from the target's
mean, see frame.py). Two approximations stay within it:

- clamping at MIN_EXPONENT (-600): below about -708 ``exp`` returns subnormals or zero, 40x
  slower in numpy's exp and slow again in every later product. It changes a row's normaliser
  by at most ``M exp(-600)``.
- skipping pairs (windows): once sigma is small, a block of sorted targets meets only the
  centroids whose projection on the axis lies within ``r = sqrt(2 sigma2 SKIP_EXPONENT)`` of the
  block's; every pair left out has ``|x - z| > r``, so an exponent below -SKIP_EXPONENT (-100),
  and a row loses at most ``M exp(-100)`` of its normaliser. Windows are used when they cut the
  pairs to WINDOW_SHARE or less.

A row whose normaliser is so small that these bounds exceed 1e-13 of it (a target tens of
sigma from every centroid, with no outlier term to dominate it) is recomputed exactly against
every centroid, shifted by its largest exponent: its posterior is the exact softmax, never the
clamp's uniform row.
"""

import itertools
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray
from tsreg_cli.cpd.kernel import MIN_EXPONENT
from tsreg_cli.cpd.sparse import RowSparse, assemble

if TYPE_CHECKING:
    from concurrent.futures import Executor

BLOCK_ELEMENTS = 1 << 17  # exponents per block: 1 MiB, in the L2 cache of one core
CHUNK_ROWS = 16  # targets per window when windows are planned
SKIP_EXPONENT = 100.0
CLAMP_FREE = 0.9 * -MIN_EXPONENT  # a block whose exponents all exceed -540 is not clamped
RELIABLE = 1e-13
WINDOW_SHARE = 0.6
MERGE_SLACK = 1.25
PARALLEL_MIN_PAIRS = 1 << 18  # smaller E-steps run on the calling thread


class EStats(NamedTuple):
    P1: FloatArray  # (M,) P @ 1
    Pt1: FloatArray  # (N,) P^T @ 1
    PX: FloatArray  # (M, D) P @ X
    Np: float  # sum of P
    nll: float  # reference objective: -sum_n log(den_n) + N D / 2 log(sigma2)
    posterior: FloatArray | None  # (M, N), only when asked for
    correspondence: RowSparse | None  # (N, M) p(m | x_n) renormalised over m, when asked for
    pairs: int  # exponents evaluated


class Capture(NamedTuple):
    """What an E-step keeps besides the statistics."""

    posterior: bool = False
    min_weight: float = 0.0  # > 0: the sparse correspondence, entries >= this share of a row
    max_per_row: int = 0  # at most this many entries per row (the largest), column bests aside


NO_CAPTURE = Capture()


def outlier_constant(sigma2: float, w: float, M: int, N: int, D: int) -> float:
    """The uniform component's share of each column's normaliser, in exp units."""
    if w == 0.0:
        return 0.0
    return float((2.0 * np.pi * sigma2) ** (D / 2.0) * w / (1.0 - w) * M / N)


class Target(NamedTuple):
    """A target set prepared once for all E-steps: sorted along its principal axis."""

    X: FloatArray  # (N, D), given order
    xx: FloatArray  # (N,) |x_n|^2, given order
    order: IntArray  # (N,) given index of each sorted target
    aug: FloatArray  # (N, D + 2) [x, 1, |x|^2], sorted
    axis: FloatArray  # (D,) unit principal direction
    u: FloatArray  # (N,) sorted projections on the axis
    lo: FloatArray  # (D,) per-coordinate minimum (bounding box, for the clamp test)
    hi: FloatArray  # (D,) per-coordinate maximum


def prepare_target(X: FloatArray) -> Target:
    """X (N, D) with its squared norms, principal axis and sorted augmented coordinates."""
    N, D = X.shape
    xx = np.einsum("nd,nd->n", X, X)
    centred = X - X.mean(axis=0)
    _, vectors = np.linalg.eigh(centred.T @ centred)
    axis = np.ascontiguousarray(vectors[:, -1])
    projection = X @ axis
    order = np.argsort(projection, kind="stable").astype(np.int64)
    aug = np.empty((N, D + 2))
    aug[:, :D] = X[order]
    aug[:, D] = 1.0
    aug[:, D + 1] = xx[order]
    return Target(X, xx, order, aug, axis, projection[order], X.min(axis=0), X.max(axis=0))


Block = tuple[int, int, int, int]
Picked = tuple[IntArray, IntArray, FloatArray]  # (targets, centroids, shares)


class _Plan(NamedTuple):
    blocks: list[Block]  # (first row, end row, first centroid, end)
    zorder: IntArray | None  # given index of each sorted centroid; None: not sorted
    error_exponent: float  # every pair left out or clamped has an exponent below -this


def _full_plan(N: int, M: int) -> _Plan:
    rows = max(1, BLOCK_ELEMENTS // max(M, 1))
    blocks = [(a, min(a + rows, N), 0, M) for a in range(0, N, rows)]
    return _Plan(blocks, None, -MIN_EXPONENT)


def _merge_chunks(starts: IntArray, ends: IntArray, lo: IntArray, hi: IntArray) -> list[Block]:
    """Consecutive chunks joined while a block holds at most BLOCK_ELEMENTS exponents and
    MERGE_SLACK times the pairs of its chunks (their windows' union adds pairs)."""
    own = np.concatenate([[0], np.cumsum((ends - starts) * (hi - lo))])
    blocks = []
    k, n = 0, len(starts)
    while k < n:
        j = k + 1
        while j < n:
            merged = (ends[j] - starts[k]) * (hi[j] - lo[k])
            if merged > BLOCK_ELEMENTS or merged > MERGE_SLACK * (own[j + 1] - own[k]):
                break
            j += 1
        blocks.append((int(starts[k]), int(ends[j - 1]), int(lo[k]), int(hi[j - 1])))
        k = j
    return blocks


def plan_blocks(target: Target, Z: FloatArray, sigma2: float) -> tuple[_Plan, FloatArray]:
    """The blocks of one E-step and the centroids (M, D) in the order the blocks use."""
    N, M = target.aug.shape[0], Z.shape[0]
    if N * M <= BLOCK_ELEMENTS:
        # One block holds every pair: planning windows costs more than the exponents it skips
        # (tracking a 50-node rope through ~1,500 points: the E-step took 3.3x as long).
        return _full_plan(N, M), Z
    radius = math.sqrt(2.0 * sigma2 * SKIP_EXPONENT)
    if radius >= target.u[-1] - target.u[0] or N < 2 * CHUNK_ROWS:
        return _full_plan(N, M), Z
    v = Z @ target.axis
    zorder = np.argsort(v, kind="stable").astype(np.int64)
    v = v[zorder]
    starts = np.arange(0, N, CHUNK_ROWS, dtype=np.int64)
    ends = np.minimum(starts + CHUNK_ROWS, N)
    lo = np.searchsorted(v, target.u[starts] - radius, side="left").astype(np.int64)
    hi = np.searchsorted(v, target.u[ends - 1] + radius, side="right").astype(np.int64)
    hi = np.maximum(hi, lo)
    pairs = int(np.sum((ends - starts) * (hi - lo)))
    if pairs > WINDOW_SHARE * N * M:
        return _full_plan(N, M), Z
    plan = _Plan(_merge_chunks(starts, ends, lo, hi), zorder, SKIP_EXPONENT)
    return plan, Z[zorder]


class _Setup(NamedTuple):
    aug: FloatArray  # (N, D + 2) sorted targets
    z_aug_t: FloatArray  # (D + 2, M) sorted centroids, transposed
    Zs: FloatArray  # (M, D) sorted centroids
    c: float  # outlier constant
    tau: float  # rows with a smaller normaliser are recomputed exactly
    clamp: bool  # some exponent may fall below -CLAMP_FREE
    capture: Capture
    Pt1: FloatArray  # (N,) sorted, written by every block
    log_total: FloatArray  # (N,) sorted log sum_m exp(exponent), when capturing the correspondence
    posterior: FloatArray | None  # (N, M) sorted rows and centroids, written by every block


def _reach2(target: Target, Z: FloatArray) -> float:
    """An upper bound of every squared distance between the targets and the points of Z."""
    reach = np.maximum(target.hi - Z.min(axis=0), Z.max(axis=0) - target.lo)
    return float(reach @ reach)


class _Partial(NamedTuple):
    px1: FloatArray  # (M, D + 1) [P X, P 1], sorted centroids
    log_den: float
    far: list[IntArray]  # sorted rows left for the exact pass
    picks: list[Picked]  # correspondence entries: shares >= min_weight of their row
    best: "ColumnBest"  # each centroid's largest share so far and its target
    pairs: int


class ColumnBest(NamedTuple):
    """Each centroid's largest share over the rows seen, and that row (sorted index)."""

    share: FloatArray  # (M,), -1 where no row was seen
    row: IntArray  # (M,)

    @staticmethod
    def empty(M: int) -> "ColumnBest":
        return ColumnBest(np.full(M, -1.0), np.zeros(M, dtype=np.int64))

    def update(self, share: FloatArray, rows: IntArray, lo: int) -> None:
        """Fold in ``share`` (r, w) of sorted targets ``rows`` (r,) and centroids lo .. lo + w."""
        top = np.argmax(share, axis=0)
        values = share[top, np.arange(share.shape[1])]
        current = self.share[lo : lo + share.shape[1]]
        better = values > current
        current[better] = values[better]
        self.row[lo : lo + share.shape[1]][better] = rows[top[better]]

    def merge(self, other: "ColumnBest") -> None:
        better = other.share > self.share
        self.share[better] = other.share[better]
        self.row[better] = other.row[better]


def _pick(e: FloatArray, total: FloatArray, capture: Capture) -> tuple[Picked, FloatArray]:
    """Entries of e (rows, w) that are at least min_weight of their row's total (rows,), and
    the shares (rows, w) themselves (for each column's best, which survives the dropping)."""
    share = e / total[:, None]
    keep = share >= capture.min_weight
    if capture.max_per_row and e.shape[1] > capture.max_per_row:
        crowded = np.flatnonzero(keep.sum(axis=1) > capture.max_per_row)
        if crowded.size:
            k = capture.max_per_row
            top = np.argpartition(-share[crowded], k - 1, axis=1)[:, :k]
            keep[crowded] = False
            keep[crowded[:, None], top] = True
    rows, cols = np.nonzero(keep)
    return (rows.astype(np.int64), cols.astype(np.int64), share[rows, cols]), share


def _run_blocks(s: _Setup, blocks: Sequence[Block]) -> _Partial:
    M, D = s.Zs.shape
    px1 = np.zeros((M, D + 1))
    ones = np.ones(M)
    work = np.empty(BLOCK_ELEMENTS if blocks else 0)
    log_den, pairs = 0.0, 0
    far: list[IntArray] = []
    picks: list[Picked] = []
    best = ColumnBest.empty(M if s.capture.min_weight > 0.0 else 0)
    for a, b, lo, hi in blocks:
        rows, width = b - a, hi - lo
        if width == 0:
            far.append(np.arange(a, b, dtype=np.int64))
            continue
        pairs += rows * width
        size = rows * width
        e = (work[:size] if size <= work.size else np.empty(size)).reshape(rows, width)
        xb = s.aug[a:b]
        np.matmul(xb, s.z_aug_t[:, lo:hi], out=e)
        if s.clamp:
            np.maximum(e, MIN_EXPONENT, out=e)
        np.exp(e, out=e)
        total = e @ ones[:width]
        inv = 1.0 / (total + s.c)
        # with an outlier term the row's normaliser is total + c; the correspondence
        # renormalises over the centroids alone, so it needs total itself to be reliable
        lost = (total if s.capture.min_weight > 0.0 else total + s.c) < s.tau
        if lost.any():
            far.append(a + np.flatnonzero(lost).astype(np.int64))
            inv[lost] = 0.0
            log_den += float(np.log(total[~lost] + s.c).sum())
        else:
            log_den += float(np.log(total + s.c).sum())
        s.Pt1[a:b] = total * inv
        if s.log_total.size:
            s.log_total[a:b] = np.log(total)
        px1[lo:hi] += e.T @ (xb[:, : D + 1] * inv[:, None])
        if s.capture.min_weight > 0.0:
            kept = np.flatnonzero(~lost)
            if kept.size:
                (r, col, share), shares = _pick(e[kept], total[kept], s.capture)
                picks.append((a + kept[r], lo + col, share))
                best.update(shares, a + kept, lo)
        if s.posterior is not None:
            s.posterior[a:b, lo:hi] = e * inv[:, None]
    return _Partial(px1, log_den, far, picks, best, pairs)


def _exact_rows(s: _Setup, rows: IntArray) -> _Partial:
    """Rows (sorted indices) against every centroid, each shifted by its largest exponent.

    A block of rows at a time, so that many far targets (outliers) need no (rows, M) array.
    """
    M, D = s.Zs.shape
    px1 = np.zeros((M, D + 1))
    log_den = 0.0
    picks: list[Picked] = []
    best = ColumnBest.empty(M if s.capture.min_weight > 0.0 else 0)
    step = max(1, BLOCK_ELEMENTS // max(M, 1))
    for first in range(0, rows.size, step):
        chunk = rows[first : first + step]
        xb = s.aug[chunk]
        e = xb @ s.z_aug_t
        top = e.max(axis=1)
        e -= top[:, None]
        np.maximum(e, MIN_EXPONENT, out=e)
        np.exp(e, out=e)
        total = e.sum(axis=1)  # >= 1: the largest term is exp(0)
        logs = top + np.log(total)
        if s.c > 0.0:
            logs = np.logaddexp(logs, np.log(s.c))
        scale = np.exp(top - logs)  # 1 / den in units of the shifted exponentials
        log_den += float(logs.sum())
        s.Pt1[chunk] = total * scale
        if s.log_total.size:
            s.log_total[chunk] = top + np.log(total)
        px1 += e.T @ (xb[:, : D + 1] * scale[:, None])
        if s.capture.min_weight > 0.0:
            (r, col, share), shares = _pick(e, total, s.capture)
            picks.append((chunk[r], col, share))
            best.update(shares, chunk, 0)
        if s.posterior is not None:
            s.posterior[chunk] = e * scale[:, None]
    return _Partial(px1, log_den, [], picks, best, rows.size * M)


class Workers(NamedTuple):
    """Threads an E-step may share its blocks among."""

    pool: "Executor"
    threads: int


def _split(blocks: list[Block], parts: int) -> list[list[Block]]:
    """Consecutive groups of blocks with about equal numbers of exponents."""
    sizes = np.array([(b - a) * (hi - lo) for a, b, lo, hi in blocks], dtype=np.float64)
    bounds = np.searchsorted(np.cumsum(sizes), sizes.sum() * np.arange(1, parts) / parts)
    edges = [0, *(int(x) + 1 for x in bounds), len(blocks)]
    return [blocks[i:j] for i, j in itertools.pairwise(edges) if j > i]


def expectation(
    target: Target,
    Z: FloatArray,
    sigma2: float,
    w: float,
    capture: Capture = NO_CAPTURE,
    workers: Workers | None = None,
) -> EStats:
    """Posterior statistics of the target (N, D) under centroids Z (M, D) with variance sigma2.

    capture : what to keep besides the statistics (the dense posterior, the sparse
        correspondence); workers : threads to share the blocks among, None for this one.
    """
    N, D = target.X.shape
    M = Z.shape[0]
    plan, Zs = plan_blocks(target, Z, sigma2)
    half = 0.5 / sigma2
    z_aug_t = np.empty((D + 2, M))
    z_aug_t[:D] = Zs.T
    z_aug_t[:D] /= sigma2
    z_aug_t[D] = np.einsum("md,md->m", Zs, Zs)
    z_aug_t[D] *= -half
    z_aug_t[D + 1] = -half
    setup = _Setup(
        aug=target.aug,
        z_aug_t=z_aug_t,
        Zs=Zs,
        c=outlier_constant(sigma2, w, M, N, D),
        tau=M * math.exp(-plan.error_exponent) / RELIABLE,
        clamp=_reach2(target, Zs) > 2.0 * sigma2 * CLAMP_FREE,
        capture=capture,
        Pt1=np.empty(N),
        log_total=np.empty(N if capture.min_weight > 0.0 else 0),
        posterior=np.zeros((N, M)) if capture.posterior else None,
    )
    total_pairs = sum((b - a) * (hi - lo) for a, b, lo, hi in plan.blocks)
    if workers is None or workers.threads < 2 or total_pairs < PARALLEL_MIN_PAIRS:
        partials = [_run_blocks(setup, plan.blocks)]
    else:
        groups = _split(plan.blocks, workers.threads)
        partials = list(workers.pool.map(lambda g: _run_blocks(setup, g), groups))
    far = [rows for p in partials for rows in p.far]
    if far:
        partials.append(_exact_rows(setup, np.concatenate(far)))
    return _gather(target, setup, plan.zorder, partials, sigma2)


def _joined(picked: list[Picked], order: IntArray, zindex: IntArray) -> Picked:
    """Picked entries in the given orders of targets and centroids."""
    if not picked:
        return np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0)
    rows = np.concatenate([order[r] for r, _, _ in picked])
    cols = np.concatenate([zindex[c] for _, c, _ in picked])
    return rows, cols, np.concatenate([v for _, _, v in picked])


def _fill_unseen(s: _Setup, best: ColumnBest) -> None:
    """Best targets of the centroids no window reached, against every target (log domain).

    Their share underflows or nearly so; it is kept at least ``tiny`` so the entry, and with it
    the column's argmax, survives.
    """
    unseen = np.flatnonzero(best.share <= 0.0)
    step = max(1, BLOCK_ELEMENTS // max(s.aug.shape[0], 1))
    for first in range(0, unseen.size, step):
        chunk = unseen[first : first + step]
        log_share = s.z_aug_t[:, chunk].T @ s.aug.T - s.log_total  # (k, N)
        rows = np.argmax(log_share, axis=1)
        top = log_share[np.arange(chunk.size), rows]
        best.share[chunk] = np.maximum(np.exp(np.minimum(top, 0.0)), np.finfo(np.float64).tiny)
        best.row[chunk] = rows


def _correspondence(
    target: Target, s: _Setup, zindex: IntArray, partials: list[_Partial]
) -> RowSparse:
    rows, cols, shares = _joined([x for p in partials for x in p.picks], target.order, zindex)
    best = partials[0].best
    for p in partials[1:]:
        best.merge(p.best)
    _fill_unseen(s, best)
    seen = np.flatnonzero(best.share > 0.0)
    return assemble(
        (target.X.shape[0], s.Zs.shape[0]),
        np.concatenate([rows, target.order[best.row[seen]]]),
        np.concatenate([cols, zindex[seen]]),
        np.concatenate([shares, best.share[seen]]),
        s.capture.min_weight,
    )


def _gather(
    target: Target, s: _Setup, zorder: IntArray | None, partials: list[_Partial], sigma2: float
) -> EStats:
    N, D = target.X.shape
    M = s.Zs.shape[0]
    px1 = partials[0].px1
    for p in partials[1:]:
        px1 += p.px1
    zindex = np.arange(M, dtype=np.int64) if zorder is None else zorder
    P1 = np.empty(M)
    P1[zindex] = px1[:, D]
    PX = np.empty((M, D))
    PX[zindex] = px1[:, :D]
    Pt1 = np.empty(N)
    Pt1[target.order] = s.Pt1
    log_den = sum(p.log_den for p in partials)
    nll = -log_den + 0.5 * N * D * float(np.log(sigma2))
    posterior = None
    if s.posterior is not None:
        full = np.empty((N, M))
        full[np.ix_(target.order, zindex)] = s.posterior
        posterior = full.T
    correspondence = None
    if s.capture.min_weight > 0.0:
        correspondence = _correspondence(target, s, zindex, partials)
    pairs = sum(p.pairs for p in partials)
    return EStats(P1, Pt1, PX, float(P1.sum()), nll, posterior, correspondence, pairs)
