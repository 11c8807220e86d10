"""The Python API's inputs checked like the algorithms' (issue 25): every bad argument is an
InputProblem naming it, never an IndexError, ZeroDivisionError or TypeError, and never a
silent wrong raster (a CRS GDAL cannot parse taken as metres, a masked array's mask
ignored, albedo arrays clipped, scale 0 flattening the DEM)."""
import os
import pickle

import numpy as np
import pytest
from osgeo import gdal, osr

from synthetic import fractal_dem
import skyshade
from skyshade.core.run import api
from skyshade.core.run.rasters import GdalSource

gdal.UseExceptions()
Z = fractal_dem(24, 24, relief=60.0, cell=10.0, seed=3)[0]
FAST = dict(sectors=8)


@pytest.mark.parametrize("kwargs, param", [
    (dict(dem=np.array(5.0), cell_size=1.0), "INPUT"),            # 0-d
    (dict(dem=np.zeros(5), cell_size=1.0), "INPUT"),              # 1-d
    (dict(dem=[[1, 2], [3, "a"]], cell_size=1.0), "INPUT"),       # not numbers
    (dict(cell_size="10"), "CELL_SIZE"),
    (dict(cell_size=(1, 2, 3)), "CELL_SIZE"),
    (dict(cell_size=(None, 1)), "CELL_SIZE"),
    (dict(cell_size=1e12), "CELL_SIZE"),
    (dict(cell_size=float("nan")), "CELL_SIZE"),
    (dict(cell_size=None), "CELL_SIZE"),
    (dict(geotransform=(0, 10, 0, 240, 0)), "GEOTRANSFORM"),     # five numbers
    (dict(geotransform=(0, 10, 0, 240, 0, "x")), "GEOTRANSFORM"),
    (dict(geotransform=(0, 10, 0, 240, 0, -10), crs="EPSG:432"), "CRS"),
    (dict(geotransform=(0, 10, 0, 240, 0, -10), crs="garbage"), "CRS"),
    (dict(cell_size=10.0, crs="garbage"), "CRS"),
    (dict(cell_size=10.0, sectors="abc"), "SECTORS"),
    (dict(cell_size=10.0, sectors=None), "SECTORS"),
    (dict(cell_size=10.0, sectors=8.5), "SECTORS"),
    (dict(cell_size=10.0, tile_size="x"), "TILE_SIZE"),
    (dict(cell_size=10.0, radius="x"), "RADIUS"),
    (dict(cell_size=10.0, tolerance=None), "TOLERANCE"),
    (dict(cell_size=10.0, z_factor="x"), "Z_FACTOR"),
    (dict(cell_size=10.0, nodata="x"), "NODATA"),
    (dict(cell_size=10.0, scale=0), "SCALE"),
    (dict(cell_size=10.0, scale=float("nan")), "SCALE"),
    (dict(cell_size=10.0, offset=float("inf")), "OFFSET"),
    (dict(cell_size=10.0, albedo=np.full(Z.shape, 2.0)), "ALBEDO_RASTER"),
    (dict(cell_size=10.0, albedo=np.full(Z.shape, -0.5)), "ALBEDO_RASTER"),
])
def test_bad_arguments_are_input_problems_naming_them(kwargs, param):
    kwargs = dict(kwargs)
    dem = kwargs.pop("dem", Z)
    with pytest.raises(skyshade.InputProblem) as info:
        skyshade.horizon(dem, **dict(FAST, **kwargs))
    assert info.value.param == param, str(info.value)
    assert len(str(info.value)) < 400


@pytest.mark.parametrize("fn, kwargs, param", [
    (skyshade.pointshade, dict(azimuth="north"), "AZIMUTH"),
    (skyshade.pointshade, dict(altitude=None), "ALTITUDE"),
    (skyshade.multihillshade, dict(samples="many"), "SAMPLES"),
    (skyshade.multihillshade, dict(shadow_weight=[0.2]), "SHADOW_WEIGHT"),
])
def test_other_algorithms_name_the_argument(fn, kwargs, param):
    with pytest.raises(skyshade.InputProblem) as info:
        fn(Z, cell_size=10.0, **kwargs)
    assert info.value.param == param


def test_file_functions_check_types_before_anything(tmp_path):
    with pytest.raises(skyshade.InputProblem) as info:
        skyshade.horizon_file(str(tmp_path / "missing.tif"), str(tmp_path / "v.tif"),
                              sectors="abc")
    assert info.value.param == "SECTORS"
    assert list(tmp_path.iterdir()) == []


def test_albedo_in_range_still_runs():
    rho = np.full(Z.shape, 0.5)
    rho[0, 0] = np.nan
    r = skyshade.horizon(Z, cell_size=10.0, albedo=rho, **FAST)
    assert np.isfinite(r.v[5:, 5:]).all()


def test_masked_array_mask_is_nodata():
    mask = np.zeros(Z.shape, bool)
    mask[3:9, 4:11] = True
    masked = np.ma.masked_array(Z, mask=mask)
    got = skyshade.horizon(masked, cell_size=10.0, **FAST).v
    holes = Z.copy()
    holes[mask] = np.nan
    want = skyshade.horizon(holes, cell_size=10.0, **FAST).v
    np.testing.assert_array_equal(got, want)
    assert np.isnan(got[mask]).all()
    # and not what the mask's hidden heights give
    assert not np.array_equal(got, skyshade.horizon(Z, cell_size=10.0, **FAST).v,
                              equal_nan=True)


def test_a_known_crs_still_decides_geographic():
    wgs = osr.SpatialReference()
    wgs.ImportFromEPSG(4326)
    gt = (5.0, 1e-4, 0.0, 52.0, 0.0, -1e-4)
    a = skyshade.horizon(Z, geotransform=gt, crs="EPSG:4326", **FAST).v
    b = skyshade.horizon(Z, geotransform=gt, crs=wgs.ExportToWkt(), **FAST).v
    np.testing.assert_array_equal(a, b)
    metres = skyshade.horizon(Z, geotransform=gt, crs="EPSG:25832", **FAST).v
    assert not np.allclose(a, metres, equal_nan=True)   # degrees are not taken as metres


def test_relative_path_made_absolute_for_workers_elsewhere(tmp_path, monkeypatch):
    """A worker started in another folder opens the file the client read."""
    path = tmp_path / "dem.tif"
    ds = gdal.GetDriverByName("GTiff").Create(str(path), 24, 24, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((0, 10, 0, 240, 0, -10))
    ds.GetRasterBand(1).WriteArray(Z.astype(np.float32))
    ds = None
    monkeypatch.chdir(tmp_path)
    src = GdalSource("dem.tif")
    assert os.path.isabs(src.path)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(src)).read(0, 24, 0, 24),
                                  src.read(0, 24, 0, 24))


def test_docstrings_say_an_existing_output_is_replaced():
    for fn in (api.horizon_file, api.pointshade_file, api.multihillshade_file):
        assert "replaced" in " ".join(fn.__doc__.split()), fn.__name__


def _geographic_tif(path, values, epsg=4326):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), values.shape[1], values.shape[0], 1,
                                              gdal.GDT_Float32)
    ds.SetGeoTransform((6.0, 0.01, 0.0, 50.0, 0.0, -0.01))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(values)
    ds = None
    return str(path)


def test_an_albedo_raster_on_a_geographic_dems_grid_is_accepted(tmp_path):
    """The command line, Dask and horizon_file refused an albedo raster on a geographic DEM's
    own grid as 'in another CRS' (the dataset's axis order against the WKT's; found by
    scripts/ab_faces.py); one in another CRS is still refused."""
    z = Z * 10.0
    dem = _geographic_tif(tmp_path / "dem.tif", z.astype(np.float32))
    same = _geographic_tif(tmp_path / "alb.tif", np.full(z.shape, 0.5, np.float32))
    api.horizon_file(dem, str(tmp_path / "v.tif"), albedo_raster=same, **FAST)
    plain = tmp_path / "plain.tif"
    api.horizon_file(dem, str(plain), albedo=0.5, **FAST)
    a = gdal.Open(str(tmp_path / "v.tif")).ReadAsArray()
    b = gdal.Open(str(plain)).ReadAsArray()
    assert np.array_equal(a, b, equal_nan=True)
    other = _geographic_tif(tmp_path / "other.tif", np.full(z.shape, 0.5, np.float32), 4258)
    with pytest.raises(api.InputProblem, match="ALBEDO_RASTER.*another CRS"):
        api.horizon_file(dem, str(tmp_path / "w.tif"), albedo_raster=other, **FAST)
