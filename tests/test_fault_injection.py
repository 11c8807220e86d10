"""Fault injection: runs killed at random points never leave a damaged destination.

A child Python process runs ``processing.run("skyshade:horizon", ...)`` onto the same
destination over and over; the test kills it with SIGTERM or SIGKILL at a random moment
(20 times in all, seeded). After each kill the destination must hold either the previous
file (byte for byte) or a complete, correct raster; after SIGTERM no temporary file is
left; after SIGKILL at most a temporary file, which the next run neither trips over nor
keeps. Main failed this: SIGTERM left a 548-byte all-nodata GeoTIFF at the destination.

A damaged Numba cache (the kernels' pickles overwritten with noise) is answered with the
folder to delete, not an unpickling traceback.
"""
import hashlib
import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from osgeo import gdal, osr

from synthetic import fractal_dem

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TESTS = os.path.join(ROOT, "tests")
gdal.UseExceptions()

CHILD = textwrap.dedent("""
    import sys
    sys.path.insert(0, {tests!r})
    import _pkg  # noqa: F401  (the repository root as package skyshade)
    from qgis.core import QgsApplication
    app = QgsApplication([], False)
    app.initQgis()
    sys.path.append("/usr/share/qgis/python/plugins")
    from processing.core.Processing import Processing
    Processing.initialize()
    import processing
    import skyshade
    plugin = skyshade.classFactory(None)
    plugin.initProcessing()
    params = {params!r}
    once = len(sys.argv) > 1
    print("READY", flush=True)
    while True:
        processing.run("skyshade:horizon", params)
        print("DONE", flush=True)
        if once:
            break
""")


def _dem(path, n=160):
    z = fractal_dem(n, n, relief=300.0, cell=10.0, seed=9)[0]
    ds = gdal.GetDriverByName("GTiff").Create(str(path), n, n, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((400000.0, 10.0, 0.0, 3800000.0, 0.0, -10.0))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32611)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).SetNoDataValue(-9999.0)
    ds.GetRasterBand(1).WriteArray(z.astype(np.float32))
    ds = None
    return str(path)


def _child(tmp_path, params, once=False):
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(tests=TESTS, params=params))
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.setdefault("NUMBA_CACHE_DIR", os.path.join(ROOT, "build", "numba-cache"))
    return subprocess.Popen([sys.executable, str(script)] + (["once"] if once else []),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=str(tmp_path))


def _wait_for(proc, word, timeout=120):
    t0 = time.time()
    while time.time() - t0 < timeout:
        line = proc.stdout.readline()
        if not line:
            break
        if line.strip() == word:
            return time.time() - t0
    proc.kill()
    raise AssertionError(f"child never said {word}: {proc.stderr.read()[-3000:]}")


def _digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _band(path):
    ds = gdal.Open(str(path))
    a = ds.GetRasterBand(1).ReadAsArray().astype(np.float64)
    ds = None
    return a


def _temporaries(folder):
    return sorted(n for n in os.listdir(folder) if ".skyshade-tmp-" in n)


@pytest.mark.slow
def test_killed_runs_leave_the_previous_file_or_a_complete_one(tmp_path):
    dem = _dem(tmp_path / "dem.tif")
    out = tmp_path / "out" / "v.tif"
    out.parent.mkdir()
    params = {"INPUT": dem, "BAND": 1, "SECTORS": 16, "TILE_SIZE": 48, "OUTPUT": str(out)}

    # the previous file (other settings), and the complete raster a finished run writes
    proc = _child(tmp_path, dict(params, SECTORS=8), once=True)
    assert proc.wait(300) == 0, proc.stderr.read()[-3000:]
    previous = _digest(out)
    proc = _child(tmp_path, dict(params, OUTPUT=str(tmp_path / "expected.tif")), once=True)
    _wait_for(proc, "READY")
    t_run = _wait_for(proc, "DONE")
    assert proc.wait(60) == 0
    expected = _band(tmp_path / "expected.tif")

    rng = random.Random(14)
    outcomes = {"previous": 0, "complete": 0}
    kills = [signal.SIGTERM, signal.SIGKILL] * 10
    rng.shuffle(kills)
    for sig in kills:
        proc = _child(tmp_path, params)
        _wait_for(proc, "READY")
        time.sleep(rng.uniform(0.0, 3.0 * t_run))
        proc.send_signal(sig)
        proc.wait(60)
        proc.stdout.close()
        proc.stderr.close()
        assert proc.returncode in (-sig, 0), (sig, proc.returncode)
        assert out.exists(), "the destination vanished"
        if _digest(out) == previous:
            outcomes["previous"] += 1
        else:
            got = _band(out)
            assert np.array_equal(got, expected), f"damaged destination after {sig!r}"
            outcomes["complete"] += 1
        mine = [n for n in _temporaries(out.parent) if f"-tmp-{proc.pid}-" in n]
        if sig == signal.SIGTERM:
            assert mine == [], mine  # the handler deleted them before dying
        else:
            assert len(mine) <= 1, mine  # SIGKILL: at most the one being written
    # the next run succeeds, and removes what a SIGKILL left
    proc = _child(tmp_path, params, once=True)
    assert proc.wait(300) == 0, proc.stderr.read()[-3000:]
    assert np.array_equal(_band(out), expected)
    assert _temporaries(out.parent) == []
    assert sum(outcomes.values()) == len(kills)


@pytest.mark.slow
def test_damaged_numba_cache_names_the_folder_to_delete(tmp_path):
    # the cache this run uses (make test: build/numba-cache; a matrix root has its own), in
    # the folder of this version and these sources (core/numba_runtime.key_cache_dir; a keyed
    # NUMBA_CACHE_DIR, as it is handed down once this process has loaded a kernel, counts
    # from its base)
    from skyshade.core.numba_runtime import cache_folder
    base = os.path.normpath(os.environ.get("NUMBA_CACHE_DIR")
                            or os.path.join(ROOT, "build", "numba-cache"))
    if os.path.basename(base).startswith("skyshade-"):
        base = os.path.dirname(base)
    keyed = cache_folder()
    cache = os.path.join(base, keyed)
    if not os.path.isdir(cache) or not any(n.startswith("core_") for _, dirs, _ in os.walk(cache)
                                           for n in dirs):
        pytest.skip("no compiled kernels of these sources cached yet")
    damaged = tmp_path / "numba-cache"
    shutil.copytree(cache, damaged / keyed)   # where the child's key_cache_dir looks
    for folder, _, files in os.walk(damaged):
        for name in files:
            if name.endswith(".nbc"):
                with open(os.path.join(folder, name), "wb") as f:
                    f.write(os.urandom(40))
    dem = _dem(tmp_path / "dem.tif", 32)
    script = tmp_path / "run.py"
    script.write_text(CHILD.format(tests=TESTS, params={
        "INPUT": dem, "BAND": 1, "SECTORS": 8, "OUTPUT": str(tmp_path / "v.tif")}))
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", NUMBA_CACHE_DIR=str(damaged))
    proc = subprocess.run([sys.executable, str(script), "once"], capture_output=True,
                          text=True, env=env, timeout=300)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    assert "Numba's cache of the compiled SkyShade kernels is damaged" in text
    assert f"Delete the folder '{damaged}" in text
    assert not os.path.exists(tmp_path / "v.tif")


@pytest.mark.slow
def test_killed_command_line_runs_leave_the_previous_files_or_complete_ones(tmp_path):
    """The ``skyshade`` command (cli.py, core/run/rasters.py's writer) killed at random moments,
    with two outputs: each destination holds its previous file or the complete new one, the
    two never mixed (both previous or both new: committed together); after SIGTERM no
    temporary file and exit 143 (or 0: finished first); the next run removes what a SIGKILL
    left."""
    from test_cli import BOOT

    dem = _dem(tmp_path / "dem.tif")
    out = tmp_path / "out"
    out.mkdir()
    v, s = out / "v.tif", out / "s.tif"
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", os.path.join(ROOT, "build", "numba-cache"))

    def command(sectors, dst_v=v, dst_s=s):
        return [sys.executable, "-c", BOOT, "horizon", dem, str(dst_v), "--sky-view", str(dst_s),
                "--sectors", str(sectors), "--tile-size", "48", "--radius", "200", "-q"]

    def run(sectors, **kw):
        p = subprocess.run(command(sectors, **kw), capture_output=True, text=True, env=env,
                           timeout=600)
        assert p.returncode == 0, p.stderr[-3000:]

    run(8)
    previous = (_digest(v), _digest(s))
    t0 = time.time()
    run(16, dst_v=tmp_path / "ev.tif", dst_s=tmp_path / "es.tif")
    t_run = time.time() - t0
    expected = (_band(tmp_path / "ev.tif"), _band(tmp_path / "es.tif"))

    rng = random.Random(25)
    kills = [signal.SIGTERM, signal.SIGKILL] * 5
    rng.shuffle(kills)
    outcomes = {"previous": 0, "complete": 0}
    for sig in kills:
        proc = subprocess.Popen(command(16), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True, env=env)
        time.sleep(rng.uniform(0.2, 1.2) * t_run)
        proc.send_signal(sig)
        err = proc.communicate(timeout=300)[1]
        allowed = (0, -sig) if sig == signal.SIGKILL else (0, 128 + sig, -sig)  # -sig: early
        assert proc.returncode in allowed, (sig, proc.returncode, err[-2000:])
        assert "Traceback" not in err and "Exception ignored" not in err, err[-2000:]
        now = (_digest(v), _digest(s))
        if now == previous:
            outcomes["previous"] += 1
        else:
            assert now[0] != previous[0] and now[1] != previous[1], "one output committed alone"
            assert np.array_equal(_band(v), expected[0]), f"damaged V after {sig!r}"
            assert np.array_equal(_band(s), expected[1]), f"damaged sky view after {sig!r}"
            outcomes["complete"] += 1
            run(8)                         # the previous files again, for the next kill
            previous = (_digest(v), _digest(s))
        mine = [n for n in _temporaries(out) if f"-tmp-{proc.pid}-" in n]
        if sig == signal.SIGTERM:
            assert mine == [], mine
        else:
            assert len(mine) <= 4, mine     # the two outputs (and their probes) at most
    run(16)
    assert np.array_equal(_band(v), expected[0]) and np.array_equal(_band(s), expected[1])
    assert _temporaries(out) == []
    assert sum(outcomes.values()) == len(kills)


@pytest.mark.slow
def test_sigterm_to_pointshade_through_qgis_leaves_no_temporary(tmp_path):
    """Issue 25: a SIGTERM to a pointshade run through QGIS left a '.sun_nc...' temporary.
    Every temporary a run makes (the output's, its creation-options probe's, the folder
    probe's) is this process's and is deleted by the handler; what a SIGKILL leaves goes
    with the next run."""
    dem = _dem(tmp_path / "dem.tif", 240)
    out = tmp_path / "out" / "sun_nc.tif"
    out.parent.mkdir()
    params = {"INPUT": dem, "BAND": 1, "AZIMUTH": 300.0, "ALTITUDE": 20.0, "TILE_SIZE": 48,
              "OUTPUT": str(out)}
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(tests=TESTS, params=params).replace(
        '"skyshade:horizon"', '"skyshade:pointshade"'))
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.setdefault("NUMBA_CACHE_DIR", os.path.join(ROOT, "build", "numba-cache"))
    rng = random.Random(7)
    for _ in range(4):
        proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=env, cwd=str(tmp_path))
        _wait_for(proc, "READY")
        time.sleep(rng.uniform(0.0, 2.0))
        proc.send_signal(signal.SIGTERM)
        proc.wait(120)
        proc.stdout.close()
        proc.stderr.close()
        assert proc.returncode in (-signal.SIGTERM, 0), proc.returncode
        assert [n for n in _temporaries(out.parent) if f"-tmp-{proc.pid}-" in n] == []
    assert _temporaries(out.parent) == []
