"""Failure regimes: every bad input answered, and what each algorithm does where methods fail.

Every case runs the algorithms through ``processing.run`` (``checkParameterValues`` included)
and asserts a specific outcome: a value (closed form or exact identity), a bound, or an error
message that names the parameter, says what was wrong and what to do.  The figures measured
when this was written (QGIS 3.22, GDAL 3.6.2, 2 cores) are in the docstrings; help/
failure-regimes.html and README.md ("Where methods fail") tabulate them.

``assert_sane`` is the common bar for every run: the output keeps the grid, NaN (nodata)
exactly where the input is nodata, finite elsewhere, and within [0, 1].

Behaviours decided here (documented in help/failure-regimes.html):
* tiny rasters (1 x 1 and up) run; a single valid cell is an open plain (V = 1);
* an all-nodata band is refused naming INPUT; NaN and +-inf heights are nodata;
* a nodata value that also occurs as a real height is necessarily nodata (GDAL cannot tell
  them apart): those cells come out nodata;
* rotated, sheared, south-up or east-to-west grids are refused in checkParameterValues
  naming INPUT; a raster without georeferencing runs on 1 m cells with a warning, one
  without CRS with a warning (cell sizes in metres);
* geographic rasters: the antimeridian needs nothing (north-up grid, metric spacing per
  row); a raster reaching a pole (dx < 1e-3 dy) is refused naming INPUT;
* Z_FACTOR <= 0 or not finite refused; 1e4 runs and stays in [0, 1];
* SECTORS outside 4..1024 refused; any count in range runs, odd ones included;
* SAMPLES must be (m - 1)^2, m even (9 runs though not in Table 1);
* RADIUS < 0 refused, 0 automatic, beyond the raster = the whole raster;
* BAND out of range refused listing the valid bands; OUTPUT in a missing folder, under a
  file, on a folder, or on the input itself refused naming OUTPUT.
"""
import math

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException, QgsProcessingFeedback

import reference as ref
import synthetic as S
from mh_helpers import read
from skyshade.core.hillshade.gdal_hillshade import QUANTUM
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import sky_radiance
from skyshade.core.horizon.refine import sweep_needs
from skyshade.core.sky.sky_weights import sky_samples_for_count
from feedbacks import LogFeedback

gdal.UseExceptions()
pytestmark = pytest.mark.usefixtures("skyshade_provider")

#: every terrain algorithm with the cheapest settings that still exercise it
ALGS = {"horizon": {}, "multihillshade": {"SAMPLES": 25}, "pointshade": {}}


def mh_bound(n, slope_quadrature=True):
    """How far multi-hillshade may sit from a plane's closed form with n sources:
    the ~0.65/N discretisation (test_sky_weights) plus GDAL's Byte rounding."""
    s = sky_samples_for_count(n)
    return (0.65 / n if slope_quadrature else 0.0) + QUANTUM / s.plain_response() + 1e-6


def tif(path, z, dx=10.0, dy=None, epsg=32611, origin=(400000.0, 3800000.0), nodata=-9999.0,
        dtype=gdal.GDT_Float32, gt=None, bands=None):
    """A GeoTIFF of z (raw values written as given; NaN kept); epsg None = no CRS;
    gt overrides the north-up geotransform; gt == () writes none at all."""
    z = np.asarray(z, dtype=np.float64)
    layers = [z] if bands is None else bands
    rows, cols = layers[0].shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, len(layers), dtype)
    dy = dx if dy is None else dy
    if gt != ():
        ds.SetGeoTransform(gt or (origin[0], dx, 0.0, origin[1], 0.0, -dy))
    if epsg:
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(epsg)
        ds.SetProjection(srs.ExportToWkt())
    for i, a in enumerate(layers):
        b = ds.GetRasterBand(i + 1)
        if nodata is not None:
            b.SetNoDataValue(nodata)
        b.WriteArray(a)
    ds.FlushCache()
    ds = None
    return str(path)


def run(alg, path, out, **params):
    """processing.run('skyshade:<alg>'); returns (V with NaN at nodata, log)."""
    import processing

    p = {"INPUT": str(path), "BAND": 1, "OUTPUT": str(out)}
    p.update(ALGS[alg])
    p.update(params)
    fb = LogFeedback()
    res = processing.run(f"skyshade:{alg}", p, feedback=fb)
    return read(res["OUTPUT"]), fb


def refused(alg, path, out, **params):
    """The message of the QgsProcessingException a run raises; nothing is written."""
    import processing

    p = {"INPUT": str(path), "BAND": 1, "OUTPUT": str(out)}
    p.update(ALGS[alg])
    p.update(params)
    existed = _exists(out)
    with pytest.raises(QgsProcessingException) as exc:
        processing.run(f"skyshade:{alg}", p, feedback=LogFeedback())
    if not existed:
        assert not _exists(out), "a refused run wrote its output"
    return str(exc.value)


def _exists(path):
    import os
    return os.path.exists(str(path))


def assert_sane(V, z):
    """The grid kept; NaN exactly at nodata; finite and within [0, 1] elsewhere."""
    z = np.asarray(z, dtype=np.float64)
    assert V.shape == z.shape
    known = np.isfinite(z)
    assert np.array_equal(np.isnan(V), ~known), "nodata not kept cell for cell"
    assert np.all(np.isfinite(V[known]))
    if known.any():
        assert V[known].min() >= 0.0 and V[known].max() <= 1.0, (V[known].min(), V[known].max())


def plane(rows, cols, p, q, dx=10.0, dy=None, base=100.0):
    """Heights of the plane z = base + p x + q y (x east, y north, row 0 north)."""
    dy = dx if dy is None else dy
    r, c = np.mgrid[0:rows, 0:cols].astype(np.float64)
    return base + p * c * dx - q * r * dy


def plane_expected(alg, p, q, azimuth=315.0, altitude=45.0):
    """(value, tolerance) of an open plane of gradient (p, q) for each algorithm."""
    slope = math.atan(math.hypot(p, q))
    if alg == "horizon":
        return S.v_plane(slope), 1e-6
    if alg == "multihillshade":
        return S.v_plane(slope), mh_bound(ALGS[alg]["SAMPLES"], slope > 0)
    phi, th = math.radians(azimuth), math.radians(altitude)
    cg = (math.sin(th) - (p * math.sin(phi) + q * math.cos(phi)) * math.cos(th)) \
        / math.sqrt(1 + p * p + q * q)
    return max(0.0, cg), QUANTUM + 1e-6


# -- tiny rasters, single cells, nodata ------------------------------------------------------


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("shape", [(1, 1), (2, 2), (3, 3), (1, 7), (7, 1)])
def test_tiny_rasters_run_and_give_the_plane(tmp_path, alg, shape):
    """1 x 1 up to 3 x 3 run; Horn's extrapolated edges make a tiny plane exact (horizon
    1e-6, multi-hillshade within its 1/N + Byte bound, point shade within a Byte)."""
    p, q = (0.0, 0.0) if shape == (1, 1) else (0.1, -0.2)
    if 1 in shape and shape != (1, 1):
        p, q = (0.1, 0.0) if shape[0] == 1 else (0.0, -0.2)  # a row sees only east-west
    z = plane(*shape, p, q)
    V, _ = run(alg, tif(tmp_path / "z.tif", z), tmp_path / "v.tif")
    assert_sane(V, z)
    expected, tol = plane_expected(alg, p, q)
    assert np.abs(V - expected).max() <= tol, (V, expected)


@pytest.mark.parametrize("alg", ALGS)
def test_single_valid_cell_is_an_open_plain(tmp_path, alg):
    z = np.full((5, 5), np.nan)
    z[2, 2] = 7.0
    V, _ = run(alg, tif(tmp_path / "z.tif", z), tmp_path / "v.tif")
    assert_sane(V, z)
    expected, tol = plane_expected(alg, 0.0, 0.0)
    assert abs(V[2, 2] - expected) <= (1e-12 if alg == "horizon" else tol)


@pytest.mark.parametrize("alg", ALGS)
def test_all_nodata_is_refused_naming_input(tmp_path, alg):
    msg = refused(alg, tif(tmp_path / "z.tif", np.full((4, 4), -9999.0)), tmp_path / "v.tif")
    assert "INPUT: the band holds no valid height (all nodata)" in msg
    assert "Choose another band or fix the raster's nodata value" in msg


@pytest.mark.parametrize("alg", ALGS)
def test_nan_and_inf_heights_are_nodata(tmp_path, alg):
    """NaN, +inf, -inf and the nodata value all come out nodata; a neighbouring cell of a
    plane keeps the plane's value (Horn extrapolates across them)."""
    z = plane(9, 9, 0.05, 0.1)
    raw = z.copy()
    raw[1, 1], raw[4, 4], raw[7, 2], raw[2, 6] = np.nan, np.inf, -np.inf, -9999.0
    V, _ = run(alg, tif(tmp_path / "z.tif", raw), tmp_path / "v.tif")
    known = z.copy()
    known[[1, 4, 7, 2], [1, 4, 2, 6]] = np.nan
    assert_sane(V, known)
    expected, tol = plane_expected(alg, 0.05, 0.1)
    err = np.abs(V - expected)
    if alg == "horizon":
        # horizons bridge the gaps with the nearest known height, a step of one cell's rise
        # (0.5 m here): measured 2.5e-3 next to a gap, brighter or darker than the plane
        tol = 3e-3
    # Horn's extrapolation is not plane-exact where both neighbours along an axis are
    # unknown (raster edge + gap: cells (0, 1), (1, 0), (8, 2)): the gradient along that
    # axis halves (reported to the core; point shade measured 0.027 off there)
    both = np.zeros_like(z, dtype=bool)
    both[[0, 1, 8], [1, 0, 2]] = True
    assert err[np.isfinite(known) & ~both].max() <= tol
    assert err[both].max() <= 0.03


@pytest.mark.parametrize("alg", ALGS)
def test_nodata_holes_and_islands_on_a_plane(tmp_path, alg):
    """A 20 deg plane with holes, and an island of it in nodata: nodata kept cell for cell.
    Horizon error: up to 4.9e-3 next to a hole (the sweep takes the nearest known height
    across it, a step of one cell's rise), 6.5e-5 five cells away; point shade exact."""
    case = S.tilted_plane(20, 30, n=41, dx=2.0)
    holes = case.z.copy()
    holes[10:14, 12:20] = np.nan
    holes[30, 30] = np.nan
    island = np.full_like(case.z, np.nan)
    island[15:26, 15:26] = case.z[15:26, 15:26]
    p, q = case.info["p"], case.info["q"]
    expected, tol = plane_expected(alg, p, q)
    for name, z in (("holes", holes), ("island", island)):
        V, _ = run(alg, tif(tmp_path / f"{name}.tif", z, dx=2.0), tmp_path / f"{name}_v.tif")
        assert_sane(V, z)
        err = np.abs(V - expected)[np.isfinite(z)]
        if alg == "horizon":
            assert err.max() < 6e-3, (name, err.max())
            assert err.max() > 1e-4  # the documented step, measured 4.9e-3 / 3.8e-3
        else:
            assert err.max() <= tol + (2e-3 if alg == "multihillshade" else 0.0), (name, err.max())


@pytest.mark.parametrize("alg", ALGS)
def test_nodata_value_that_is_also_a_real_height_is_nodata(tmp_path, alg):
    """An Int16 DEM with nodata 0 whose coast really is at 0 m: every 0 cell is nodata
    (GDAL cannot tell them apart), the rest is computed; the log cannot warn, so the help
    says it: choose a nodata value outside the heights."""
    z = np.tile(np.arange(0, 12, dtype=np.float64), (10, 1))  # 0 m on the west column
    path = tif(tmp_path / "z.tif", z, dx=30.0, nodata=0.0, dtype=gdal.GDT_Int16)
    V, _ = run(alg, path, tmp_path / "v.tif")
    known = np.where(z == 0.0, np.nan, z)
    assert_sane(V, known)
    assert np.isnan(V[:, 0]).all() and np.isfinite(V[:, 1:]).all()


# -- flat, quantised and noisy terrain -------------------------------------------------------


@pytest.mark.parametrize("alg", ALGS)
def test_constant_dem(tmp_path, alg):
    """Horizon 1 exactly; multi-hillshade 1 within a Byte (clipped to 1 at most); point
    shade sin(altitude) within a Byte."""
    z = np.full((12, 15), 1234.5)
    V, fb = run(alg, tif(tmp_path / "z.tif", z), tmp_path / "v.tif")
    assert_sane(V, z)
    expected, tol = plane_expected(alg, 0.0, 0.0)
    assert np.abs(V - expected).max() <= (0.0 if alg == "horizon" else tol)
    if alg == "multihillshade":
        assert "flat: nothing can cast a shadow" in fb.text


@pytest.mark.parametrize("alg", ALGS)
def test_nearly_flat_dem(tmp_path, alg):
    """Millimetre ripples on 1000 m heights (float32 keeps 6e-5 m): V within 1e-4 of the
    plain for the horizon technique, within the Byte bound for the others."""
    rng = np.random.default_rng(4)
    z = 1000.0 + rng.uniform(0, 1e-3, size=(20, 20))
    V, _ = run(alg, tif(tmp_path / "z.tif", z), tmp_path / "v.tif")
    assert_sane(V, z)
    expected, tol = plane_expected(alg, 0.0, 0.0)
    assert np.abs(V - expected).max() <= (1e-4 if alg == "horizon" else tol + 1e-4)


@pytest.mark.parametrize("alg, quantum, mean_lo, mean_hi, worst", [
    ("horizon", 1.0, -0.045, -0.025, 0.11),          # measured mean -0.036, max 0.097
    ("horizon", 0.1, -0.002, 0.0005, 0.004),          # measured -0.0003, 0.0021
    ("multihillshade", 1.0, -0.050, -0.025, 0.11),    # 121 sources: -0.039, 0.090
    ("multihillshade", 0.1, -0.008, 0.0, 0.009),      # -0.0046, 0.0060
])
def test_integer_quantised_dem_terraces(tmp_path, alg, quantum, mean_lo, mean_hi, worst):
    """A 10 deg plane on 1 m cells rounded to whole metres (treads and 1 m risers): the
    risers darken V by 0.035 on average, up to 0.09 (about 23 grey levels); rounded to
    0.1 m the error is back at the grey-level scale."""
    case = S.tilted_plane(10, 0, n=121, dx=1.0)
    z = np.round(case.z / quantum) * quantum
    extra = {"SAMPLES": 121} if alg == "multihillshade" else {}
    V, _ = run(alg, tif(tmp_path / "z.tif", z, dx=1.0), tmp_path / "v.tif", **extra)
    assert_sane(V, z)
    inner = V[10:-10, 10:-10] - S.v_plane(math.radians(10))
    print(f"\n{alg} terraces of {quantum} m: mean {inner.mean():+.4f}, "
          f"max |err| {np.abs(inner).max():.4f}")
    assert mean_lo <= inner.mean() <= mean_hi
    assert np.abs(inner).max() <= worst


@pytest.mark.parametrize("sigma, lo, hi", [(0.05, -0.004, 0.0), (0.15, -0.02, -0.008),
                                           (0.5, -0.14, -0.10)])
def test_lidar_noise_darkens(tmp_path, sigma, lo, hi):
    """Gaussian noise on a 10 deg plane (1 m cells): roughness hides sky, V falls by
    0.0014 / 0.014 / 0.118 on average at sigma 0.05 / 0.15 / 0.5 m (horizon technique;
    multi-hillshade at 121 sources agrees within 0.005)."""
    case = S.tilted_plane(10, 0, n=121, dx=1.0)
    z = case.z + np.random.default_rng(0).normal(scale=sigma, size=case.z.shape)
    path = tif(tmp_path / "z.tif", z, dx=1.0)
    V, _ = run("horizon", path, tmp_path / "v.tif")
    Vm, _ = run("multihillshade", path, tmp_path / "m.tif", SAMPLES=121)
    assert_sane(V, z)
    assert_sane(Vm, z)
    bias = float(V[10:-10, 10:-10].mean() - S.v_plane(math.radians(10)))
    bias_m = float(Vm[10:-10, 10:-10].mean() - S.v_plane(math.radians(10)))
    print(f"\nnoise sigma {sigma} m: mean V - plane {bias:+.4f} (multi-hillshade {bias_m:+.4f})")
    assert lo <= bias <= hi
    assert abs(bias_m - bias) < 0.008


# -- walls, masts, canyons ---------------------------------------------------------------------


def test_vertical_wall_closed_form(tmp_path):
    """A 100 m wall on 1 m cells (a one-cell ramp of 89.4 deg).  The horizon technique at
    32 sectors: 8.8e-3 below the 2-D closed form (method.html §9.6) at the foot of the wall,
    1e-4 thirty cells away: that is the 32-point azimuth quadrature of a horizon that rises
    to 89 deg over a narrow range of azimuths (the exact horizons at the same 32 azimuths
    give the same, tests/reference.py; it falls as Ns^-2, test_convergence.py).
    Multi-hillshade at 121 sources: 0.058 too bright at the foot (the zenith blind spot:
    horizons above 75 deg).  Point shade: the foot lies in the wall's cast shadow."""
    case = S.extruded_profile(np.r_[np.zeros(30), np.full(12, 100.0)], cell=1.0)
    path = tif(tmp_path / "wall.tif", case.z, dx=1.0)
    rows, cols, exp = (np.array(v) for v in zip(*case.points))
    V, _ = run("horizon", path, tmp_path / "h.tif", SECTORS=32)
    assert_sane(V, case.z)
    err = np.abs(V[rows, cols] - exp)
    Vm, _ = run("multihillshade", path, tmp_path / "m.tif", SAMPLES=121)
    assert_sane(Vm, case.z)
    err_m = np.abs(Vm[rows, cols] - exp)
    Vp, _ = run("pointshade", path, tmp_path / "p.tif", AZIMUTH=90.0, ALTITUDE=30.0)
    assert_sane(Vp, case.z)
    sub = slice(None, None, 5)  # one of the 5 along-axis repeats of every profile point
    # the core's rays: 32 sectors, times a wall scene's rays a sector (method.html §4.8)
    n_az = 32 * sweep_needs(case.z, case.geometry)[1]
    Vr, _ = ref.dense_radiance(case.z, case.geometry, rows[sub], cols[sub], n_az=n_az)
    print(f"\nwall: horizon max |err| {err.max():.2e} (exact horizons at the same azimuths "
          f"{np.abs(Vr - exp[sub]).max():.2e}), multi-hillshade 121 {err_m.max():.4f}")
    assert np.abs(V[rows[sub], cols[sub]] - Vr).max() < 3e-4  # the sweep is exact
    assert err.max() < 0.01   # 8.8e-3 at one ray a sector, 1.7e-3 at the wall's 3 (§4.8)
    assert 0.04 < err_m.max() < 0.07
    # the foot of the wall lies in the wall's shadow for a low eastern sun
    foot = (case.z.shape[0] // 2, 25)
    assert Vp[foot] == pytest.approx(0.8 * math.sin(math.radians(30)), abs=QUANTUM + 1e-6)


def test_one_cell_mast_breaks_into_spokes():
    """method.html §5: a one-cell mast is seen from every cell only near it; farther out the
    rays pass beside it and it shows as spokes, one a ray ("stars").  Measured: seen
    from every cell out to FULL[Ns] cells, of the order of 0.5 / tan(pi / rays) (3.8, 7.6
    and 15.3 cells at 8, 16, 32 sectors of 3 rays each: a mast is a wall, method.html §4.8); at 4 x that distance only a fraction of the
    cells see it (printed)."""
    n, c = 161, 80
    z = np.zeros((n, n))
    z[c, c] = 100.0
    g = GridGeometry.projected(n, 1.0, 1.0)
    rr, cc = np.mgrid[0:n, 0:n]
    dist = np.hypot(rr - c, cc - c)
    for ns in (8, 16, 32):   # 24, 48, 96 rays: 4 x d* stays inside the raster
        V, svf = sky_radiance(z, g, ns)
        assert np.all((V >= 0) & (V <= 1))
        seen = svf < 1 - 1e-12
        rays = ns * sweep_needs(z, g)[1]   # a mast is a wall: 3 rays a sector (method §4.8)
        d_star = 0.5 / math.tan(math.pi / rays)
        full = max(d for d in range(1, 79) if seen[np.abs(dist - d) < 0.5].all())
        far = seen[np.abs(dist - round(4 * d_star)) < 0.5].mean()
        print(f"\n{ns} sectors: 0.5/tan(pi/Ns) = {d_star:.1f} cells, mast seen from every "
              f"cell out to {full}, at {round(4 * d_star)} cells by {100 * far:.0f} %")
        assert 0.7 * d_star <= full <= 2.6 * d_star
        assert 0.1 < far < 0.8


def test_urban_canyon_deeper_than_the_zenith_cap(tmp_path):
    """A street canyon 40 m deep, 10 m wide (H/W = 4, horizons up to 83 deg).  Horizon
    technique at 32 sectors: 5.1e-3 to 8.2e-3 below Oke's closed form on the floor, of
    which all but 6e-4 is the 32-azimuth quadrature (exact horizons at the same azimuths:
    4.5e-3 to 6.9e-3).  Multi-hillshade cannot shadow its zenith source, so at 121
    sources (cap above 75 deg) the floor comes out 0.037 to 0.052 too bright, under the
    pit's bound 2 (1 - cos 15 deg) = 0.068 (method.html §7) here; that is not a bound for
    canyons along a source azimuth (their axis sources stay lit: +0.079 at H = 300 m, floor
    30 m, tests/test_help_numbers.py)."""
    case = S.canyon(H=40.0, n_floor=9, cell=1.0)
    path = tif(tmp_path / "canyon.tif", case.z, dx=1.0)
    rows, cols, exp = (np.array(v) for v in zip(*case.points))
    floor = np.array([case.z[r, c] == 0.0 for r, c in zip(rows, cols)])
    V, _ = run("horizon", path, tmp_path / "h.tif", SECTORS=32)
    assert_sane(V, case.z)
    err = V[rows, cols] - exp
    Vm, _ = run("multihillshade", path, tmp_path / "m.tif", SAMPLES=121)
    assert_sane(Vm, case.z)
    excess = (Vm[rows, cols] - exp)[floor]
    s = sky_samples_for_count(121)
    bound = 2 * (1 - math.cos(s.spacing))
    sub = slice(None, None, 5)
    # the core's rays: 32 sectors, times a wall scene's rays a sector (method.html §4.8)
    n_az = 32 * sweep_needs(case.z, case.geometry)[1]
    Vr, _ = ref.dense_radiance(case.z, case.geometry, rows[sub], cols[sub], n_az=n_az)
    print(f"\ncanyon H/W=4: horizon max |err| {np.abs(err).max():.2e} (exact horizons at "
          f"the same azimuths {np.abs(Vr - exp[sub]).max():.2e}); multi-hillshade 121 "
          f"floor excess {excess.min():.4f}..{excess.max():.4f} (bound {bound:.4f})")
    assert np.abs(V[rows[sub], cols[sub]] - Vr).max() < 1e-3
    assert np.abs(err).max() < 0.01
    assert 0.4 * bound < excess.min() and excess.max() <= bound


# -- geography and georeferencing ---------------------------------------------------------------


@pytest.mark.parametrize("alg", ALGS)
def test_near_the_pole_runs_and_reaching_it_is_refused(tmp_path, alg):
    """89.0-89.8 N, 0.05 x 0.01 deg cells (east-west 3.9 km shrinking to 0.8 km, north-south
    1.1 km): runs, and a north-south plane keeps its closed form within 8.2e-4 (horizon;
    the sweep lines are straight in index space with the central row's dx, so where dx
    changes 5-fold their metric azimuth drifts); a raster reaching 90 N is refused."""
    nrows, ncols, dlat = 80, 40, 0.01
    g = GridGeometry.geographic(nrows, 89.8, 0.05, dlat)
    z = np.repeat((500.0 + np.arange(nrows) * g.dy * math.tan(math.radians(10)))[:, None],
                  ncols, axis=1)  # rising southwards: facing north, 10 deg
    path = tif(tmp_path / "np.tif", z, epsg=4326, dx=0.05, dy=dlat, origin=(10.0, 89.8))
    V, _ = run(alg, path, tmp_path / "v.tif")
    assert_sane(V, z)
    if alg != "pointshade":
        expected, tol = plane_expected(alg, 0.0, -math.tan(math.radians(10)))
        assert np.abs(V - expected).max() <= max(tol, 1e-3)
    pole = tif(tmp_path / "pole.tif", z, epsg=4326, dx=0.05, dy=dlat, origin=(10.0, 90.0))
    msg = refused(alg, pole, tmp_path / "x.tif")
    assert "INPUT: the raster reaches a pole" in msg and "polar projection" in msg
    beyond = tif(tmp_path / "beyond.tif", z, epsg=4326, dx=0.05, dy=dlat, origin=(10.0, 90.5))
    assert "INPUT: latitudes beyond +-90 degrees" in refused(alg, beyond, tmp_path / "x.tif")


@pytest.mark.parametrize("alg", ALGS)
def test_across_the_antimeridian_is_like_anywhere_else(tmp_path, alg):
    """A north-up grid from 179.8 E to 180.2 E (longitudes past 180) gives exactly what
    the same grid at 10 E gives: only the spacing matters."""
    z = S.fractal_dem(40, 40, relief=400.0, seed=3)[0]
    a, _ = run(alg, tif(tmp_path / "a.tif", z, epsg=4326, dx=0.01, origin=(179.8, 45.0)),
               tmp_path / "va.tif")
    b, _ = run(alg, tif(tmp_path / "b.tif", z, epsg=4326, dx=0.01, origin=(10.0, 45.0)),
               tmp_path / "vb.tif")
    assert_sane(a, z)
    assert np.array_equal(a, b)


@pytest.mark.parametrize("alg", ALGS)
def test_non_square_pixels(tmp_path, alg):
    """10 m x 25 m cells: a plane keeps its closed form (horizon 1e-6)."""
    p, q = 0.2, -0.1
    z = plane(30, 20, p, q, dx=10.0, dy=25.0)
    V, _ = run(alg, tif(tmp_path / "z.tif", z, dx=10.0, dy=25.0), tmp_path / "v.tif")
    assert_sane(V, z)
    expected, tol = plane_expected(alg, p, q)
    assert np.abs(V - expected).max() <= tol


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("gt, problem", [
    ((0.0, 10.0, 2.0, 0.0, 2.0, -10.0), "the raster has a rotated or sheared geotransform"),
    ((0.0, 10.0, 0.0, 0.0, 1.5, -10.0), "the raster has a rotated or sheared geotransform"),
    ((0.0, 10.0, 0.0, 0.0, 0.0, 10.0), "the raster is south-up (positive pixel height)"),
    ((300.0, -10.0, 0.0, 0.0, 0.0, -10.0), "the raster runs east to west (negative pixel width)"),
])
def test_rotated_sheared_or_flipped_grid_is_refused(tmp_path, alg, gt, problem):
    z = S.fractal_dem(12, 12, relief=50.0)[0]
    msg = refused(alg, tif(tmp_path / "z.tif", z, gt=gt), tmp_path / "v.tif")
    assert f"INPUT: {problem}" in msg
    assert "Warp it to a north-up grid first" in msg


@pytest.mark.parametrize("alg", ALGS)
def test_no_crs_warns_and_takes_metres(tmp_path, alg):
    z = S.fractal_dem(20, 20, relief=80.0, seed=1)[0]
    V, fb = run(alg, tif(tmp_path / "z.tif", z, epsg=None), tmp_path / "v.tif")
    assert "WARNING INPUT: the layer has no CRS; cell sizes are taken as metres." in fb.text
    Vm, fbm = run(alg, tif(tmp_path / "m.tif", z), tmp_path / "vm.tif")
    assert "WARNING" not in fbm.text
    assert_sane(V, z)
    assert np.array_equal(V, Vm)


@pytest.mark.parametrize("alg", ALGS)
def test_no_georeferencing_at_all_runs_on_unit_cells(tmp_path, alg):
    """No geotransform (GDAL reports (0, 1, 0, 0, 0, 1), which reads as south-up): taken
    as QGIS shows it, row 0 on top, 1 m cells, with a warning."""
    z = S.fractal_dem(15, 15, relief=10.0, seed=2)[0]
    V, fb = run(alg, tif(tmp_path / "z.tif", z, epsg=None, gt=()), tmp_path / "v.tif")
    assert "WARNING INPUT: the raster has no georeferencing; cells are taken as 1 m" in fb.text
    ref, _ = run(alg, tif(tmp_path / "m.tif", z, epsg=None, dx=1.0), tmp_path / "vm.tif")
    assert_sane(V, z)
    assert np.array_equal(V, ref)


# -- parameters ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dem(tmp_path_factory):
    z = S.fractal_dem(24, 28, relief=150.0, cell=10.0, seed=5)[0]
    return tif(tmp_path_factory.mktemp("dem") / "dem.tif", z), z


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), float("inf")])
def test_z_factor_zero_negative_or_not_finite_is_refused(tmp_path, dem, alg, value):
    msg = refused(alg, dem[0], tmp_path / "v.tif", Z_FACTOR=value)
    assert f"Z_FACTOR: {value} is not a usable vertical exaggeration" in msg
    assert "Give a positive number" in msg


@pytest.mark.parametrize("alg", ALGS)
def test_z_factor_1e4_runs_in_range(tmp_path, alg):
    """Centimetre relief x 1e4 = metres: the same output as the heights multiplied first."""
    z = S.fractal_dem(24, 28, relief=0.015, cell=10.0, seed=5)[0] - 100.0  # float32-exact
    V, _ = run(alg, tif(tmp_path / "z.tif", z), tmp_path / "v.tif", Z_FACTOR=1e4)
    assert_sane(V, z)
    ref, _ = run(alg, tif(tmp_path / "r.tif", z * 1e4), tmp_path / "r_v.tif")
    assert np.abs(V - ref).max() < (1e-5 if alg == "horizon" else 2 * QUANTUM / 0.45)
    assert V.min() < 0.9  # the exaggeration is applied


@pytest.mark.parametrize("sectors", [1, 2, 3, 0, -4, 1025])
def test_sectors_outside_4_to_1024_are_refused(tmp_path, dem, sectors):
    msg = refused("horizon", dem[0], tmp_path / "v.tif", SECTORS=sectors)
    assert f"SECTORS: {sectors} sectors is outside 4..1024" in msg
    assert "Use 48 for general work" in msg


# 1024 sectors (the upper bound) sweeps 1024 times: 10-20 s of CPU, so it runs in make test-slow
@pytest.mark.parametrize("sectors", [4, 5, 7, 33, pytest.param(1024, marks=pytest.mark.slow)])
def test_sectors_odd_and_extreme_run(tmp_path, dem, sectors):
    """Any count in 4..1024 runs; on an open plane (slope 21.3 deg) the error is the
    azimuth quadrature's alone: 3.7e-4 at 4 sectors, 6.5e-4 at 5, 5.6e-4 at 7, 4.1e-6 at
    33, 1e-14 at 1024 (multiples of 8 are exact on planes; test_convergence.py)."""
    _, z = dem
    V, _ = run("horizon", dem[0], tmp_path / "v.tif", SECTORS=sectors)
    assert_sane(V, z)
    p, q = 0.3, 0.25
    zp = plane(20, 20, p, q)
    Vp, _ = run("horizon", tif(tmp_path / "p.tif", zp), tmp_path / "vp.tif", SECTORS=sectors)
    expected, _ = plane_expected("horizon", p, q)
    tol = {4: 5e-4, 5: 8e-4, 7: 7e-4, 33: 6e-6}.get(sectors, 1e-6)
    assert np.abs(Vp - expected).max() <= tol


@pytest.mark.parametrize("samples", [0, 1, 16, 24, 100, 120, 10000])
def test_samples_not_laid_out_evenly_are_refused(tmp_path, dem, samples):
    msg = refused("multihillshade", dem[0], tmp_path / "v.tif", SAMPLES=samples)
    assert f"SAMPLES: {samples} sources cannot be spread evenly over the sky" in msg
    assert "25, 49, 81, 121, 225, 529 (the paper's Table 1" in msg


def test_samples_9_runs_though_not_in_table_1(tmp_path, dem):
    """m = 4: one ring at 22.5 deg plus the zenith; an open plain is 1 within a Byte."""
    V, fb = run("multihillshade", dem[0], tmp_path / "v.tif", SAMPLES=9)
    assert_sane(V, dem[1])
    assert "9 point sources" in fb.text
    Vf, _ = run("multihillshade", tif(tmp_path / "f.tif", np.full((6, 6), 5.0)),
                tmp_path / "vf.tif", SAMPLES=9)
    assert np.abs(Vf - 1.0).max() <= mh_bound(9, False)


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("radius", [-1.0, -1e9])
def test_negative_radius_is_refused(tmp_path, dem, alg, radius):
    msg = refused(alg, dem[0], tmp_path / "v.tif", RADIUS=radius)
    assert f"RADIUS: {radius} m is negative" in msg
    assert "Give 0 for the automatic radius" in msg


@pytest.mark.parametrize("alg", ALGS)
def test_radius_zero_automatic_and_larger_than_the_raster(tmp_path, dem, alg):
    """0 = automatic; a radius beyond the raster searches it all, the same as any other
    radius beyond it (and, for the shadow searches, the same as automatic: exact)."""
    path, z = dem
    extra = {"SHADOW_DARKENING": 1.0} if alg == "pointshade" else {}
    auto, fba = run(alg, path, tmp_path / "a.tif", RADIUS=0.0, **extra)
    big, fbb = run(alg, path, tmp_path / "b.tif", RADIUS=1e5, **extra)
    huge, _ = run(alg, path, tmp_path / "c.tif", RADIUS=1e12, **extra)
    assert_sane(auto, z)
    assert np.array_equal(big, huge)
    assert "whole raster" in fbb.text
    if alg == "horizon":
        assert "automatic: relief" in fba.text
        assert np.abs(auto - big).max() <= 0.002  # the tolerance of the automatic radius
    else:
        assert np.array_equal(auto, big)


def test_an_automatic_radius_on_one_tile_searches_the_whole_raster(tmp_path):
    """An automatic radius shorter than the raster (2.8 km of 4.2 km) but past the direct
    march's reach (198 columns on the diagonals) is searched whole on a run of one tile
    (method §5): V is that of a RADIUS beyond the raster, bit for bit, and the log says so."""
    z = S.spectral_fractal(300, 300, seed=4, relief=60.0)
    path = tif(tmp_path / "dem.tif", z)
    auto, fba = run("horizon", path, tmp_path / "a.tif", RADIUS=0.0)
    whole, fbw = run("horizon", path, tmp_path / "w.tif", RADIUS=1e5)
    assert "One tile: the whole raster is searched, not only the automatic radius of 2,80" \
        in fba.text and "One tile" not in fbw.text
    assert np.array_equal(auto, whole)
    cut, _ = run("horizon", path, tmp_path / "c.tif", RADIUS=2802.0)   # RADIUS is a cut
    assert 0 < np.abs(cut - whole).max() <= 0.002


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("band", [0, 3, 99])
def test_band_out_of_range_is_refused(tmp_path, alg, band):
    z = S.fractal_dem(10, 10, relief=30.0)[0]
    path = tif(tmp_path / "two.tif", z, bands=[z, z[::-1].copy()])
    msg = refused(alg, path, tmp_path / "v.tif", BAND=band)
    assert f"BAND: band {band} does not exist; the layer has 2 band(s). Choose a band " \
           "from 1 to 2." in msg
    V2, _ = run(alg, path, tmp_path / "v2.tif", BAND=2)
    # band 2 is band 1 mirrored north-south: a light from 315 deg becomes one from 225
    V1, _ = run(alg, path, tmp_path / "v1.tif", BAND=1,
                **({"AZIMUTH": 225.0} if alg == "pointshade" else {}))
    assert_sane(V2, z)
    assert np.allclose(V2, V1[::-1], atol=1e-5 if alg == "horizon" else 0.01)


@pytest.mark.parametrize("alg", ALGS)
def test_unwritable_or_same_as_input_output_is_refused(tmp_path, dem, alg):
    import hashlib
    import os

    path, _ = dem
    before = hashlib.sha256(open(path, "rb").read()).hexdigest()
    msg = refused(alg, path, path)
    assert "OUTPUT: the output path is the input raster itself" in msg
    assert "SkyShade never modifies its input" in msg
    assert hashlib.sha256(open(path, "rb").read()).hexdigest() == before
    missing = tmp_path / "no" / "such" / "folder" / "v.tif"
    msg = refused(alg, path, missing)
    assert f"OUTPUT: the folder '{missing.parent}' does not exist" in msg
    blocker = tmp_path / "file.tif"
    blocker.write_bytes(b"not a folder")
    msg = refused(alg, path, blocker / "x.tif")
    assert f"OUTPUT: the folder '{blocker}' is a file, not a folder" in msg
    folder = tmp_path / "a_folder"
    os.mkdir(folder)
    msg = refused(alg, path, folder)
    assert "OUTPUT:" in msg and "is a folder. Give a file name" in msg


@pytest.mark.parametrize("alg, params, expected", [
    ("horizon", {"TILE_SIZE": -1}, "TILE_SIZE: -1 is out of range. Give a value of at least 0"),
    ("horizon", {"TOLERANCE": 0.0}, "TOLERANCE: 0 is out of range. Give a value from 1e-05 to 0.1"),
    ("horizon", {"SECTOR_VALUE": 7}, "SECTOR_VALUE: '7' is not one of the choices. Give the "
                                     "index of one: 0 = Centre ray"),
    ("horizon", {"ALBEDO": 1.5}, "ALBEDO: 1.5 is outside 0..1"),
    ("multihillshade", {"SHADOW_WEIGHT": 2.0}, "SHADOW_WEIGHT: 2.0 is outside 0..1"),
    ("pointshade", {"ALTITUDE": 0.0}, "ALTITUDE: 0.0 deg is not a light above the horizon"),
    ("pointshade", {"AZIMUTH": 400.0}, "AZIMUTH: 400.0 is outside 0..360"),
    ("pointshade", {"SHADOW_DARKENING": -0.1}, "SHADOW_DARKENING: -0.1 is outside 0..1"),
])
def test_other_out_of_range_values_name_the_parameter(tmp_path, dem, alg, params, expected):
    assert expected in refused(alg, dem[0], tmp_path / "v.tif", **params)


@pytest.mark.slow
@pytest.mark.parametrize("alg, args, expected", [
    ("multihillshade", ["--SAMPLES=100"], "SAMPLES: 100 sources cannot be spread evenly"),
    ("pointshade", ["--Z_FACTOR=-2"], "Z_FACTOR: -2.0 is not a usable vertical exaggeration"),
    ("horizon", ["--TILE_SIZE=-5"], "TILE_SIZE: -5 is out of range"),
])
def test_qgis_process_enforces_the_same_checks(tmp_path, dem, plugin_dir_env,
                                               run_qgis_process, alg, args, expected):
    out = tmp_path / "v.tif"
    proc = run_qgis_process(["run", f"skyshade:{alg}", f"--INPUT={dem[0]}", "--BAND=1",
                             *args, f"--OUTPUT={out}"], plugin_dir_env)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert expected in text
    assert "Traceback" not in text
    assert not out.exists()
