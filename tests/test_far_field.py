"""The far field (method.html §5.1): pyramid, plan, and horizons from coarse levels
against the unlimited full-resolution sweep and closed forms; tile independence,
nodata, geographic cells, earth curvature.  Each test that compares with the
unlimited sweep also checks that the far field is what brings the answer in: the
full-resolution window alone (``near_only``) misses it."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.horizon.far_field import FIRST_FACTOR, LEVEL_RATIO, level_bound, plan_far_field
from skyshade.core.geometry import DEFAULT_TOLERANCE, GridGeometry
from skyshade.core.horizon.horizons import HorizonSweep, scene_statistics, sky_radiance
from skyshade.core.horizon.pyramid import Pyramid, block_max
from synthetic import spectral_fractal

# a loose tolerance keeps K (and the test rasters) small: K = 16 coarse cells
LOOSE = 0.03


def _plan(z, g, tolerance=LOOSE, radius=0.0):
    lo, hi, steep = scene_statistics(z, g)
    return plan_far_field(z.shape, g, hi - lo, steep, radius=radius, tolerance=tolerance,
                          min_cells=0)


def _sweeps(z, g, tolerance=LOOSE, curvature=False):
    """(far-field sweep, unlimited sweep, full-resolution window only, plan)."""
    plan = _plan(z, g, tolerance)
    assert plan is not None
    pyr = Pyramid.from_array(z, g, plan)
    return (HorizonSweep(z, g, curvature=curvature, far_field=pyr),
            HorizonSweep(z, g, curvature=curvature),
            HorizonSweep(z, g, radius=plan.near_radius, curvature=curvature), plan)


# -- pyramid ------------------------------------------------------------------------------------

def test_block_max_keeps_each_block_maximum_nan_ignored():
    rng = np.random.default_rng(0)
    z = rng.normal(size=(37, 53)) * 10
    z[0:4, 0:4] = np.nan          # an all-nodata block: no sample
    z[9, 13] = np.nan
    m = block_max(z, 4)
    assert m.shape == (10, 14) and m.dtype == np.float32
    assert np.isnan(m[0, 0])
    for a in range(10):
        for b in range(14):
            blk = z[4 * a:4 * a + 4, 4 * b:4 * b + 4]
            if np.isfinite(blk).any():
                assert m[a, b] == np.float32(np.nanmax(blk))


def test_pyramid_from_blocks_equals_from_array_and_cancels():
    z = spectral_fractal(700, 650, seed=2, relief=200.0)
    g = GridGeometry.projected(700, 1.0, 1.0)
    plan = _plan(z, g)
    a = Pyramid.from_array(z, g, plan)
    b = Pyramid.from_blocks(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], z.shape, g, plan,
                            block_rows=50, hold_first=True)
    assert len(a.levels) == len(plan.levels) >= 2
    for la, lb, f in zip(a.levels, b.levels, plan.factors):
        np.testing.assert_array_equal(la, lb)
        assert la.shape == (-(-700 // f), -(-650 // f))
        np.testing.assert_array_equal(la, block_max(z, f))
    assert a.nbytes <= z.size * 16 / 15 + 4 * 1000     # float32, 1/4 + 1/64 + ... of the cells
    with pytest.raises(InterruptedError):
        Pyramid.from_blocks(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], z.shape, g, plan,
                            block_rows=64, progress=lambda frac: frac > 0.3)
    # the first level not held (the default): the others read straight from the raster's
    # bands, the same
    c = Pyramid.from_blocks(lambda r0, r1, c0, c1: z[r0:r1, c0:c1], z.shape, g, plan,
                            block_rows=50)
    assert c.levels[0] is None and c.held == len(plan.levels) - 1
    for la, lc in zip(a.levels[1:], c.levels[1:]):
        np.testing.assert_array_equal(la, lc)
    assert c.nbytes == a.nbytes - a.levels[0].nbytes
    with pytest.raises(ValueError, match="not held"):
        c.heights(0, 0, 10, 0, 10)


def test_first_level_made_by_each_tile_gives_the_same_horizons():
    """A pyramid without its first level (every run's but the DataArrays'): each tile's
    window of it, made from the tile's own read, holds the
    numbers of the whole level, so the horizons are bit-identical; the windows a client
    cuts for a task (make=False) and a worker completes give them too.  The windows are
    bounded by the tile and K, not by the raster."""
    z = spectral_fractal(1500, 1500, seed=11, relief=120.0, beta=3.0)
    g = GridGeometry.projected(1500, 1.0, 1.0)
    plan = _plan(z, g)
    assert len(plan.levels) == 3
    held = Pyramid.from_array(z, g, plan)
    made = Pyramid.from_array(z, g, plan, hold_first=False)
    halo = int(math.ceil(plan.near_radius)) + 2
    for r0, c0, n in ((0, 0, 200), (700, 650, 180), (1300, 1290, 200)):
        core = (r0, r0 + n, c0, c0 + n)
        R0, C0 = max(0, r0 - halo), max(0, c0 - halo)
        R1, C1 = min(1500, r0 + n + halo), min(1500, c0 + n + halo)
        sent = made.for_core(core, make=False)
        assert sent.levels[0] is None and sent.nbytes < made.nbytes
        window = held.for_core(core)
        f, _, end = plan.levels[0]
        side = n // f + 2 * (math.ceil(end / f) + 3) + 1
        assert max(window.levels[0].shape) <= side
        for phi in (0.7, 3.9):
            h = [HorizonSweep(z[R0:R1, C0:C1], g.rows(R0, R1), (R0, C0), z.shape,
                              far_field=p, core=(r0 - R0, r0 - R0 + n, c0 - C0, c0 - C0 + n)
                              ).horizon_tan(phi)[r0 - R0:r0 - R0 + n, c0 - C0:c0 - C0 + n]
                 for p in (held, made, sent)]
            assert np.array_equal(h[0], h[1]) and np.array_equal(h[0], h[2]), (core, phi)


# -- plan ---------------------------------------------------------------------------------------

def test_plan_none_for_small_or_flat_rasters():
    g = GridGeometry.projected(100, 1.0, 1.0)
    assert plan_far_field((100, 100), g, 50.0, 0.5, min_cells=0) is None
    # up to MIN_CELLS cells the plain sweep by default (Big Tujunga's size, 1197 x 643)
    g = GridGeometry.projected(1197, 30.0, 30.0)
    assert plan_far_field((1197, 643), g, 1700.0, 1.0) is None
    assert plan_far_field((1197, 643), g, 1700.0, 1.0, min_cells=0) is not None
    g = GridGeometry.projected(5000, 1.0, 1.0)
    assert plan_far_field((5000, 5000), g, 0.0, 0.0) is None
    # a radius inside the full-resolution window: the plain windowed sweep
    assert plan_far_field((5000, 5000), g, 600.0, 0.8, radius=100.0) is None


@pytest.mark.parametrize("relief,slope", [(600.0, 0.8), (60.0, 0.3), (3000.0, 1.4)])
@pytest.mark.parametrize("radius", [0.0, 3000.0])
def test_plan_levels_cover_out_to_the_extent_within_the_tolerance(relief, slope, radius):
    g = GridGeometry.projected(10000, 1.0, 1.0)
    plan = plan_far_field((10000, 10000), g, relief, slope, radius=radius)
    assert plan is not None
    assert plan.bound <= DEFAULT_TOLERANCE
    assert plan.bound == pytest.approx(level_bound(plan.k, relief, slope, 1.0))
    f0, s0, _ = plan.levels[0]
    assert f0 == FIRST_FACTOR and s0 < plan.near_radius     # the window overlaps level 1
    for (f, s, e), (f1, s1, _) in zip(plan.levels, plan.levels[1:]):
        assert e == s1 and f1 == LEVEL_RATIO * f            # no gap, blocks x4
        assert s == pytest.approx(plan.k * f * 1.0)         # start: K blocks
    limit = radius if radius else math.hypot(10000, 10000)
    assert plan.levels[-1][2] == pytest.approx(limit)
    assert plan.unlimited == (radius == 0.0)
    assert "error bound" in plan.describe()
    # a smaller K would break the tolerance
    if plan.k > 16:
        assert level_bound(plan.k - 1, relief, slope, 1.0) > DEFAULT_TOLERANCE


# -- horizons -----------------------------------------------------------------------------------

def _distant_wall(geometry=None, rows=48, cols=1400, wall_at=1200, height=40.0):
    z = np.zeros((rows, cols))
    z[:, wall_at:] = height
    return z, geometry or GridGeometry.projected(rows, 1.0, 1.0), wall_at, height


def test_distant_wall_only_the_far_field_sees():
    z, g, wall_at, height = _distant_wall()
    far, exact, near_only, plan = _sweeps(z, g)
    east = math.pi / 2
    h_far = far.horizon_tan(east)
    h_exact = exact.horizon_tan(east)
    cols = np.arange(0, wall_at - int(plan.near_radius) - 8)
    d = (wall_at - cols) * 1.0
    closed = height / d
    rel = 1.0 / (math.sqrt(2.0) * plan.k)           # method §5.1: half a block's diagonal
    for r in (3, 20, 44):
        np.testing.assert_allclose(h_exact[r, cols], closed, rtol=1e-9)
        assert np.all(np.abs(h_far[r, cols] - closed) <= rel * closed + 1e-12)
        # the full-resolution window alone sees flat ground
        assert np.all(near_only.horizon_tan(east)[r, cols] <= 1e-12)


def test_fractal_v_against_unlimited_sweep():
    z = spectral_fractal(640, 640, seed=5, relief=80.0, beta=3.0)
    g = GridGeometry.projected(640, 1.0, 1.0)
    far, exact, near_only, plan = _sweeps(z, g)
    V1, _ = sky_radiance(z, g, 16, sweep=far)
    V0, _ = sky_radiance(z, g, 16, sweep=exact)
    V2, _ = sky_radiance(z, g, 16, sweep=near_only)
    err = np.abs(V1 - V0)
    assert err.max() <= plan.bound
    assert err.mean() < 0.25 * np.abs(V2 - V0).mean()      # the far field is what helps


@pytest.mark.parametrize("phi", [0.2, 1.3, 2.9, 4.0, 5.6, math.pi / 2, 3 * math.pi / 4])
def test_tiles_equal_untiled(phi):
    z = spectral_fractal(420, 380, seed=9, relief=60.0, beta=3.0)
    g = GridGeometry.projected(420, 1.0, 1.0)
    plan = _plan(z, g)
    pyr = Pyramid.from_array(z, g, plan)
    whole = HorizonSweep(z, g, far_field=pyr).horizon_tan(phi)
    halo = int(math.ceil(plan.near_radius)) + 2
    for r0, c0, n in ((0, 0, 130), (137, 61, 101), (290, 250, 130)):
        R0, C0 = max(0, r0 - halo), max(0, c0 - halo)
        R1, C1 = min(420, r0 + n + halo), min(380, c0 + n + halo)
        tile = HorizonSweep(z[R0:R1, C0:C1], g.rows(R0, R1), (R0, C0), z.shape, far_field=pyr)
        h = tile.horizon_tan(phi)[r0 - R0:r0 - R0 + n, c0 - C0:c0 - C0 + n]
        ref = whole[r0:r0 + n, c0:c0 + n]
        assert np.array_equal(np.isfinite(h), np.isfinite(ref))
        ok = np.isfinite(ref)
        assert np.abs(h[ok] - ref[ok]).max(initial=0.0) <= 1e-6


def test_nodata_stays_nodata_and_blocks_without_data_give_no_sample():
    z = spectral_fractal(600, 600, seed=4, relief=70.0, beta=3.0)
    z[100:140, 300:380] = np.nan        # whole blocks of every level's first
    z[400, 20] = np.nan
    g = GridGeometry.projected(600, 1.0, 1.0)
    far, exact, near_only, plan = _sweeps(z, g)
    V1, _ = sky_radiance(z, g, 16, sweep=far)
    V0, _ = sky_radiance(z, g, 16, sweep=exact)
    V2, _ = sky_radiance(z, g, 16, sweep=near_only)
    nan = np.isnan(z)
    assert np.array_equal(np.isnan(V1), nan)
    err = np.abs(V1 - V0)[~nan]
    assert err.max() <= plan.bound
    assert err.mean() < 0.25 * np.abs(V2 - V0)[~nan].mean()


def test_geographic_cells_distant_wall():
    g = GridGeometry.geographic(48, 60.5, 1.0 / 3600 * 2, 1.0 / 3600)   # ~31 m x 31 m at 60 N
    z, g, wall_at, height = _distant_wall(g, height=900.0)
    far, exact, near_only, plan = _sweeps(z, g)
    east = math.pi / 2
    h_far, h_exact = far.horizon_tan(east), exact.horizon_tan(east)
    cols = np.arange(0, wall_at - int(plan.near_radius / g.dx_rows.min()) - 8)
    rel = 1.0 / (math.sqrt(2.0) * plan.k)
    for r in (5, 24, 40):
        assert np.all(np.abs(h_far[r, cols] - h_exact[r, cols]) <= rel * h_exact[r, cols] + 1e-9)
        assert np.all(near_only.horizon_tan(east)[r, cols] <= 1e-9)


def test_earth_curvature_lowers_far_terrain():
    z, g, wall_at, height = _distant_wall(GridGeometry.projected(48, 30.0, 30.0), height=400.0)
    far, exact, near_only, plan = _sweeps(z, g, curvature=True)
    east = math.pi / 2
    h_far, h_exact = far.horizon_tan(east), exact.horizon_tan(east)
    cols = np.arange(0, wall_at - int(plan.near_radius / 30.0) - 8)
    d = (wall_at - cols) * 30.0
    closed = height / d - d / (2 * 6371008.8)
    rel = 1.0 / (math.sqrt(2.0) * plan.k)
    np.testing.assert_allclose(h_exact[20, cols], closed, rtol=1e-6)
    assert np.all(np.abs(h_far[20, cols] - closed) <= rel * height / d + 1e-9)


def test_point_shadows_and_multihillshade_take_the_far_field():
    from skyshade.core.hillshade.multihillshade import multihillshade_tile
    from skyshade.core.hillshade.shadows import point_lit_mask
    from skyshade.core.sky.sky_weights import sky_samples_for_count
    z, g, wall_at, height = _distant_wall(height=120.0)
    plan = _plan(z, g)
    pyr = Pyramid.from_array(z, g, plan)
    # a low sun in the east: only the distant wall shades the west end
    alt = math.atan(120.0 / 1500.0)
    lit_far = point_lit_mask(z, g, math.pi / 2, alt, far_field=pyr)
    lit_exact = point_lit_mask(z, g, math.pi / 2, alt)
    assert not lit_exact[20, :200].any()
    assert np.array_equal(lit_far[20, :200], lit_exact[20, :200])
    samples = sky_samples_for_count(25)
    sun = (math.pi / 2, alt, 0.5)
    V_far = multihillshade_tile(z, g, samples, True, point_shadow=sun, far_field=pyr)
    V_near = multihillshade_tile(z, g, samples, True, point_shadow=sun, radius=plan.near_radius)
    V_exact = multihillshade_tile(z, g, samples, True, point_shadow=sun)
    cols = slice(0, 200)
    np.testing.assert_array_equal(V_far[20, cols], V_exact[20, cols])
    assert np.abs(V_near[20, cols] - V_exact[20, cols]).min() > 0.1


def test_tiles_equal_untiled_with_two_windowed_levels():
    z = spectral_fractal(1500, 1500, seed=11, relief=120.0, beta=3.0)
    g = GridGeometry.projected(1500, 1.0, 1.0)
    plan = _plan(z, g)
    assert len(plan.levels) == 3            # 2x2 and 8x8 windowed, 32x32 to the edge
    pyr = Pyramid.from_array(z, g, plan)
    halo = int(math.ceil(plan.near_radius)) + 2
    for phi in (0.7, 3.9):
        whole = HorizonSweep(z, g, far_field=pyr).horizon_tan(phi)
        for r0, c0, n in ((0, 0, 200), (700, 650, 180), (1300, 1290, 200)):
            R0, C0 = max(0, r0 - halo), max(0, c0 - halo)
            R1, C1 = min(1500, r0 + n + halo), min(1500, c0 + n + halo)
            tile = HorizonSweep(z[R0:R1, C0:C1], g.rows(R0, R1), (R0, C0), z.shape,
                                far_field=pyr)
            h = tile.horizon_tan(phi)[r0 - R0:r0 - R0 + n, c0 - C0:c0 - C0 + n]
            ref = whole[r0:r0 + n, c0:c0 + n]
            # distances along a line are summed from where it enters the window: round-off
            np.testing.assert_allclose(h, ref, rtol=0, atol=1e-12)


def test_a_hard_radius_cuts_the_far_field():
    z, g, wall_at, height = _distant_wall()
    plan = _plan(z, g, radius=600.0)
    assert not plan.unlimited and plan.levels[-1][2] == 600.0
    pyr = Pyramid.from_array(z, g, plan)
    h = HorizonSweep(z, g, far_field=pyr).horizon_tan(math.pi / 2)[20]
    d = wall_at - np.arange(z.shape[1])
    # within the radius (less a block of the last level) the wall is seen ...
    seen = (d > plan.near_radius + 8) & (d < 600 - 2 * plan.levels[-1][0])
    rel = 1.0 / (math.sqrt(2.0) * plan.k)
    assert np.all(np.abs(h[seen] - height / d[seen]) <= rel * height / d[seen])
    # ... beyond it (plus two blocks of slack) nothing rises above the flat
    assert np.all(h[d > 600 + 2 * plan.levels[-1][0]] <= 1e-12)
