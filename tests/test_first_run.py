"""A first run (an empty Numba cache) says that it compiles, and how long it took: in the QGIS
log and progress text, on the command line's stderr, in the API's log (core/numba_runtime.py's
CompileWatch over Numba's "numba:compile" events); a run whose kernels are cached says nothing
of it.  scripts/cold_start.py measures what a first run costs."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from osgeo import gdal

from conftest import DELFT, make_qgis_env, run_qgis_process
from skyshade.core import numba_runtime

numba = pytest.importorskip("numba")
SAID = "compiling, first run only"


def test_a_watch_hears_a_compile_and_its_time_and_not_a_compiled_kernel():
    @numba.njit(cache=False)
    def fresh(x):
        return x + 1.0

    heard = []
    with numba_runtime.CompileWatch(lambda: heard.append(1)) as watch:
        assert fresh(1.0) == 2.0
        assert fresh(2.0) == 3.0
    assert heard == [1] and watch.compiled and watch.seconds > 0.0
    with numba_runtime.CompileWatch(lambda: heard.append(2)) as again:
        fresh(3.0)
    assert heard == [1] and not again.compiled and again.seconds == 0.0
    assert SAID in numba_runtime.compile_note(watch.seconds)


def _small_dem(path, size=40):
    src = gdal.Open(str(DELFT))
    a = src.GetRasterBand(1).ReadAsArray()[:size, :size]
    dst = gdal.GetDriverByName("GTiff").Create(str(path), size, size, 1, gdal.GDT_Float32)
    dst.SetGeoTransform(src.GetGeoTransform())
    dst.SetProjection(src.GetProjection())
    dst.GetRasterBand(1).WriteArray(a.astype(np.float32))
    dst = None
    return path


@pytest.mark.slow
def test_the_command_line_says_it_compiles_on_a_cold_cache_only(tmp_path):
    from test_cli import BOOT
    dem = _small_dem(tmp_path / "dem.tif")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))

    def run(name, *extra):
        return subprocess.run([sys.executable, "-c", BOOT, "horizon", str(dem),
                               str(tmp_path / name), "--sectors", "8", *extra],
                              capture_output=True, text=True, env=env, timeout=900,
                              stdin=subprocess.DEVNULL)
    cold = run("a.tif")
    assert cold.returncode == 0, cold.stderr
    said = [line for line in cold.stderr.splitlines() if SAID in line]
    assert len(said) == 2, cold.stderr          # when it begins, and the log's time at the end
    assert re.search(rf"{SAID}, took \d+\.\d s", said[1]), said[1]
    warm = run("b.tif")
    assert warm.returncode == 0 and SAID not in warm.stderr, warm.stderr
    quiet = run("c.tif", "-q")
    assert quiet.returncode == 0 and quiet.stderr == ""


@pytest.mark.slow
def test_qgis_process_says_it_compiles_on_a_cold_cache_only(tmp_path):
    dem = _small_dem(tmp_path / "dem.tif")
    env = make_qgis_env(tmp_path / "qgis")
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "cache")
    enable = run_qgis_process(["plugins", "enable", "skyshade"], env)
    assert enable.returncode == 0, enable.stdout + enable.stderr
    args = ["run", "skyshade:horizon", f"--INPUT={dem}", "--BAND=1", "--SECTORS=8"]
    cold = run_qgis_process(args + [f"--OUTPUT={tmp_path / 'a.tif'}"], env, timeout=900)
    text = cold.stdout + cold.stderr
    assert cold.returncode == 0, text
    assert f"{SAID}…" in text and f"{SAID}, took" in text, text
    warm = run_qgis_process(args + [f"--OUTPUT={tmp_path / 'b.tif'}"], env)
    assert warm.returncode == 0 and SAID not in warm.stdout + warm.stderr
