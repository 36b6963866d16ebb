"""A uniform-grid cell list of the cars of one step, compiled with numba.

`CellList(x, y, r, cell)` sorts N points (x, y) [m], each with a radius r [m], into square
cells of side about `cell` [m] over their bounding box (one counting sort, O(N));
`CellList.candidates(qx, qy, qr, skip)` returns, for each query point, every point j whose
disc of radius r[j] comes within qr of it: hypot(qx - x[j], qy - y[j]) <= qr + r[j]. The
test is made on squared distances with a margin of `SLACK` [m], so the answer is a
superset of the exact one (never a point missing; now and then one within SLACK beyond):
a caller keeps its own exact test, in its own arithmetic, on the candidate pairs, or asks
for the test as written (``exact=True``: the same differences, libm's hypot, which numpy's
hypot is, and sum as numpy's), and so gets exactly the set its dense N x N test would give,
at a cost that grows with N times the number of neighbours instead of N squared.

The sensors build one per step (rear axles, the cars' lengths as radii: the cars each
car sees) and the safety monitor one per check (body centres, circumradii: the pairs whose
bodies may be within `near`), each above a size where one dense numpy matrix of all pairs
is the faster (`courteous.sense.index._DENSE_PAIRS`, `courteous.safety._DENSE_PAIRS`). They
are two builds, not one: the monitor checks the poses just written, and the sensors of the
next step see SUMO's own cars after SUMO's step; the monitor may also run in SUMO's child
process. A build is O(N), a few microseconds per 100 cars.

numba compiles the loops over the arrays to machine code without a C build step (a wheel
from PyPI); the compiled kernels are cached on disk beside this module (``cache=True``),
so only the first import on a machine pays the compilation (about 1-2 s), later ones load
it (tens of ms).
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: margin of the candidate test [m]: the squared-distance test accepts every pair within
#: qr + r of each other whatever the rounding (coordinates below about 1e6 m)
SLACK = 1e-6


@numba.njit(cache=True)
def _build(x: np.ndarray, y: np.ndarray, r: np.ndarray, cell: float, max_cells: int):
    """Return (ok, x0, y0, h, nx, ny, start, order, rmax): the grid's origin [m], cell side
    h [m] (>= cell, grown until nx * ny <= max_cells), cells per axis, the start of each
    cell's run in `order` (nx * ny + 1 entries, cell ix * ny + iy), the points sorted by
    cell (stable), and the largest radius [m]; ok False when a value is not finite."""
    n = x.shape[0]
    x0, y0, x1, y1, rmax = np.inf, np.inf, -np.inf, -np.inf, 0.0
    ok = True
    for i in range(n):
        if not (math.isfinite(x[i]) and math.isfinite(y[i]) and math.isfinite(r[i])):
            ok = False
        x0, x1 = min(x0, x[i]), max(x1, x[i])
        y0, y1 = min(y0, y[i]), max(y1, y[i])
        rmax = max(rmax, r[i])
    if n == 0 or not ok:
        return ok, 0.0, 0.0, 1.0, 1, 1, np.zeros(2, np.int64), np.zeros(0, np.int64), 0.0
    h = max(cell, 1e-3)
    while ((x1 - x0) / h + 1.0) * ((y1 - y0) / h + 1.0) > max_cells:
        h *= 2.0
    nx = int((x1 - x0) / h) + 1
    ny = int((y1 - y0) / h) + 1
    cells = np.empty(n, np.int64)
    start = np.zeros(nx * ny + 1, np.int64)
    for i in range(n):
        ix = min(int((x[i] - x0) / h), nx - 1)
        iy = min(int((y[i] - y0) / h), ny - 1)
        c = ix * ny + iy
        cells[i] = c
        start[c + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        c = cells[i]
        order[fill[c]] = i
        fill[c] += 1
    return ok, x0, y0, h, nx, ny, start, order, rmax


@numba.njit(cache=True)
def _span(p: float, reach: float, o: float, h: float, n: int) -> tuple[int, int]:
    """Return the first and last cell index (clipped to 0..n-1) that [p - reach, p + reach]
    meets on an axis with origin o and cell side h (first > last: none)."""
    a = (p - reach - o) / h
    b = (p + reach - o) / h
    if not (b >= 0.0 and a < n):            # also false for NaN
        return 0, -1
    return max(int(math.floor(a)), 0), min(int(math.floor(b)), n - 1)


@numba.njit(cache=True)
def _query(x, y, r, rmax, x0, y0, h, nx, ny, start, order, qx, qy, qr, skip, slack, exact):
    """Return (offsets, idx): for query q, idx[offsets[q]:offsets[q + 1]] are the points
    j != skip[q], ascending, with (qx - x[j])**2 + (qy - y[j])**2 <= (qr + r[j] + slack)**2
    and, if `exact`, hypot(qx - x[j], qy - y[j]) <= qr + r[j] (libm's hypot, as numpy's)."""
    nq = qx.shape[0]
    cap = max(64, 8 * nq)
    out = np.empty(cap, np.int64)
    off = np.zeros(nq + 1, np.int64)
    m = 0
    for q in range(nq):
        px, py, rq, me = qx[q], qy[q], qr[q], skip[q]
        reach = rq + rmax + slack
        ax, bx = _span(px, reach, x0, h, nx)
        ay, by = _span(py, reach, y0, h, ny)
        first = m
        for ix in range(ax, bx + 1):
            for iy in range(ay, by + 1):
                c = ix * ny + iy
                for k in range(start[c], start[c + 1]):
                    j = order[k]
                    if j == me:
                        continue
                    dx = px - x[j]
                    dy = py - y[j]
                    lim = rq + r[j] + slack
                    if lim >= 0.0 and dx * dx + dy * dy <= lim * lim and (
                            not exact or math.hypot(dx, dy) <= rq + r[j]):
                        if m == cap:
                            cap *= 2
                            grown = np.empty(cap, np.int64)
                            grown[:m] = out[:m]
                            out = grown
                        out[m] = j
                        m += 1
        if m - first > 1:
            out[first:m].sort()
        off[q + 1] = m
    return off, out[:m].copy()


class CellList:
    """The points (x, y) [m] with radii r [m] (arrays of one length N) in a uniform grid of
    square cells of side `cell` [m] or more (doubled while the grid over the points'
    bounding box would have more than max(64, 4 N) cells); ValueError when a value is not
    finite."""

    def __init__(self, x: np.ndarray, y: np.ndarray, r: np.ndarray, cell: float) -> None:
        self.x = np.ascontiguousarray(x, dtype=np.float64)
        self.y = np.ascontiguousarray(y, dtype=np.float64)
        self.r = np.ascontiguousarray(r, dtype=np.float64)
        if not (self.x.shape == self.y.shape == self.r.shape and self.x.ndim == 1):
            raise ValueError(f"x, y, r must be 1-D of one length, got shapes {self.x.shape}, "
                             f"{self.y.shape}, {self.r.shape}")
        n = len(self.x)
        got = _build(self.x, self.y, self.r, float(cell), max(64, 4 * n))
        ok, self.x0, self.y0, self.h, self.nx, self.ny, self.start, self.order, self.rmax = got
        if not ok:
            raise ValueError("cell list: a position or radius is not finite")

    def __len__(self) -> int:
        return len(self.x)

    def candidates(self, qx: np.ndarray, qy: np.ndarray, qr: np.ndarray | float,
                   skip: np.ndarray | None = None, exact: bool = False
                   ) -> tuple[np.ndarray, np.ndarray]:
        """Return (offsets, idx) (int64): for query q, ``idx[offsets[q]:offsets[q + 1]]``
        are the points j, ascending, other than skip[q] (a point index, or -1), with
        ``hypot(qx[q] - x[j], qy[q] - y[j]) <= qr[q] + r[j]`` [m], and maybe a few within
        `SLACK` beyond (see the module docstring); `exact`: none beyond (the test as
        written, in numpy's arithmetic: the difference, libm's hypot, the sum)."""
        qx = np.ascontiguousarray(qx, dtype=np.float64)
        qy = np.ascontiguousarray(qy, dtype=np.float64)
        qr = np.ascontiguousarray(np.broadcast_to(qr, qx.shape), dtype=np.float64)
        if skip is None:
            skip = np.full(qx.shape, -1, dtype=np.int64)
        else:
            skip = np.ascontiguousarray(skip, dtype=np.int64)
        if not len(self.x):
            return np.zeros(len(qx) + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
        return _query(self.x, self.y, self.r, self.rmax, self.x0, self.y0, self.h, self.nx,
                      self.ny, self.start, self.order, qx, qy, qr, skip, SLACK, exact)


def rows_of(offsets: np.ndarray) -> np.ndarray:
    """Return, for each entry of a (offsets, idx) answer, the query it belongs to."""
    return np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))



def warm() -> None:
    """Load (or, the first time on a machine, compile) the kernels now, on two points."""
    x = np.array([0.0, 1.0])
    grid = CellList(x, x, x, 1.0)
    grid.candidates(x, x, 1.0, exact=True)
