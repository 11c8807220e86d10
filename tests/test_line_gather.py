"""The one-pass sweeps' gathering pass (core/kernels/lines.py gather_columns, method.html
section 4.7) against the sample generator and the query rule called column by column, and the
prefetch it issues (core/kernels/indexing.py)."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401
from skyshade.core.geometry import EARTH_RADIUS, GridGeometry
from skyshade.core.horizon import direction as D
from skyshade.core.horizon.horizons import HorizonSweep
from synthetic import spectral_fractal

lines = pytest.importorskip("skyshade.core.kernels.lines")
indexing = pytest.importorskip("skyshade.core.kernels.indexing")
records = pytest.importorskip("skyshade.core.kernels.records")


def _direction(z, g, phi, radius=0.0, curvature=False):
    """The Direction record a sweep of azimuth phi takes (as core.horizon.horizons does it)."""
    plan = D.plan_direction(phi, g, z.shape, radius=radius)
    o = plan.orientation
    sweep = HorizonSweep(z, g)
    heights = np.ascontiguousarray(o.view(sweep.z))
    gradient = np.ascontiguousarray(o.view(getattr(sweep, plan.gradient)))
    surface = D.Surface(heights, gradient, 1.0 / EARTH_RADIUS if curvature else 0.0)
    return D.Direction(surface, plan.lines, plan.columns, plan.steps)


def _column_by_column(d, k, first, last):
    """The line's columns as the one-pass sweeps made them before the gathering pass: the
    generator and the query rule at each column, the distance stepped back from the far end."""
    out = {name: {} for name in records.LineColumns._fields}
    t = 0.0
    for c in range(last, first - 1, -1):
        out["t"][c] = t
        pos, t_row, u_row, u_col = lines.column_samples(d, k, c, t)
        out["u_col"][c] = u_col
        out["u_row"][c] = u_row
        if not math.isnan(u_row):
            out["p_row"][c], out["t_row"][c] = pos, t_row
        out["up"][c], out["down"][c] = lines.query_heights(d, k, c, t)
        if c > first:
            t -= lines.column_step(k, c - 1, d.columns, d.steps)
    return out


@pytest.mark.parametrize("phi_deg", [3.0, 30.0, 45.0, 100.0, 200.0, 290.0])
@pytest.mark.parametrize("curvature", [False, True])
def test_gathered_columns_are_the_generators_bit_for_bit(phi_deg, curvature):
    """Every line's gathered distances, samples and query heights equal, bit for bit, what
    the generator and the query rule give column by column (nodata cells included)."""
    n, m = 40, 33
    z = spectral_fractal(n, m, seed=4, relief=900.0)
    z[5:8, 9:11] = np.nan
    z[20, 30] = np.nan
    g = GridGeometry.projected(n, 30.0, 25.0)
    d = _direction(z, g, math.radians(phi_deg), curvature=curvature)
    n_rows, n_cols = d.surface.heights.shape
    cols = records.LineColumns(*(np.full(n_cols, -7.0) for _ in records.LineColumns._fields))
    checked = 0
    for li in range(d.lines.count):
        k = d.lines.first + li
        first, last = lines.line_columns(k, d.lines, n_rows, n_cols)
        if first > last:
            continue
        lines.gather_columns(d, k, first, last, cols)
        want = _column_by_column(d, k, first, last)
        for name, by_column in want.items():
            got = getattr(cols, name)
            for c, value in by_column.items():
                assert got[c] == value or (math.isnan(got[c]) and math.isnan(value)), \
                    (name, k, c, got[c], value)
        checked += 1
    assert checked >= n_rows


def test_prefetch_compiles_for_every_layout_and_reads_nothing():
    """A prefetch of any element, inside the array or far outside it, changes nothing and
    faults nowhere, for C-ordered and strided 2-D arrays."""
    from numba import njit

    @njit
    def touch(a, rows, cols):
        s = 0.0
        for i in range(rows.size):
            indexing.prefetch(a, rows[i], cols[i])
        for i in range(a.shape[0]):
            s += a[i, 0]
        return s

    a = np.arange(12.0).reshape(3, 4)
    rows = np.array([0, 2, -5, 10**9], dtype=np.int64)
    cols = np.array([0, 3, 7, -10**9], dtype=np.int64)
    before = a.copy()
    assert touch(a, rows, cols) == 12.0
    assert touch(a.T[::-1], rows, cols) == sum(a.T[::-1][:, 0])
    assert np.array_equal(a, before)


def test_unsigned_index_reads_the_element():
    """``indexing.at`` makes an unsigned index of the same element (no wraparound test)."""
    from numba import njit

    @njit
    def read(a, i):
        return a[indexing.at(i)]

    a = np.arange(5.0) * 3
    assert [read(a, i) for i in range(5)] == list(a)
