"""Unit tests of the horizon core (no QGIS): exactness of the sweep, windows, tiles."""
import math

import numpy as np
import pytest

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.geometry import (
    EARTH_RADIUS, GridGeometry, automatic_radius, curvature_matters, horizon_tolerance_angle)
from skyshade.core.horizon.horizons import (SECTOR_CENTRE, SECTOR_MAX, SECTOR_MEAN, HorizonSweep,
                                            sector_azimuths, sky_radiance)
from skyshade.core.sky.radiance import apply_albedo
from skyshade.core.run.tiling import halo_cells, plan_tiles
from synthetic import spectral_fractal as fractal


def brute_axis_horizon(z, dx, window, east=True):
    """max_j (z[c+j]-z[c]) / (j dx) along rows, j = 1..window (-inf if none)."""
    N, M = z.shape
    ref = np.full((N, M), -np.inf)
    for j in range(1, min(window, M - 1) + 1):
        cand = np.full((N, M), -np.inf)
        if east:
            cand[:, :M - j] = (z[:, j:] - z[:, :M - j]) / (j * dx)
        else:
            cand[:, j:] = (z[:, :M - j] - z[:, j:]) / (j * dx)
        ref = np.maximum(ref, cand)
    return ref


def test_open_plain_is_one():
    z = np.full((40, 50), 123.0)
    V, SVF = sky_radiance(z, GridGeometry.projected(40, 5, 5), 16)
    assert np.allclose(V, 1.0, atol=1e-12)
    assert np.allclose(SVF, 1.0, atol=1e-12)


@pytest.mark.parametrize("azimuth", [0.0, 17.0, 45.0, 90.0, 135.0, 200.0, 290.0])
@pytest.mark.parametrize("cells", [(10.0, 10.0), (10.0, 25.0)])
def test_tilted_plane_exact_everywhere(azimuth, cells):
    dx, dy = cells
    n, m = 41, 53
    delta = math.radians(35)
    a = math.radians(azimuth)
    yy, xx = np.mgrid[0:n, 0:m]
    z = math.tan(delta) * (xx * dx * math.sin(a) - yy * dy * math.cos(a))
    V, _ = sky_radiance(z, GridGeometry.projected(n, dx, dy), 32)
    err = np.abs(V - (1 + math.cos(delta)) / 2).max()
    assert err < 1e-9, err


@pytest.mark.parametrize("radius", [10.0, 55.0, 100.0, 2000.0])
def test_window_equals_brute_force(radius):
    rng = np.random.default_rng(1)
    z = rng.normal(size=(20, 240)).cumsum(1) * 5
    sweep = HorizonSweep(z, GridGeometry.projected(20, 10, 10), radius=radius)
    window = int(radius / 10)
    for east, phi in ((True, math.pi / 2), (False, 3 * math.pi / 2)):
        h = sweep.horizon_tan(phi)
        ref = brute_axis_horizon(z, 10.0, window, east)
        assert np.array_equal(np.isfinite(h), np.isfinite(ref))
        fin = np.isfinite(ref)
        assert np.abs(h[fin] - ref[fin]).max() < 1e-12


@pytest.mark.parametrize("shape", [(1, 37), (37, 1), (2, 37), (3, 50), (50, 3), (23, 31)])
def test_one_pass_sweep_equals_general_path(shape):
    """The unlimited radius's one-pass sweep (cells written as each line is
    made) against the general two-pass path with a window wider than the
    raster: the same samples, so the same horizons, on every cell, including
    rasters a row or a column thin, nodata, and axis and diagonal directions."""
    rng = np.random.default_rng(sum(shape))
    z = rng.normal(size=shape).cumsum(0).cumsum(1) * 3.0
    if min(shape) > 3:
        z[rng.random(shape) < 0.1] = np.nan
    for g in (GridGeometry.projected(shape[0], 10.0, 7.0),
              GridGeometry.geographic(shape[0], 61.0, 0.001, 0.0008)):
        one = HorizonSweep(z, g)
        general = HorizonSweep(z, g, radius=1e7)
        for phi in [0.0, math.pi / 4, math.pi / 2, 1.25 * math.pi] + list(rng.uniform(0, 2 * math.pi, 8)):
            a = one.horizon_tan(phi)
            b = general.horizon_tan(phi)
            assert np.array_equal(np.isnan(a), np.isnan(b)), phi
            assert np.array_equal(np.isneginf(a), np.isneginf(b)), phi
            assert not np.isposinf(a).any()
            fin = np.isfinite(b)
            assert np.abs(a[fin] - b[fin]).max(initial=0.0) <= 1e-9 * (1.0 + np.abs(b[fin]).max(initial=0.0)), phi


@pytest.mark.parametrize("phi", [math.pi / 2 + 0.02, math.pi / 2 - 0.03, 1.5 * math.pi + 0.025,
                                 1.5 * math.pi - 0.02])
def test_windowed_sweep_equals_one_pass_on_tiles(phi):
    """A tile of a bigger raster puts its lines at a phase; at a shallow slope a line can
    then leave the grid before its first column (method §4.1).  The cells between it and
    the line before are that line's alone in both sweeps (main's windowed sweep read
    another line's, or an unwritten, tangent there, up to 0.08 off)."""
    GN, GM = 30, 100
    z = fractal(GN, GM, seed=5) * 0.3
    G = GridGeometry.projected(GN, 10.0, 10.0)
    for (r0, c0), (n, m) in (((0, 25), (8, 60)), ((22, 37), (8, 63)), ((3, 4), (20, 50))):
        g = G.rows(r0, r0 + n)
        tile = z[r0:r0 + n, c0:c0 + m]
        a = HorizonSweep(tile, g, (r0, c0), (GN, GM)).horizon_tan(phi)
        b = HorizonSweep(tile, g, (r0, c0), (GN, GM), radius=1e7).horizon_tan(phi)
        assert np.array_equal(np.isfinite(a), np.isfinite(b))
        fin = np.isfinite(b)
        assert np.abs(a[fin] - b[fin]).max() <= 1e-9 * (1.0 + np.abs(b[fin]).max())


@pytest.mark.parametrize("geographic", [False, True])
def test_tiled_equals_untiled(geographic):
    n, m = 150, 190
    z = fractal(n, m, seed=3)
    z[40:47, 60:80] = np.nan
    g = (GridGeometry.geographic(n, 46.0, 0.001, 0.0008) if geographic
         else GridGeometry.projected(n, 30, 20))
    radius = 700.0
    V0, S0 = sky_radiance(z, g, 16, radius=radius, curvature=True)
    hr, hc = halo_cells(radius, g.dx_rows.min(), g.dy)
    tiles = plan_tiles(n, m, 48, hr, hc)
    assert len(tiles) > 4
    V1 = np.full_like(V0, -1.0)
    for t in tiles:
        V, _ = sky_radiance(z[t.r0:t.r1, t.c0:t.c1], g.rows(t.r0, t.r1), 16, radius=radius,
                            curvature=True, origin=(t.r0, t.c0), shape=(n, m))
        V1[t.wr0:t.wr1, t.wc0:t.wc1] = V[t.core]
    both = np.isfinite(V0)
    assert np.array_equal(both, np.isfinite(V1))
    assert np.abs(V0[both] - V1[both]).max() < 1e-6


def test_nodata_stays_nodata_and_is_bridged():
    z = np.zeros((30, 60))
    z[:, 40:] = 50.0  # a wall to the east
    ref, _ = sky_radiance(z, GridGeometry.projected(30, 1, 1), 32)
    holed = z.copy()
    holed[10:20, 30:35] = np.nan  # a hole on flat ground between cell and wall
    V, _ = sky_radiance(holed, GridGeometry.projected(30, 1, 1), 32)
    assert np.isnan(V[10:20, 30:35]).all()
    assert np.isfinite(V[~np.isnan(holed)]).all()
    # the wall is still seen across the hole: flat ground there is unchanged
    assert abs(V[15, 25] - ref[15, 25]) < 1e-12


def test_rotation_commutes():
    z = fractal(64, 64, seed=5)
    g = GridGeometry.projected(64, 10, 10)
    V, _ = sky_radiance(z, g, 32)
    Vr, _ = sky_radiance(np.rot90(z).copy(), g, 32)
    assert np.abs(np.rot90(V) - Vr).max() < 1e-9
    Vm, _ = sky_radiance(np.fliplr(z).copy(), g, 32)
    assert np.abs(np.fliplr(V) - Vm).max() < 1e-9


def test_sector_value_modes_bias():
    """The paper's maximum is biased dark; centre and mean agree (method.html §2)."""
    n = 201
    z = np.full((n, n), 10.0)
    z[:, 95:106] = 0.0  # N-S canyon, 11 floor cells, H = 10, W_eff = 12
    g = GridGeometry.projected(n, 1, 1)
    exact = 1 / math.sqrt(1 + (2 * 10 / 12) ** 2)
    out = {}
    for mode in (SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX):
        V, _ = sky_radiance(z, g, 32, sector_value=mode)
        out[mode] = V[100, 100]
    assert abs(out[SECTOR_CENTRE] - exact) < 2e-3
    assert abs(out[SECTOR_MEAN] - exact) < 2e-3
    assert out[SECTOR_MAX] < exact - 5e-3  # dark bias of the sector maximum


def test_earth_curvature_lowers_a_far_peak():
    # a 1 km tall wall 20 km away: curvature drops it by d^2/2R = 31.4 m
    dx = 100.0
    z = np.zeros((3, 402))
    z[:, 201:] = 1000.0
    sweep = HorizonSweep(z, GridGeometry.projected(3, dx, dx), curvature=True)
    h = sweep.horizon_tan(math.pi / 2)[1, 1]
    d = 200 * dx
    expected = (1000.0 - d * d / (2 * EARTH_RADIUS)) / d
    assert abs(h - expected) < 1e-9
    flat = HorizonSweep(z, GridGeometry.projected(3, dx, dx)).horizon_tan(math.pi / 2)[1, 1]
    assert abs(flat - 1000.0 / d) < 1e-12


def test_geographic_cell_sizes():
    g = GridGeometry.geographic(2, 60.5, 1 / 120, 1 / 120)
    # 2:1 at 60 degrees (method.html §1)
    assert abs(g.dy / g.dx_rows[0] - 1 / math.cos(math.radians(60.5 - 1 / 240))) < 1e-9
    assert abs(g.dy - EARTH_RADIUS * math.radians(1 / 120)) < 1e-6


def test_automatic_radius_formula():
    tau = 0.002
    # flat criterion: sin^2(theta) = tau
    theta = horizon_tolerance_angle(tau, 0.0)
    assert abs(math.sin(theta) ** 2 - tau) < 1e-15
    # slope criterion is stricter on steep terrain
    assert horizon_tolerance_angle(tau, math.radians(60)) < theta
    assert abs(automatic_radius(100.0, 0.0, tau) - 100.0 / math.tan(theta)) < 1e-9
    assert automatic_radius(0.0, 0.3) == 0.0
    assert not curvature_matters(1000.0) and curvature_matters(5000.0)


def test_automatic_radius_keeps_error_within_tolerance():
    z = fractal(240, 240, seed=9, relief=30.0, beta=3.0)
    g = GridGeometry.projected(240, 10, 10)
    from skyshade.core.horizon.horizons import scene_statistics
    lo, hi, steep = scene_statistics(z, g)
    radius = automatic_radius(hi - lo, steep, 0.002)
    V0, _ = sky_radiance(z, g, 16)
    V1, _ = sky_radiance(z, g, 16, radius=radius)
    assert radius < 1200  # well inside the 2.4 km raster: the window is really used
    assert np.abs(V0 - V1).max() <= 0.002


def test_albedo_and_interreflection():
    V = np.array([0.2, 0.5, 1.0])
    assert np.allclose(apply_albedo(V, 0.5), 0.5 * V)
    rho = 0.6
    ir = apply_albedo(V, rho, True)
    assert np.allclose(ir, rho * V / (1 - rho * (1 - V)))
    assert np.all(ir >= rho * V) and ir[-1] == pytest.approx(rho)


def test_interreflection_keeps_nodata():
    """A nodata cell of the DEM (V NaN) or of ALBEDO_RASTER (rho NaN) stays nodata with
    interreflection (was 1.0: NaN failed the denominator's test and took its limit)."""
    V = np.array([np.nan, 0.5, 0.0, 0.5])
    rho = np.array([0.5, np.nan, 1.0, 0.5])
    out = apply_albedo(V, rho, True)
    assert np.isnan(out[:2]).all()
    assert out[2] == 1.0                       # rho = 1, V = 0: the limit, as before
    assert out[3] == pytest.approx(0.25 / 0.75)
    assert np.isnan(apply_albedo(V, rho, False)[:2]).all()


def test_sector_azimuths_are_centres():
    az = np.degrees(sector_azimuths(8))
    assert np.allclose(az, [22.5, 67.5, 112.5, 157.5, 202.5, 247.5, 292.5, 337.5])


@pytest.mark.parametrize("geographic", [False, True])
def test_core_crop_equals_whole_tile(geographic):
    """With a finite radius each direction sweeps only the core's cells and the terrain
    ahead of them (method §4.6): the core's horizons are those of the whole tile's sweep
    (the same global lines), for every octant, axis and diagonal, with nodata."""
    GN, GM = 90, 110
    z = fractal(GN, GM, seed=8)
    z[40:44, 50:57] = np.nan
    G = (GridGeometry.geographic(GN, 46.0, 0.001, 0.0008) if geographic
         else GridGeometry.projected(GN, 30.0, 20.0))
    r0, c0, n, m = 10, 15, 70, 80
    core = (17, 47, 21, 61)
    tile = z[r0:r0 + n, c0:c0 + m]
    g = G.rows(r0, r0 + n)
    rng = np.random.default_rng(3)
    phis = [0.0, math.pi / 4, math.pi / 2, math.pi, 1.25 * math.pi] + list(rng.uniform(0, 2 * math.pi, 10))
    for radius in (150.0, 400.0):
        whole = HorizonSweep(tile, g, (r0, c0), (GN, GM), radius)
        cropped = HorizonSweep(tile, g, (r0, c0), (GN, GM), radius, core=core)
        cut = (slice(core[0], core[1]), slice(core[2], core[3]))
        for phi in phis:
            a = whole.horizon_tan(phi)[cut]
            b = cropped.horizon_tan(phi)[cut]
            assert np.array_equal(np.isnan(a), np.isnan(b)), phi
            assert np.array_equal(np.isneginf(a), np.isneginf(b)), phi
            fin = np.isfinite(a)
            assert np.abs(a[fin] - b[fin]).max() <= 1e-12 * (1 + np.abs(a[fin]).max()), (radius, phi)


@pytest.mark.parametrize("radius_cells, cell", [(3.5, 10.0), (20.0, 10.0), (40.0, 2.0)])
def test_the_direct_march_is_the_exact_grid_line_search_within_the_radius(radius_cells, cell):
    """Method §4.9: a radius of at most DIRECT_MARCH_COLUMNS columns is searched by each
    cell's own ray over the grid-line crossings, exactly (no line blended): the tests'
    independent exact march (tests/reference.py) out to the same columns agrees to round-off,
    in every direction, at cells near the edge as well as inside."""
    import reference as ref
    from skyshade.core.horizon import direction as D
    n = 90
    z = fractal(n, n, seed=3, relief=40.0 * cell)
    g = GridGeometry.projected(n, cell, cell)
    radius = radius_cells * cell
    rng = np.random.default_rng(2)
    rr, cc = rng.integers(0, n, 150), rng.integers(0, n, 150)
    sweep = HorizonSweep(z, g, radius=radius)
    worst = 0.0
    for phi in (np.arange(16) + 0.5) * (2 * math.pi / 16):
        plan = D.plan_direction(phi, g, z.shape, radius=radius)
        assert 0 < plan.lines.window == plan.lines.near <= D.DIRECT_MARCH_COLUMNS
        h_ref = D.steps(plan.orientation, g, z.shape)[2]
        # the march reaches the crossings of its columns 1 .. window: to window column steps
        truth = ref.dense_horizons(z, g, rr, cc, phis=[phi], grid_lines_only=True,
                                   radius=plan.lines.window * h_ref * (1 + 1e-12))[:, 0]
        got = sweep.horizon_tan(phi)[rr, cc]
        assert np.array_equal(np.isinf(got), np.isinf(truth)), math.degrees(phi)
        both = np.isfinite(truth)
        worst = max(worst, float(np.max(np.abs(got[both] - truth[both]), initial=0.0)))
    assert worst <= 1e-9, worst


@pytest.mark.parametrize("sky", [None, "overcast;spot:315,45,50,1,rgb=1/0.9/0.7"])
def test_v_without_the_sky_view_factor_is_the_same_v(sky):
    """A run that writes no sky-view factor (skyshade:horizon's default) sums no sine and
    holds no accumulator for it: its V is the V of the run that does, bit for bit, under the
    uniform sky's closed form and under a coloured sky's tables; with radiance=False the
    sky-view factor alone is the same SVF."""
    z = fractal(40, 36, seed=5, relief=300.0)
    z[7, 9] = np.nan
    g = GridGeometry.projected(40, 10.0, -10.0)
    V, SVF = sky_radiance(z, g, 16, sky=sky)
    V_alone, none = sky_radiance(z, g, 16, sky=sky, sky_view=False)
    assert none is None and SVF is not None
    assert np.array_equal(V_alone, V, equal_nan=True)
    assert np.isnan(V_alone[..., 7, 9]).all()
    nothing, SVF_alone = sky_radiance(z, g, 16, sky=sky, radiance=False)
    assert nothing is None and np.array_equal(SVF_alone, SVF, equal_nan=True)
    sweep = HorizonSweep(z, g)
    sweep.start_sums(radiance=True, sky_view=False)
    assert sweep.SV.nbytes == 0
    # the kernels test no bounds: a sum into the array not made is refused
    with pytest.raises(ValueError, match="without the sky-view factor"):
        sweep.add_sky_view_from_tan(sweep.horizon_tan(0.3), 0.5)
    sweep.start_sums(radiance=False, sky_view=True)
    with pytest.raises(ValueError, match="without V"):
        sweep.add_radiance_from_tan(sweep.horizon_tan(0.3), 0.3, 0.5)
