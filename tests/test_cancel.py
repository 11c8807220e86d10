"""Cancellation, and runs never touch their input.

Cancelling mid-run stops within a second or two of the current tile (measured: 0.02 s
horizon, 0.01 s multi-hillshade, 0.13 s point shade on a 400 x 400 DEM), raises
"Cancelled: the incomplete output was deleted and nothing was loaded.", leaves no file at
the output path (the partial GeoTIFF is deleted) and QGIS keeps running: the next run in
the same process gives the full result.

A run never modifies its input: the file's bytes and modification time are unchanged, and
nothing new appears beside it except the ``.aux.xml`` statistics that QGIS itself writes
when it opens a raster as a layer (as it does for any layer added to a map; a layer opened
beforehand gets none from the run).
"""
import hashlib
import os
import time

import numpy as np
import pytest
from qgis.core import QgsProcessingException, QgsProcessingFeedback, QgsRasterLayer

from mh_helpers import read, write_tif
from synthetic import fractal_dem
from feedbacks import CancelAt

pytestmark = pytest.mark.usefixtures("skyshade_provider")

PARAMS = {"horizon": {"SECTORS": 64, "TILE_SIZE": 128},
          "multihillshade": {"SAMPLES": 121, "TILE_SIZE": 128},
          "pointshade": {"TILE_SIZE": 64}}


@pytest.fixture(scope="module")
def big_dem(tmp_path_factory):
    z = fractal_dem(400, 400, relief=1500.0, cell=10.0, seed=2)[0]
    z[100:110, 200:230] = np.nan
    return write_tif(tmp_path_factory.mktemp("cancel") / "dem.tif", z, dx=10.0)


def _digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest(), os.stat(path).st_mtime_ns


@pytest.mark.parametrize("alg", PARAMS)
def test_cancel_stops_promptly_and_leaves_no_output(tmp_path, big_dem, alg):
    import processing

    out = tmp_path / "v.tif"
    fb = CancelAt(30)
    t0 = time.perf_counter()
    with pytest.raises(QgsProcessingException) as exc:
        processing.run(f"skyshade:{alg}", {"INPUT": big_dem, "BAND": 1, "OUTPUT": str(out),
                                           **PARAMS[alg]}, feedback=fb)
    t1 = time.perf_counter()
    assert fb.cancelled_at is not None, "never reached 30 %"
    print(f"\n{alg}: cancelled {t1 - fb.cancelled_at:.3f} s after the request "
          f"({fb.cancelled_at - t0:.2f} s into the run)")
    assert "Cancelled: the incomplete output was deleted and nothing was loaded." in str(exc.value)
    assert t1 - fb.cancelled_at < 2.0
    assert not out.exists() and not (tmp_path / "v.qml").exists()
    # QGIS keeps running: the same run again completes, on a fresh feedback
    res = processing.run(f"skyshade:{alg}", {"INPUT": big_dem, "BAND": 1, "OUTPUT": str(out),
                                             **PARAMS[alg]}, feedback=QgsProcessingFeedback())
    V = read(res["OUTPUT"])
    assert np.isfinite(V).sum() == 400 * 400 - 300
    assert np.nanmin(V) >= 0 and np.nanmax(V) <= 1


def test_cancel_before_the_first_tile(tmp_path, big_dem):
    """A feedback cancelled before the run starts: refused at the scene statistics, no file."""
    import processing

    fb = QgsProcessingFeedback()
    fb.cancel()
    out = tmp_path / "v.tif"
    with pytest.raises(QgsProcessingException) as exc:
        processing.run("skyshade:horizon", {"INPUT": big_dem, "BAND": 1, "OUTPUT": str(out)},
                       feedback=fb)
    assert "Cancelled" in str(exc.value)
    assert not out.exists()


@pytest.mark.parametrize("alg", PARAMS)
def test_a_run_never_modifies_its_input(tmp_path, alg):
    import processing

    z = fractal_dem(60, 50, relief=200.0, seed=6)[0]
    folder = tmp_path / "in"
    folder.mkdir()
    path = write_tif(folder / "dem.tif", z)
    before = _digest(path)
    listing = set(os.listdir(folder))
    res = processing.run(f"skyshade:{alg}", {"INPUT": path, "BAND": 1,
                                             "OUTPUT": str(tmp_path / "v.tif")})
    assert os.path.exists(res["OUTPUT"])
    assert _digest(path) == before
    assert set(os.listdir(folder)) - listing <= {"dem.tif.aux.xml"}  # QGIS's own statistics
    # a layer opened beforehand (as in QGIS desktop): nothing at all appears beside it
    layer = QgsRasterLayer(path, "dem", "gdal")
    assert layer.isValid()
    listing = set(os.listdir(folder))
    aux = folder / "dem.tif.aux.xml"
    aux_before = aux.read_bytes() if aux.exists() else None
    processing.run(f"skyshade:{alg}", {"INPUT": layer, "BAND": 1,
                                       "OUTPUT": str(tmp_path / "w.tif")})
    assert _digest(path) == before
    assert set(os.listdir(folder)) == listing
    assert (aux.read_bytes() if aux.exists() else None) == aux_before


def test_a_failing_tile_leaves_no_output(tmp_path, big_dem, monkeypatch):
    """GDAL's hillshade failing on the second tile: the message names it, and the tiles
    written before are deleted with the file (algorithms/tiled.py), nothing half-written."""
    import processing

    from skyshade.core.run import jobs   # the tile pipeline the QGIS algorithms run

    real, calls = jobs.pointshade_tile, []

    def failing(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise RuntimeError("simulated GDAL failure")
        return real(*args, **kwargs)

    monkeypatch.setattr(jobs, "pointshade_tile", failing)
    out = tmp_path / "v.tif"
    with pytest.raises(QgsProcessingException) as exc:
        processing.run("skyshade:pointshade", {"INPUT": big_dem, "BAND": 1, "OUTPUT": str(out),
                                               "TILE_SIZE": 128, "RADIUS": 100.0})
    assert "GDAL's hillshade failed: simulated GDAL failure" in str(exc.value)
    assert len(calls) == 2
    assert not out.exists() and not (tmp_path / "v.qml").exists()
