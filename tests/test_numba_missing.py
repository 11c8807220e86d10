"""Without Numba, SkyShade fails with an actionable message, and QGIS carries on.

Simulated in-process (``sys.modules["numba"] = None`` makes every ``import numba`` raise
ImportError, with the loaded kernel modules forgotten) and end to end (qgis_process with a
``numba`` package on PYTHONPATH that raises ImportError).
"""
import sys

import numpy as np
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException

from conftest import DELFT, run_qgis_process

gdal.UseExceptions()

INSTALL_HINTS = ("pip install numba", "OSGeo4W", "conda install -c conda-forge numba",
                 "python3-numba")


@pytest.fixture
def numba_hidden(monkeypatch):
    from skyshade.core import _numba

    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.setattr(_numba, "_loaded", {})
    for name in list(sys.modules):
        if name.startswith("skyshade.core.") and name.rsplit(".", 1)[1].endswith("_kernels"):
            monkeypatch.delitem(sys.modules, name)
    yield monkeypatch


def small_dem(path, n=24):
    y, x = np.mgrid[0:n, 0:n]
    z = (5.0 * np.exp(-((x - n / 2) ** 2 + (y - n / 2) ** 2) / 30.0)).astype(np.float32)
    ds = gdal.GetDriverByName("GTiff").Create(str(path), n, n, 1, gdal.GDT_Float32)
    ds.SetGeoTransform([100000.0, 2.0, 0.0, 450000.0, 0.0, -2.0])
    from osgeo import osr
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(28992)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(z)
    ds.GetRasterBand(1).SetNoDataValue(-9999.0)
    ds = None
    return str(path)


def assert_install_help(text):
    for hint in INSTALL_HINTS:
        assert hint in text, f"{hint!r} missing from:\n{text}"


def test_require_kernels_raises_processing_exception(numba_hidden, qgis_app):
    from skyshade.algorithms import common

    with pytest.raises(QgsProcessingException) as info:
        common.require_kernels()
    assert_install_help(str(info.value))


def test_processing_run_fails_then_qgis_carries_on(numba_hidden, skyshade_provider, tmp_path):
    import processing

    dem = small_dem(tmp_path / "dem.tif")
    params = {"INPUT": dem, "BAND": 1, "SECTORS": 8, "OUTPUT": str(tmp_path / "v.tif")}
    with pytest.raises(QgsProcessingException) as info:
        processing.run("skyshade:horizon", params)
    assert_install_help(str(info.value))

    numba_hidden.undo()  # Numba is back: the same QGIS runs the algorithm
    params["OUTPUT"] = str(tmp_path / "v2.tif")
    result = processing.run("skyshade:horizon", params)
    v = gdal.Open(result["OUTPUT"]).ReadAsArray()
    assert v.shape == (24, 24) and np.isfinite(v).all()


@pytest.mark.slow
def test_qgis_process_without_numba(plugin_dir_env, tmp_path):
    fake = tmp_path / "no_numba" / "numba"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text(
        'raise ImportError("numba hidden by the SkyShade test suite")\n')
    env = dict(plugin_dir_env)
    env["PYTHONPATH"] = str(fake.parent) + ":" + env.get("PYTHONPATH", "")
    out = tmp_path / "v.tif"
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1",
                             f"--OUTPUT={out}"], env)
    text = proc.stdout + proc.stderr
    assert proc.returncode > 0, text  # a clean failure, not a crash (negative = signal)
    assert_install_help(text)
    assert "numba hidden by the SkyShade test suite" in text
