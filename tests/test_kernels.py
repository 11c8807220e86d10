"""Small kernels tested directly: the blend between lines (core/kernels/blend.py, method.html
section 4.5) and the fast arctangent of the sector radiance (core/kernels/radiance.py, §2)."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401

blend = pytest.importorskip("skyshade.core.kernels.blend")
radiance = pytest.importorskip("skyshade.core.kernels.radiance")
lines = pytest.importorskip("skyshade.core.kernels.lines")
between = blend.between_lines
INF = math.inf


def test_canyon_case_harmonic_half_is_exact():
    """A wall of height a parallel to the sweep at lateral distance L: tan = a / L.  The
    blend is the mean of the linear and the harmonic mean, and the harmonic mean is exact
    there, so the blend's error is half the linear mean's."""
    a = 7.0
    for L0, L1 in ((3.0, 4.0), (1.0, 10.0), (20.0, 21.0), (2.5, 2.5)):
        h0, h1 = a / L0, a / L1
        for w in np.linspace(0.0, 1.0, 11):
            exact = a / ((1 - w) * L0 + w * L1)
            linear = (1 - w) * h0 + w * h1
            got = between(h0, h1, w)
            assert got == pytest.approx(0.5 * (linear + exact), rel=1e-14, abs=1e-15)
            assert abs(got - exact) <= 0.5 * abs(linear - exact) + 1e-15
    assert between(0.5, 0.5, 0.3) == 0.5


def test_ends_give_the_lines():
    assert between(0.3, 0.9, 0.0) == 0.3
    assert between(0.3, 0.9, 1e-12) == 0.3   # closer than ON_GRID_LINE: on line k
    assert between(0.3, 0.9, 1.0) == pytest.approx(0.9, rel=1e-15)
    assert between(-0.2, -0.6, 1.0) == pytest.approx(-0.6, rel=1e-15)


def test_monotone_and_continuous():
    rng = np.random.default_rng(0)
    vals = np.concatenate([rng.uniform(-2, 2, 30), [0.0, 1e-9, -1e-9, 5.0]])
    for w in (0.1, 0.5, 0.83):
        for h0 in vals:
            row = [between(h0, h1, w) for h1 in np.sort(vals)]
            assert np.all(np.diff(row) >= -1e-15), (h0, w)
            col = [between(x, h0, w) for x in np.sort(vals)]
            assert np.all(np.diff(col) >= -1e-15), (h0, w)
    # continuous across zero, where the harmonic part switches on
    for w in (0.2, 0.7):
        assert abs(between(1e-12, 0.5, w) - between(-1e-12, 0.5, w)) < 1e-9


def test_unknown_and_nothing_ahead():
    assert between(math.nan, 0.4, 0.5) == 0.4          # no line k: defer to k + 1
    assert between(0.4, math.nan, 0.5) == 0.4
    assert math.isnan(between(math.nan, math.nan, 0.5))
    assert between(-INF, 0.4, 0.5) == -INF              # one line sees nothing ahead
    assert between(0.4, -INF, 0.5) == -INF
    assert between(-INF, math.nan, 0.5) == -INF
    assert between(math.nan, -INF, 0.5) == -INF


def test_put_cell_rules():
    H = np.full((2, 2), 9.0)
    blend.put_cell(H, 0, 0, 0.2, 0.4, 1.0, 0.5)
    assert H[0, 0] == between(0.2, 0.4, 0.5)
    blend.put_cell(H, 0, 1, 0.2, 0.4, math.nan, 0.5)   # nodata cell
    assert math.isnan(H[0, 1])
    blend.put_cell(H, 1, 0, math.nan, math.nan, 1.0, 0.5)  # neither line knows anything
    assert H[1, 0] == -INF
    blend.put_cell(H, -1, 1, 0.2, 0.4, 1.0, 0.5)        # no such row: nothing written
    assert H[1, 1] == 9.0


def test_fast_arctangent_error_bound():
    x = np.concatenate([np.linspace(0.0, 2.0, 200001), np.geomspace(1e-12, 1e12, 200001),
                        [radiance._TAN_PI_8, math.tan(math.pi / 8), 1.0, 1.0 - 1e-16, 1e300]])
    got = np.array([radiance.atan_pos(v) for v in x[::7]] + [radiance.atan_pos(v) for v in x[-6:]])
    ref = np.array([math.atan(v) for v in x[::7]] + [math.atan(v) for v in x[-6:]])
    err = np.max(np.abs(got - ref))
    assert err <= radiance.ATAN_MAX_ERROR
    assert err > 1e-15  # a polynomial, not libm: the bound is the one that matters
    assert radiance.atan_pos(0.0) == 0.0
    assert radiance.atan_pos(math.inf) == pytest.approx(math.pi / 2, abs=1e-15)


def test_grid_line_height_bridges_one_unknown_end():
    assert lines.grid_line_height(1.0, 3.0, 0.25) == 1.5
    assert lines.grid_line_height(math.nan, 3.0, 0.25) == 3.0
    assert lines.grid_line_height(1.0, math.nan, 0.25) == 1.0
    assert math.isnan(lines.grid_line_height(math.nan, math.nan, 0.25))
