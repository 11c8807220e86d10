"""BAND may be left out everywhere (qgis_process, processing.run, models) and means band 1;
a given band is still the one read. QGIS 3.22 refused a mandatory BAND left out even though it
has a default ("mandatory parameters were not specified BAND")."""
import numpy as np
import pytest
from osgeo import gdal

from conftest import DELFT, run_qgis_process
from test_plugin import expected_algorithms

SHADERS = [n for n in ("horizon", "multihillshade", "pointshade") if n in expected_algorithms()]
FAST = {"multihillshade": {"SAMPLES": 25}, "horizon": {"SECTORS": 8}}


def read(path):
    ds = gdal.Open(str(path))  # held while its band is read
    return ds.GetRasterBand(1).ReadAsArray().astype(np.float64)


def two_band_dem(path):
    """Band 1: Delft's heights; band 2: the same heights mirrored left to right."""
    src = gdal.Open(str(DELFT))
    z = src.GetRasterBand(1).ReadAsArray()
    nodata = src.GetRasterBand(1).GetNoDataValue()
    ds = gdal.GetDriverByName("GTiff").Create(str(path), src.RasterXSize, src.RasterYSize, 2,
                                              gdal.GDT_Float32)
    ds.SetGeoTransform(src.GetGeoTransform())
    ds.SetProjection(src.GetProjection())
    for i, a in ((1, z), (2, z[:, ::-1])):
        band = ds.GetRasterBand(i)
        if nodata is not None:
            band.SetNoDataValue(nodata)
        band.WriteArray(a)
    ds = None
    return path


@pytest.mark.parametrize("name", SHADERS)
def test_processing_run_without_band_reads_band_1(skyshade_provider, tmp_path, name):
    import processing

    dem = two_band_dem(tmp_path / "dem2.tif")
    common = {"INPUT": str(dem), **FAST.get(name, {})}
    default = processing.run(f"skyshade:{name}", {**common, "OUTPUT": str(tmp_path / "d.tif")})
    one = processing.run(f"skyshade:{name}", {**common, "BAND": 1,
                                               "OUTPUT": str(tmp_path / "b1.tif")})
    two = processing.run(f"skyshade:{name}", {**common, "BAND": 2,
                                               "OUTPUT": str(tmp_path / "b2.tif")})
    a, b, c = read(default["OUTPUT"]), read(one["OUTPUT"]), read(two["OUTPUT"])
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(np.nan_to_num(b), np.nan_to_num(c))  # BAND=2 is band 2


@pytest.mark.slow
def test_qgis_process_without_band(plugin_dir_env, skyshade_provider, tmp_path):
    """The issue's command: qgis_process run skyshade:horizon --INPUT=dem.tif --OUTPUT=v.tif."""
    import processing

    out = tmp_path / "v.tif"
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--SECTORS=8",
                             f"--OUTPUT={out}"], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    ref = processing.run("skyshade:horizon", {"INPUT": str(DELFT), "BAND": 1, "SECTORS": 8,
                                              "OUTPUT": str(tmp_path / "ref.tif")})
    np.testing.assert_allclose(read(out), read(ref["OUTPUT"]), rtol=0, atol=1e-6)
