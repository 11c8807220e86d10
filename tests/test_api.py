"""The Python API (core/run/api.py) against the core it calls and against the QGIS algorithm.

The API plans a run with the rules the QGIS algorithms apply (core/run/planning.py) and computes
each tile with the same core calls, so its numbers equal processing.run's bit for bit.
"""
import math

import numpy as np
import pytest
from osgeo import gdal

from conftest import BIG_TUJUNGA, DATA, DELFT
from skyshade.core.run import api
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import HorizonSweep, horizon_degrees, sky_radiance
from skyshade.core.run.planning import InputProblem

LUXEMBOURG = DATA / "luxembourg_30arcsec_wgs84_nodata.tif"


def _dem(n=50, m=60, seed=3):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, m)).cumsum(0).cumsum(1) * 0.5


def _read(path, band=1):
    ds = gdal.Open(str(path))
    a = ds.GetRasterBand(band).ReadAsArray().astype(np.float64)
    a[a == -9999.0] = np.nan
    return a


def test_array_equals_the_sweep_it_calls():
    z = _dem()
    g = GridGeometry.projected(z.shape[0], 2.0, 3.0)
    r = api.horizon(z, cell_size=(2.0, 3.0), sectors=16, sky_view=True, horizons=True)
    V, SVF = sky_radiance(z, g, 16)
    assert np.array_equal(r.v, V.astype(np.float32))
    assert np.array_equal(r.sky_view, SVF.astype(np.float32))
    sweep = HorizonSweep(z, g)
    phi = (0.5) * 2 * math.pi / 16
    H = horizon_degrees(sweep.horizon_tan(phi))
    assert r.horizons.shape == (16,) + z.shape
    np.testing.assert_array_equal(r.horizons[0], H.astype(np.float32))


def test_nodata_scale_offset_and_z_factor():
    z = _dem()
    raw = np.round(z * 10).astype(np.int16)          # decimetres
    raw[5:9, 7:12] = -32768
    ref = raw * 0.1 + 100.0
    ref = ref.astype(np.float64) * 2.0
    ref[raw == -32768] = np.nan
    a = api.horizon(raw, cell_size=1.0, nodata=-32768, scale=0.1, offset=100.0, z_factor=2.0,
                    sectors=8)
    b = api.horizon(ref, cell_size=1.0, sectors=8)
    assert np.isnan(a.v[6, 8]) and np.isnan(b.v[6, 8])
    np.testing.assert_array_equal(a.v, b.v)


def test_geotransform_geographic_gives_metric_rows():
    z = _dem(40, 40)
    gt = (6.0, 0.01, 0.0, 50.0, 0.0, -0.01)
    r = api.horizon(z, geotransform=gt, crs="EPSG:4326", sectors=8, radius=1e9)
    g = GridGeometry.geographic(40, 50.0, 0.01, -0.01)
    V, _ = sky_radiance(z, g, 8, curvature=True)   # 40 km across: curvature on, as in QGIS
    np.testing.assert_array_equal(r.v, V.astype(np.float32))
    assert "earth curvature on" in r.log
    projected = api.horizon(z, geotransform=gt, crs=None, sectors=8, radius=1e9)   # 0.01 m cells
    assert not np.array_equal(projected.v, r.v)


@pytest.mark.parametrize("kwargs, param", [
    (dict(sectors=3), "SECTORS"), (dict(radius=-1.0), "RADIUS"), (dict(albedo=2.0), "ALBEDO"),
    (dict(z_factor=0.0), "Z_FACTOR"), (dict(shadow_weight=0.5, shadow_altitude=0.0),
                                       "SHADOW_ALTITUDE")])
def test_bad_parameters_name_the_parameter_and_the_fix(kwargs, param):
    with pytest.raises(InputProblem) as e:
        api.horizon(_dem(), cell_size=1.0, **kwargs)
    assert e.value.param == param and str(e.value).startswith(param + ":")
    problem, fix = str(e.value)[len(param) + 2:].split(". ", 1)
    assert problem and fix.startswith(("Give", "Use")) and fix.endswith((".", ")"))


def test_missing_cell_size_and_all_nodata():
    with pytest.raises(InputProblem, match="CELL_SIZE"):
        api.horizon(_dem())
    with pytest.raises(InputProblem, match="INPUT: the band holds no valid height"):
        api.horizon(np.full((10, 10), np.nan), cell_size=1.0)


def test_cancel_from_progress_leaves_no_file(tmp_path):
    dst = tmp_path / "v.tif"
    with pytest.raises(InterruptedError):
        api.horizon_file(str(DELFT), str(dst), sectors=8, tile_size=64,
                         progress=lambda f: f > 0.3)
    assert list(tmp_path.iterdir()) == []


def test_file_equals_array(tmp_path):
    dst = tmp_path / "v.tif"
    api.horizon_file(str(DELFT), str(dst), sectors=16, sky_view=str(tmp_path / "s.tif"))
    ds = gdal.Open(str(DELFT))
    b = ds.GetRasterBand(1)
    r = api.horizon(b.ReadAsArray(), geotransform=ds.GetGeoTransform(),
                    crs=ds.GetProjection(), nodata=b.GetNoDataValue(), sectors=16, sky_view=True)
    np.testing.assert_array_equal(_read(dst), r.v.astype(np.float64))
    np.testing.assert_array_equal(_read(tmp_path / "s.tif"), r.sky_view.astype(np.float64))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.tif", "v.tif"]


def _qgis_horizon(path, out, **params):
    import processing
    res = processing.run("skyshade:horizon", {"INPUT": str(path), "OUTPUT": str(out), **params})
    return res


@pytest.mark.parametrize("dem", [DELFT, LUXEMBOURG], ids=["delft", "luxembourg"])
def test_same_numbers_as_qgis(skyshade_provider, tmp_path, dem):
    """Defaults and SKY_VIEW: bit-identical to processing.run (projected lidar; geographic
    with nodata). Both rasters are small enough to need no far field."""
    _qgis_horizon(dem, tmp_path / "q.tif", SKY_VIEW=str(tmp_path / "qs.tif"))
    api.horizon_file(str(dem), str(tmp_path / "a.tif"), sky_view=str(tmp_path / "as.tif"))
    for q, a in (("q.tif", "a.tif"), ("qs.tif", "as.tif")):
        qa, aa = _read(tmp_path / q), _read(tmp_path / a)
        assert np.isnan(qa).sum() == np.isnan(aa).sum()
        np.testing.assert_array_equal(qa, aa)


def test_same_numbers_as_qgis_with_options(skyshade_provider, tmp_path):
    opts = dict(SECTORS=24, SECTOR_VALUE=1, RADIUS=60.0, ALBEDO=0.8, INTERREFLECTION=True,
                SHADOW_WEIGHT=0.2, TILE_SIZE=64, Z_FACTOR=2.0)
    _qgis_horizon(DELFT, tmp_path / "q.tif", **opts)
    api.horizon_file(str(DELFT), str(tmp_path / "a.tif"), sectors=24, sector_value=1,
                     radius=60.0, albedo=0.8, interreflection=True, shadow_weight=0.2,
                     tile_size=100, z_factor=2.0)
    np.testing.assert_array_equal(_read(tmp_path / "q.tif"), _read(tmp_path / "a.tif"))


@pytest.mark.slow
def test_same_numbers_as_qgis_big_tujunga(skyshade_provider, tmp_path):
    """Big Tujunga (1197 x 643, 30 m) at the defaults but 16 sectors, tiled differently:
    bit-identical to processing.run.  The far field starts above 5,000 x 5,000 cells
    (core/horizon/far_field.py MIN_CELLS), so no shipped DEM takes it; a far-field raster is
    compared with the QGIS algorithm in test_same_numbers_as_qgis_with_the_far_field, and
    with the run in one process on a Dask cluster (tests/test_cluster.py)."""
    import processing
    processing.run("skyshade:horizon", {"INPUT": str(BIG_TUJUNGA), "SECTORS": 16,
                                        "OUTPUT": str(tmp_path / "q.tif"),
                                        "SKY_VIEW": str(tmp_path / "qs.tif")})
    api.horizon_file(str(BIG_TUJUNGA), str(tmp_path / "a.tif"), sectors=16, tile_size=256,
                     sky_view=str(tmp_path / "as.tif"))
    np.testing.assert_array_equal(_read(tmp_path / "q.tif"), _read(tmp_path / "a.tif"))
    np.testing.assert_array_equal(_read(tmp_path / "qs.tif"), _read(tmp_path / "as.tif"))


@pytest.fixture(scope="module")
def far_dem(tmp_path_factory):
    """600 x 600 cells of 10 m, 150 m of relief: with core.horizon.far_field.MIN_CELLS lowered and
    TOLERANCE 0.01 a near radius of 720 m (halo 74 cells) and two coarse levels."""
    from mh_helpers import write_tif
    from synthetic import fractal_dem
    z = fractal_dem(600, 600, relief=150.0, cell=10.0, seed=4)[0]
    return write_tif(tmp_path_factory.mktemp("far") / "dem.tif", z, dx=10.0)


@pytest.mark.slow
@pytest.mark.parametrize("alg, qgis, kwargs", [
    ("horizon", dict(SECTORS=8, TOLERANCE=0.01, SHADOW_WEIGHT=0.2, TILE_SIZE=300),
     dict(sectors=8, tolerance=0.01, shadow_weight=0.2, tile_size=300)),
    ("pointshade", dict(ALTITUDE=3.0, TILE_SIZE=300), dict(altitude=3.0, tile_size=300)),
    ("multihillshade", dict(SAMPLES=25, SHADOW_WEIGHT=0.2, SHADOW_ALTITUDE=3.0, TILE_SIZE=0),
     dict(samples=25, shadow_weight=0.2, shadow_altitude=3.0, tile_size=0))],
    ids=["horizon", "pointshade", "multihillshade"])
def test_same_numbers_as_qgis_with_the_far_field(skyshade_provider, tmp_path, monkeypatch,
                                                 far_dem, alg, qgis, kwargs):
    """The far field planned by the one set of rules (core/run/planning.py): the same levels
    (the automatic radius as the limit), the same tiles (FAR_TILE_BYTES; TILE_SIZE 0 =
    DEFAULT_TILE) and the same numbers as processing.run, bit for bit."""
    import processing
    from skyshade.core.horizon import far_field
    monkeypatch.setattr(far_field, "MIN_CELLS", 0)
    processing.run(f"skyshade:{alg}", {"INPUT": str(far_dem), "OUTPUT": str(tmp_path / "q.tif"),
                                       **qgis})
    log = getattr(api, f"{alg}_file")(str(far_dem), str(tmp_path / "a.tif"), **kwargs)
    assert "Far field: full resolution to" in log, log
    np.testing.assert_array_equal(_read(tmp_path / "q.tif"), _read(tmp_path / "a.tif"))
