"""GDAL's error mode is set around SkyShade's own GDAL calls and never for the process
(core/gdal_errors.py): in QGIS, ``gdal.UseExceptions()`` at import would change how GDAL
reports errors to every other plugin.  Importing every production module, API runs (arrays
and files, a failing one too) and processing.run of the algorithms leave
``gdal.GetUseExceptions()`` as it was, 0 or 1, while the code that relies on GDAL's
exceptions still gets them (a truncated DEM is a clear message with the mode 0 too)."""
import os
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest
from osgeo import gdal

import _pkg
from mh_helpers import write_tif
from synthetic import fractal_dem
from test_layout import module_name, production_files

from skyshade.core import gdal_errors

Z = fractal_dem(40, 40, relief=60.0, cell=10.0, seed=5)[0]


def set_mode(on):
    (gdal.UseExceptions if on else gdal.DontUseExceptions)()


@pytest.fixture
def mode():
    """set_mode, and the suite's mode put back after the test."""
    was = gdal.GetUseExceptions()
    yield set_mode
    set_mode(was)


@pytest.mark.parametrize("before", [0, 1])
def test_blocks_set_the_mode_and_restore_it(mode, before, tmp_path):
    mode(before)
    missing = str(tmp_path / "missing.tif")
    with gdal_errors.raising() as g:
        assert g is gdal and gdal.GetUseExceptions() == 1
        with pytest.raises(RuntimeError):
            gdal.Open(missing)
        with gdal_errors.quiet():
            assert gdal.GetUseExceptions() == 0
            assert gdal.Open(missing) is None
        assert gdal.GetUseExceptions() == 1
    assert gdal.GetUseExceptions() == before

    @gdal_errors.raising()
    def fails():
        assert gdal.GetUseExceptions() == 1
        raise KeyError("left by an exception")
    for _ in range(2):   # a decorator: a block each call
        with pytest.raises(KeyError):
            fails()
        assert gdal.GetUseExceptions() == before


def test_threads_get_the_mode_they_asked_for(mode, tmp_path):
    """Blocks of several threads at once, raising and quiet, each sees its own mode and the
    process's is the same afterwards."""
    mode(0)
    missing = str(tmp_path / "missing.tif")
    wrong = []

    def work():
        for _ in range(200):
            with gdal_errors.raising():
                try:
                    gdal.Open(missing)
                    wrong.append("no exception in raising()")
                except RuntimeError:
                    pass
                with gdal_errors.quiet():
                    if gdal.Open(missing) is not None or gdal.GetUseExceptions():
                        wrong.append("exceptions in quiet()")
    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not wrong, wrong[:3]
    assert gdal.GetUseExceptions() == 0


#: imported, in this order, by the child process (``__main__`` runs the command line)
MODULES = [module_name(rel) for rel in production_files() if rel != "__main__.py"]

CHILD = """
import sys
sys.path.insert(0, {tests!r})
import _pkg
import importlib
from osgeo import gdal
(gdal.UseExceptions if {before} else gdal.DontUseExceptions)()
import numpy as np

def same(what):
    assert gdal.GetUseExceptions() == {before}, what + " changed GDAL's mode"

for name in {modules!r}:
    importlib.import_module(name)
    same("importing " + name)
import skyshade
z = np.load({z!r})
skyshade.horizon(z, cell_size=10.0, sectors=8, sky_view=True)
same("skyshade.horizon")
skyshade.multihillshade(z, cell_size=10.0, samples=9)
same("skyshade.multihillshade (GDAL's hillshade)")
skyshade.horizon_file({dem!r}, {out!r}, sectors=8, sky_view={svf!r})
same("skyshade.horizon_file")
try:
    skyshade.horizon_file({missing!r}, {out!r}, sectors=8)
except skyshade.InputProblem as exc:
    assert "GDAL cannot read" in str(exc), exc
else:
    raise AssertionError("a missing DEM was read")
same("a failing skyshade.horizon_file")
print("same mode")
"""


@pytest.mark.parametrize("before", [0, 1])
def test_imports_and_api_runs_leave_the_mode(before, tmp_path):
    np.save(tmp_path / "z.npy", Z)
    dem = write_tif(tmp_path / "dem.tif", Z, dx=10.0)
    code = CHILD.format(tests=os.path.dirname(_pkg.__file__), before=before, modules=MODULES,
                        z=str(tmp_path / "z.npy"), dem=dem, out=str(tmp_path / "v.tif"),
                        svf=str(tmp_path / "svf.tif"), missing=str(tmp_path / "missing.tif"))
    p = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                       text=True, cwd=tmp_path, timeout=600)
    assert p.returncode == 0 and "same mode" in p.stdout, p.stdout + p.stderr
    assert os.path.exists(tmp_path / "v.tif") and os.path.exists(tmp_path / "svf.tif")


@pytest.mark.parametrize("before", [0, 1])
def test_processing_runs_leave_the_mode(skyshade_provider, mode, before, tmp_path):
    import processing
    from qgis.core import QgsProcessingException

    dem = write_tif(tmp_path / "dem.tif", Z, dx=10.0)
    bad = write_tif(tmp_path / "bad.tif", fractal_dem(200, 200, relief=80.0, cell=10.0,
                                                      seed=4)[0])
    with open(bad, "r+b") as f:
        f.truncate(os.path.getsize(bad) // 2)
    mode(before)
    res = processing.run("skyshade:horizon", {"INPUT": dem, "BAND": 1, "SECTORS": 8,
                                              "OUTPUT": str(tmp_path / "v.tif"),
                                              "SKY_VIEW": str(tmp_path / "svf.tif")})
    assert os.path.exists(res["OUTPUT"]) and gdal.GetUseExceptions() == before
    processing.run("skyshade:multihillshade", {"INPUT": dem, "BAND": 1, "SAMPLES": 9,
                                               "OUTPUT": str(tmp_path / "m.tif")})
    assert gdal.GetUseExceptions() == before
    # GDAL's exceptions where the code relies on them, with the mode 0 too: a clear message
    with pytest.raises(QgsProcessingException, match="truncated or damaged"):
        processing.run("skyshade:horizon", {"INPUT": bad, "BAND": 1, "SECTORS": 8,
                                            "OUTPUT": str(tmp_path / "bad_v.tif")})
    assert gdal.GetUseExceptions() == before
    assert not os.path.exists(tmp_path / "bad_v.tif")
