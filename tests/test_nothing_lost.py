"""Nothing lost (issue 14): a run never clobbers a file, and nodata never hides a value.

Each test pins one defect class of the issue; each failed on main before the fix (the
docstring says how).  What the user now gets is tabulated in help/failure-regimes.html.
"""
import hashlib
import math
import os
import pathlib
import time

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import QgsProcessingException, QgsProcessingFeedback

from mh_helpers import crop, read
from synthetic import fractal_dem
from feedbacks import LogFeedback as Log
from feedbacks import CancelAt

gdal.UseExceptions()
pytestmark = pytest.mark.usefixtures("skyshade_provider")

ALGS = {"horizon": {"SECTORS": 16}, "multihillshade": {"SAMPLES": 25}, "pointshade": {}}
DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")
DELFT = os.path.join(DATA, "delft_ahn3_dsm_1m.tif")


def tif(path, z, nodata=-9999.0, dtype=gdal.GDT_Float32, dx=10.0, epsg=32611,
        origin=(400000.0, 3800000.0), scale=None, offset=None, options=()):
    z = np.asarray(z)
    rows, cols = z.shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, dtype, list(options))
    ds.SetGeoTransform((origin[0], dx, 0.0, origin[1], 0.0, -dx))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    b = ds.GetRasterBand(1)
    if nodata is not None:
        b.SetNoDataValue(nodata)
    if scale is not None:
        b.SetScale(scale)
    if offset is not None:
        b.SetOffset(offset)
    b.WriteArray(z)
    ds = None
    return str(path)


def params(alg, dem, out, **extra):
    p = {"INPUT": str(dem), "BAND": 1, "OUTPUT": str(out)}
    p.update(ALGS.get(alg, {}))
    p.update(extra)
    return p


def run(alg, dem, out, **extra):
    import processing

    fb = Log()
    res = processing.run(f"skyshade:{alg}", params(alg, dem, out, **extra), feedback=fb)
    return res, fb


def refused(alg, p):
    import processing

    with pytest.raises(QgsProcessingException) as exc:
        processing.run(f"skyshade:{alg}", p, feedback=Log())
    return str(exc.value)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def leftovers(folder, keep):
    """Files in ``folder`` other than ``keep`` (names) and QGIS's own .aux.xml of inputs."""
    return sorted(n for n in os.listdir(folder)
                  if n not in keep and not n.endswith(".aux.xml"))


def bands_nan(path):
    """Every band as float64 with NaN at the band's nodata."""
    ds = gdal.Open(str(path))
    out = []
    for i in range(ds.RasterCount):
        b = ds.GetRasterBand(i + 1)
        a = b.ReadAsArray().astype(np.float64)
        nd = b.GetNoDataValue()
        if nd is not None:
            a[a == nd] = np.nan
        out.append(a)
    return out


@pytest.fixture()
def dem(tmp_path):
    z = fractal_dem(40, 40, relief=80.0, cell=10.0, seed=4)[0]
    return tif(tmp_path / "dem.tif", z.astype(np.float32))


# -- outputs on top of inputs, and outputs on top of each other --------------------------------


def test_settingsreport_never_writes_over_the_dem(tmp_path, dem):
    """Main: returned 0 and the DEM began with <!DOCTYPE html>."""
    before = digest(dem)
    msg = refused("settingsreport", {"INPUT": dem, "BAND": 1, "SAMPLE_SIZE": 50,
                                     "OUTPUT_HTML": dem})
    assert "OUTPUT_HTML" in msg and "input" in msg.lower()
    assert digest(dem) == before


def test_output_on_the_albedo_raster_is_refused(tmp_path, dem):
    """Main: the albedo raster was replaced with nodata, then a traceback."""
    alb = tif(tmp_path / "albedo.tif", np.full((40, 40), 0.5, np.float32))
    before = digest(alb)
    msg = refused("horizon", params("horizon", dem, alb, ALBEDO_RASTER=alb))
    assert "OUTPUT" in msg and "ALBEDO_RASTER" in msg
    assert digest(alb) == before


@pytest.mark.parametrize("other", ["SKY_VIEW", "HORIZONS"])
def test_outputs_equal_to_each_other_are_refused(tmp_path, dem, other):
    """Main: returned 0 with the sky-view factor (or the horizons) in OUTPUT's file."""
    out = tmp_path / "v.tif"
    msg = refused("horizon", params("horizon", dem, out, **{other: str(out)}))
    assert "OUTPUT" in msg and other in msg and "same" in msg.lower()
    assert leftovers(tmp_path, {"dem.tif"}) == []


def test_outputs_sharing_a_style_file_are_refused(tmp_path, dem):
    """v.tif and v.tiff would both write v.qml: the second would restyle the first."""
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif",
                                    SKY_VIEW=str(tmp_path / "v.tiff")))
    assert "v.qml" in msg and "SKY_VIEW" in msg
    assert leftovers(tmp_path, {"dem.tif"}) == []


def test_output_on_the_dem_refused_before_computing(tmp_path, dem):
    before = digest(dem)
    for alg in ALGS:
        msg = refused(alg, params(alg, dem, dem))
        assert "OUTPUT" in msg and "input" in msg.lower()
    assert digest(dem) == before


# -- output nodata that no output value can take -----------------------------------------------


def test_dem_nodata_one_leaves_every_other_cell_valid(tmp_path):
    """Main: with DEM nodata 1, every V and SKY_VIEW cell of a plain was nodata (V = 1)."""
    z = np.full((40, 40), 5.0, np.float32)
    z[3, 3] = 1.0
    dem = tif(tmp_path / "dem.tif", z, nodata=1.0)
    run("horizon", dem, tmp_path / "v.tif", SKY_VIEW=str(tmp_path / "s.tif"))
    for name in ("v.tif", "s.tif"):
        V = bands_nan(tmp_path / name)[0]
        assert np.count_nonzero(np.isnan(V)) == 1 and np.isnan(V[3, 3]), name
        assert np.allclose(V[~np.isnan(V)], 1.0, atol=1e-6)


def test_byte_dem_nodata_zero_keeps_zero_degree_horizons(tmp_path):
    """Main: a Byte DEM with nodata 0 gave empty horizon bands (0 deg = nodata)."""
    z = np.full((30, 30), 7, np.uint8)
    z[0, 0] = 0
    dem = tif(tmp_path / "dem.tif", z, nodata=0, dtype=gdal.GDT_Byte)
    same = tif(tmp_path / "f.tif", np.where(z == 0, -9999.0, z).astype(np.float32))
    run("horizon", dem, tmp_path / "v.tif", HORIZONS=str(tmp_path / "h.tif"))
    run("horizon", same, tmp_path / "w.tif", HORIZONS=str(tmp_path / "g.tif"))
    bands, expected = bands_nan(tmp_path / "h.tif"), bands_nan(tmp_path / "g.tif")
    assert len(bands) == 16
    for H, E in zip(bands, expected):
        # NaN only where the horizon is unknown (nodata, or open sky beyond the edge)
        assert np.array_equal(np.isnan(H), np.isnan(E)) and np.isnan(H[0, 0])
        assert np.count_nonzero(~np.isnan(H)) > 800
        assert np.allclose(H[~np.isnan(H)], 0.0, atol=1e-9)


def test_uint16_nodata_zero_keeps_self_shaded_cells(tmp_path):
    """Main: UInt16 nodata 0 through pointshade: self-shaded cells (0) became nodata."""
    r, c = np.mgrid[0:30, 0:30]
    z = (1000 + 30 * c).astype(np.uint16)  # rising east at 3: faces west, steep
    z[29, 29] = 0
    dem = tif(tmp_path / "dem.tif", z, nodata=0, dtype=gdal.GDT_UInt16)
    run("pointshade", dem, tmp_path / "p.tif", AZIMUTH=90.0, ALTITUDE=10.0)
    G = bands_nan(tmp_path / "p.tif")[0]
    assert np.count_nonzero(np.isnan(G)) == 1 and np.isnan(G[29, 29])
    assert np.count_nonzero(G[~np.isnan(G)] == 0.0) > 800


@pytest.mark.parametrize("alg", ALGS)
def test_output_nodata_is_outside_every_output_value(tmp_path, alg):
    z = np.full((20, 20), 3.0, np.float32)
    for nd in (0.0, 1.0, 0.5, 45.0):
        dem = tif(tmp_path / f"dem{nd:g}.tif", np.where(z == 3.0, z, nd), nodata=nd)
        run(alg, dem, tmp_path / f"o{nd:g}.tif")
        ds = gdal.Open(str(tmp_path / f"o{nd:g}.tif"))
        got = ds.GetRasterBand(1).GetNoDataValue()
        ds = None
        assert not -90.0 <= got <= 90.0, (nd, got)


# -- scale and offset ---------------------------------------------------------------------------


def test_scale_and_offset_are_honoured(tmp_path):
    """Main: an Int16 DEM in decimetres with scale 0.1 was read raw (V min 0.541, not 0.819)."""
    z = fractal_dem(40, 40, relief=200.0, cell=10.0, seed=5)[0] + 100.0
    dm = np.round((z - 50.0) * 10.0)
    metres = tif(tmp_path / "m.tif", dm * 0.1 + 50.0, dtype=gdal.GDT_Float64)
    scaled = tif(tmp_path / "dm.tif", dm.astype(np.int16), nodata=-32768, dtype=gdal.GDT_Int16,
                 scale=0.1, offset=50.0)
    run("horizon", metres, tmp_path / "a.tif")
    run("horizon", scaled, tmp_path / "b.tif")
    a, b = read(tmp_path / "a.tif"), read(tmp_path / "b.tif")
    assert np.abs(a - b).max() < 1e-6


# -- the albedo raster ---------------------------------------------------------------------------


def test_albedo_nodata_and_nan_give_nodata(tmp_path, dem):
    """Main: a -9999 block gave V = 0 (black), a NaN block nodata."""
    rho = np.full((40, 40), 0.5, np.float32)
    rho[5:10, 5:10] = -9999.0
    rho[20:25, 20:25] = np.nan
    alb = tif(tmp_path / "alb.tif", rho, nodata=-9999.0)
    run("horizon", dem, tmp_path / "v.tif", ALBEDO_RASTER=alb)
    V = read(tmp_path / "v.tif")
    assert np.isnan(V[5:10, 5:10]).all() and np.isnan(V[20:25, 20:25]).all()
    assert np.count_nonzero(np.isnan(V)) == 50


def test_albedo_in_another_crs_is_refused(tmp_path, dem):
    """Main: accepted because its extent had the same numbers."""
    alb = tif(tmp_path / "alb.tif", np.full((40, 40), 0.5, np.float32), epsg=32612)
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif", ALBEDO_RASTER=alb))
    assert "ALBEDO_RASTER" in msg and "CRS" in msg and "EPSG:32612" in msg
    assert not os.path.exists(tmp_path / "v.tif")


def test_shifted_albedo_says_shifted(tmp_path, dem):
    """Main: '40 x 40 cells, the DEM 40 x 40; they must share one grid'."""
    alb = tif(tmp_path / "alb.tif", np.full((40, 40), 0.5, np.float32),
              origin=(400005.0, 3800000.0))
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif", ALBEDO_RASTER=alb))
    assert "ALBEDO_RASTER" in msg and "shifted" in msg and "0.5 cell" in msg


# -- nothing half-written -----------------------------------------------------------------------


@pytest.mark.parametrize("options,words", [
    ("BLOCKXSIZE=7|BLOCKYSIZE=7", "CREATION_OPTIONS"),
    ("COMPRESS=JPEG", "CREATION_OPTIONS"),
])
def test_unwritable_creation_options_leave_nothing(tmp_path, dem, options, words):
    """Main: a 7-pixel block left an unreadable TIFF, JPEG an all-zero GeoTIFF."""
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif", CREATION_OPTIONS=options))
    assert words in msg and "Traceback" not in msg
    assert leftovers(tmp_path, {"dem.tif"}) == []


def test_a_failed_run_keeps_the_previous_output(tmp_path, dem):
    run("horizon", dem, tmp_path / "v.tif")
    before = digest(tmp_path / "v.tif")
    refused("horizon", params("horizon", dem, tmp_path / "v.tif", CREATION_OPTIONS="COMPRESS=JPEG"))
    assert digest(tmp_path / "v.tif") == before


def test_vrt_output_is_neither_offered_nor_written(tmp_path, dem):
    """Main: .vrt was offered; a raw traceback and an all-nodata .vrt."""
    from qgis.core import QgsApplication

    provider = QgsApplication.processingRegistry().providerById("skyshade")
    exts = provider.supportedOutputRasterLayerExtensions()
    assert "tif" in exts and "vrt" not in exts
    msg = refused("horizon", params("horizon", dem, tmp_path / "x.vrt"))
    assert "OUTPUT" in msg and ".vrt" in msg
    assert not os.path.exists(tmp_path / "x.vrt")


def test_output_written_under_a_temporary_name_and_renamed(tmp_path, dem, monkeypatch):
    """While tiles stream in, the destination is untouched; it appears whole at the end."""
    from skyshade.algorithms import outputs

    seen = []
    real = outputs.OutputRaster.write

    def spy(self, *a, **k):
        seen.append((os.path.exists(self.path), os.path.exists(self.tmp_path)))
        return real(self, *a, **k)

    monkeypatch.setattr(outputs.OutputRaster, "write", spy)
    run("horizon", dem, tmp_path / "v.tif", TILE_SIZE=0)
    assert seen and all(not dest and tmp for dest, tmp in seen)
    assert leftovers(tmp_path, {"dem.tif", "v.tif", "v.qml"}) == []


# -- clear answers instead of tracebacks --------------------------------------------------------


def test_truncated_tiff_is_a_clear_message(tmp_path):
    """Main: a raw 'IReadBlock failed' traceback."""
    z = fractal_dem(200, 200, relief=80.0, cell=10.0, seed=4)[0]
    path = tif(tmp_path / "dem.tif", z.astype(np.float32), options=["TILED=NO"])
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.truncate(size // 2)
    msg = refused("horizon", params("horizon", path, tmp_path / "v.tif"))
    assert "INPUT" in msg and ("damaged" in msg or "truncated" in msg)
    assert not os.path.exists(tmp_path / "v.tif")


@pytest.mark.parametrize("case", ["missing", "readonly"])
def test_settingsreport_folder_checked_before_computing(tmp_path, dem, case):
    """Main: a traceback after seconds of work."""
    folder = tmp_path / "out"
    if case == "readonly":
        folder.mkdir()
        folder.chmod(0o500)
        if os.geteuid() == 0:  # root writes into a 0o500 folder: take one nobody can write
            folder.chmod(0o700)
            folder = pathlib.Path("/proc")
    t0 = time.perf_counter()
    try:
        msg = refused("settingsreport", {"INPUT": dem, "BAND": 1, "SAMPLE_SIZE": 50,
                                         "OUTPUT_HTML": str(folder / "r.html")})
    finally:
        if case == "readonly" and folder != pathlib.Path("/proc"):
            folder.chmod(0o700)
    assert "OUTPUT_HTML" in msg and "folder" in msg
    assert time.perf_counter() - t0 < 2.0  # refused up front, not after the evaluation


def test_huge_z_factor_is_bounded(tmp_path, dem):
    """Main: Z_FACTOR 1e155 silently made most valid cells nodata."""
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif", Z_FACTOR=1e155))
    assert "Z_FACTOR" in msg


def test_radius_inf_message(tmp_path, dem):
    """Main: 'inf m is negative'."""
    msg = refused("horizon", params("horizon", dem, tmp_path / "v.tif", RADIUS=math.inf))
    assert "RADIUS" in msg and "negative" not in msg and "finite" in msg


# -- tiles --------------------------------------------------------------------------------------


def test_tiny_tile_size_is_clamped_and_said(tmp_path):
    """Main: TILE_SIZE=7 with RADIUS=30 on Delft read ~100x the raster (242 s, not 3 s)."""
    path = crop(DELFT, tmp_path / "d.tif", 0, 0, 120, 100)
    _, fb_tiled = run("horizon", path, tmp_path / "a.tif", TILE_SIZE=7, RADIUS=30.0)
    run("horizon", path, tmp_path / "b.tif", TILE_SIZE=0, RADIUS=30.0)
    assert "TILE_SIZE 7" in fb_tiled.text and "halo" in fb_tiled.text
    line = next(x for x in fb_tiled.lines if "tile(s) of at most" in x)
    n, biggest = int(line.split()[0]), int(line.split("at most ")[1].split()[0].replace(",", ""))
    assert n * biggest <= 9 * 120 * 100, line
    assert np.array_equal(read(tmp_path / "a.tif"), read(tmp_path / "b.tif"), equal_nan=True)


@pytest.mark.parametrize("alg,extra", [("multihillshade", {"SAMPLES": 49}),
                                       ("pointshade", {"AZIMUTH": 45.0, "ALTITUDE": 20.0})])
def test_tiled_hillshades_are_exact(tmp_path, alg, extra):
    """Main: Delft, RADIUS 40, TILE_SIZE 40 vs 0 differed by up to 3.15e-3."""
    path = DELFT
    run(alg, path, tmp_path / "a.tif", TILE_SIZE=40, RADIUS=40.0, **extra)
    run(alg, path, tmp_path / "b.tif", TILE_SIZE=0, RADIUS=40.0, **extra)
    a, b = read(tmp_path / "a.tif"), read(tmp_path / "b.tif")
    assert np.array_equal(a, b, equal_nan=True), np.nanmax(np.abs(a - b))


# -- cancel with HORIZONS ------------------------------------------------------------------------


def test_cancel_with_horizons_is_prompt(tmp_path):
    """Main: 2-3 s when HORIZONS was requested (0.01-0.03 s otherwise)."""
    import processing

    z = fractal_dem(400, 400, relief=1500.0, cell=10.0, seed=2)[0]
    dem = tif(tmp_path / "dem.tif", z.astype(np.float32))
    fb = CancelAt(40)
    p = params("horizon", dem, tmp_path / "v.tif", SECTORS=64, TILE_SIZE=0,
               HORIZONS=str(tmp_path / "h.tif"), SKY_VIEW=str(tmp_path / "s.tif"))
    with pytest.raises(QgsProcessingException, match="Cancelled"):
        processing.run("skyshade:horizon", p, feedback=fb)
    lag = time.perf_counter() - fb.cancelled_at
    assert lag < 0.5, lag
    assert leftovers(tmp_path, {"dem.tif"}) == []


@pytest.mark.parametrize("ext", ["img", "sdat"])
def test_other_formats_renamed_whole(tmp_path, dem, ext):
    """Formats of several files (SAGA: .sdat, .sgrd, .prj) are renamed by GDAL's driver, the
    previous file's set replaced; nothing temporary is left."""
    out = tmp_path / f"v.{ext}"
    run("pointshade", dem, out)
    first = read(out)
    run("pointshade", dem, out, AZIMUTH=90.0)
    second = read(out)
    assert np.isfinite(first).sum() == np.isfinite(second).sum() > 1000
    assert not np.array_equal(first, second, equal_nan=True)
    assert [n for n in os.listdir(tmp_path) if ".skyshade-tmp-" in n] == []
