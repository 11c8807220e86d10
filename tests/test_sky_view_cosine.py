"""SKY_VIEW_COSINE, the cosine-weighted sky-view factor of a horizontal surface (method.html
§2.2): against the independent reference of tests/reference.py on every shipped DEM, and on
a long street canyon as deep as wide against Oke's closed form.

The reference: the exact horizons of the grid-line surface (``dense_horizons(...,
grid_lines_only=True)``) at 720 azimuths out to the raster's edge, and the integral
(1/2pi) int cos^2(max(h, 0)) dphi written here from the definition.  Targets: mean |d| <=
0.001, p99 <= 0.005 on sampled cells; the canyon within 0.005 of 1/sqrt(1 + (2H/W)^2).
"""
import math

import numpy as np
import pytest

import reference as ref
import synthetic as S
from conftest import DATA
from test_reference_accuracy import DEMS, load_dem, sample_cells

from skyshade.core.horizon.horizons import sky_radiance
from skyshade.core.sky.sky_view import CosineSkyViewSums, cosine_sky_view, visible_sky_fraction

MEAN_TARGET = 0.001
P99_TARGET = 0.005
SHIPPED = dict(DEMS, luxembourg="luxembourg_30arcsec_wgs84_nodata.tif")


def reference_psi(tan_h):
    """(1/2pi) int cos^2(max(h, 0)) dphi by the midpoint rule over the last axis; NaN and
    -inf (nothing ahead) are a level horizon, +inf a vertical wall."""
    with np.errstate(invalid="ignore"):
        t = np.where(tan_h > 0, tan_h, 0.0)
    h = np.arctan(t)
    return np.mean(np.cos(h) ** 2, axis=-1)


def core_psi(z, g, **kw):
    """The core's SKY_VIEW_COSINE of a whole raster (the sweep's sink, as the algorithm)."""
    sums = CosineSkyViewSums(z.shape)
    sky_radiance(z, g, horizon_sink=lambda i, H: sums.add(H), radiance=False, sky_view=False,
                 **kw)
    out = sums.value()
    out[np.isnan(z)] = np.nan
    return out


def run_algorithm(path, tmp_path, **params):
    import processing
    from osgeo import gdal
    out = str(tmp_path / "svfc.tif")
    processing.run("skyshade:horizon", dict({"INPUT": str(path), "SKY_VIEW_COSINE": out},
                                            **params))
    ds = gdal.Open(out)
    b = ds.GetRasterBand(1)
    a = b.ReadAsArray().astype(np.float64)
    a[a == b.GetNoDataValue()] = np.nan
    return a


def test_numpy_forms_and_the_sums_agree():
    rng = np.random.default_rng(3)
    H = rng.normal(0, 0.6, (16, 7, 5))
    H[0, 0, 0] = -np.inf
    H[1, 0, 1] = np.inf
    H[:, 2, 2] = -np.inf                     # nothing ahead anywhere: an open plain
    H[3, 4, 4] = np.nan
    sums = CosineSkyViewSums(H.shape[1:])
    for i in range(H.shape[0]):
        sums.add(H[i], 1.0)
    got = sums.value()
    want = cosine_sky_view(H)
    assert np.isnan(got[4, 4]) and np.isnan(want[4, 4])
    ok = ~np.isnan(want)
    assert np.allclose(got[ok], want[ok], atol=1e-14)
    assert got[2, 2] == 1.0
    assert np.allclose(want[ok], reference_psi(np.moveaxis(H, 0, -1))[ok], atol=1e-14)
    # unequal sector widths weigh the sectors
    w = rng.uniform(0.5, 2.0, 16)
    sums = CosineSkyViewSums(H.shape[1:])
    for i in range(16):
        sums.add(H[i], w[i])
    assert np.allclose(sums.value()[ok], cosine_sky_view(H, w)[ok], atol=1e-14)
    # the sky a horizon hides is low, where the cosine weighs little: cos^2 = 1 - sin^2 >= 1 - sin
    assert np.all(cosine_sky_view(H)[ok] >= visible_sky_fraction(H)[ok] - 1e-15)


def test_street_canyon_h_w_1_is_okes_closed_form():
    """A long canyon, walls H = 10 m, floor W = 10 m (one-cell ramps: the grid-line
    surface's width, tests/synthetic.py): on the floor's centre line Oke's
    cos(atan(2H/W)) = 1/sqrt(5); off it the same integral, (cos b1 + cos b2)/2."""
    case = S.canyon(H=10.0, n_floor=9)
    z, g, _ = case
    H_, W = case.info["H"], case.info["W"]
    assert H_ / W == 1.0
    psi = core_psi(z, g)
    plateau, mid = 6, 6 + 4          # S.canyon's default plateau, the floor's middle cell
    floor = [(r, c, i - mid) for (r, c, _), i in zip(case.points, case.info["index_of_point"])
             if plateau <= i < plateau + 9]
    oke = math.cos(math.atan(2 * H_ / W))
    assert abs(oke - 1 / math.sqrt(5)) < 1e-15
    centre = [(r, c) for r, c, k in floor if k == 0]
    assert len(centre) >= 3
    for r, c in centre:
        assert abs(psi[r, c] - oke) <= 0.005, (r, c, psi[r, c], oke)
    for r, c, k in floor:
        assert abs(psi[r, c] - S.v_canyon(H_, W, k * g.dy)) <= 0.005, (r, c, k)


@pytest.mark.slow  # the dense reference on 4 DEMs: ~30 s on a loaded 2-core machine
@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_against_the_reference_on_shipped_dems(name):
    path = DATA / SHIPPED[name]
    z, g = load_dem(path)
    rows, cols = sample_cells(z)
    Hr = ref.dense_horizons(z, g, rows, cols, n_az=720, grid_lines_only=True)
    want = reference_psi(Hr)
    got = core_psi(z, g)[rows, cols]
    e = np.abs(got - want)
    e = e[np.isfinite(e)]
    assert e.size > 50
    mean, p99 = float(e.mean()), float(np.percentile(e, 99))
    print(f"\n{name}: SKY_VIEW_COSINE mean |d| {mean:.5f}, p99 {p99:.5f}, max {e.max():.5f}")
    assert mean <= MEAN_TARGET and p99 <= P99_TARGET, (name, mean, p99)


def test_processing_run_writes_it_styled(skyshade_provider, tmp_path):
    """Through processing.run at the defaults on Delft (lidar, buildings, nodata): the same
    targets against the reference; the raster is 0..1, nodata where the DEM is, and carries
    SKY_VIEW's fixed stretch in its .qml."""
    path = DATA / DEMS["delft"]
    z, g = load_dem(path)
    got = run_algorithm(path, tmp_path)
    assert np.array_equal(np.isnan(got), np.isnan(z))
    assert np.nanmin(got) >= 0.0 and np.nanmax(got) <= 1.0
    rows, cols = sample_cells(z)
    want = reference_psi(ref.dense_horizons(z, g, rows, cols, n_az=720, grid_lines_only=True))
    e = np.abs(got[rows, cols] - want)
    assert e.mean() <= MEAN_TARGET and np.percentile(e, 99) <= P99_TARGET
    qml = (tmp_path / "svfc.qml").read_text()
    assert "skyshade/style" in qml and "fixed stretch 0.5..1" in qml


def test_the_help_table_is_what_the_script_measures():
    """help/horizon.html's three sky-view factors side by side, as scripts/sky_view_table.py
    measures them now; and the claims around them: the closed forms of method §2.2 (open
    plane: F = 1 - delta/pi, Psi = V = (1 + cos delta)/2; canyon: Oke's cos(atan(2H/W)),
    F = 1 - (2/pi) atan(2H/W)) and the core within 0.005 of each."""
    import importlib.util
    from conftest import ROOT
    spec = importlib.util.spec_from_file_location("sky_view_table",
                                                  ROOT / "scripts" / "sky_view_table.py")
    svt = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(svt)
    m = svt.measure()
    page = (ROOT / "help" / "horizon.html").read_text(encoding="utf-8")
    assert svt.current(page) == svt.render(m), "run scripts/sky_view_table.py"
    c, s = m["closed"], m["swept"]
    d = math.radians(svt.SLOPE)
    assert np.allclose(c["plane"], (1 - d / math.pi, (1 + math.cos(d)) / 2,
                                    (1 + math.cos(d)) / 2), atol=1e-6)
    assert np.allclose(c["canyon"][:2], (1 - 2 / math.pi * math.atan(2), 1 / math.sqrt(5)),
                       atol=1e-6)
    assert abs(c["oke"] - c["canyon"][1]) < 1e-6
    for scene in ("plain", "plane", "canyon"):
        assert np.allclose(s[scene], c[scene], atol=0.005), scene
    F, psi, V = s["delft"]
    assert F < psi              # cos^2 >= 1 - sin: the cosine weighting counts low sky little


def test_api_and_command_line(tmp_path):
    """skyshade.horizon(sky_view_cosine=True) and ``skyshade horizon --sky-view-cosine PATH``
    give the core's numbers (radius as given: the same horizons); the result's first four
    fields unpack as before."""
    from osgeo import gdal
    from skyshade import cli
    from skyshade.core.run import api
    from skyshade.core.geometry import GridGeometry
    z, g = S.fractal_dem(64, 64, cell=10.0, seed=2, beta=3.6, relief=300.0)
    r = api.horizon(z, cell_size=10.0, sectors=16, radius=1e6, sky_view_cosine=True)
    v, svf, horizons, log = r[:4]
    assert horizons is None and r.sky_view is None
    want = core_psi(z, GridGeometry.projected(64, 10.0, -10.0), n_sectors=16)
    assert np.allclose(r.sky_view_cosine, want, atol=1e-6)
    assert api.horizon(z, cell_size=10.0, sectors=16).sky_view_cosine is None
    src = str(tmp_path / "dem.tif")
    ds = gdal.GetDriverByName("GTiff").Create(src, 64, 64, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((0.0, 10.0, 0.0, 640.0, 0.0, -10.0))
    ds.GetRasterBand(1).WriteArray(z.astype(np.float32))
    ds = None
    out = tmp_path / "svfc.tif"
    rc = cli.main(["horizon", src, str(tmp_path / "v.tif"), "--sectors", "16", "--radius",
                   "1e6", "--sky-view-cosine", str(out), "-q"])
    assert rc == 0
    a = gdal.Open(str(out)).ReadAsArray()
    z32 = z.astype(np.float32).astype(np.float64)
    assert np.allclose(a, core_psi(z32, GridGeometry.projected(64, 10.0, -10.0), n_sectors=16),
                       atol=1e-6)


def test_the_umep_row_is_what_the_script_measured():
    """help/horizon.html's SKY_VIEW_COSINE-beside-UMEP table is scripts/umep_bench.py's
    rendering of its measurement (help/umep_bench.json; UMEP is not installed by the
    project, so the test reads the file the script wrote), and SkyShade's row meets the
    issue's targets against the same reference."""
    import importlib.util
    import json
    from conftest import ROOT
    spec = importlib.util.spec_from_file_location("umep_bench", ROOT / "scripts" / "umep_bench.py")
    ub = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ub)
    m = json.loads((ROOT / "help" / "umep_bench.json").read_text())
    page = (ROOT / "help" / "horizon.html").read_text(encoding="utf-8")
    assert ub.current(page) == ub.render(m), "run scripts/umep_bench.py --render"
    assert m["skyshade"]["mean"] <= MEAN_TARGET and m["skyshade"]["p99"] <= P99_TARGET
