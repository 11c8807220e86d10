"""Tiles as Dask tasks (cluster.py): a real `dask scheduler` and two `dask worker`
processes on localhost (random ports), and a LocalCluster, against the run in one process
and the QGIS algorithm; one worker killed mid-run; a cancelled run leaves nothing.

The workers import the repository as ``skyshade`` by preloading tests/_pkg.py (so that
Numba's cache, keyed by the kernels' paths, is the one this suite compiled)."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from osgeo import gdal, osr

from conftest import DELFT, ROOT

distributed = pytest.importorskip("distributed")

from skyshade.core.run import api  # noqa: E402
from skyshade.cluster import DaskExecutor  # noqa: E402

PRELOAD = "_pkg"   # by name from tests/ on PYTHONPATH (a preloaded file is copied elsewhere)
DASK = shutil.which("dask", path=os.path.dirname(sys.executable)) or "dask"


def _env():
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))
    env["DASK_DISTRIBUTED__WORKER__PRELOAD"] = json.dumps([PRELOAD])
    env["DASK_DISTRIBUTED__SCHEDULER__PRELOAD"] = json.dumps([PRELOAD])  # it unpickles tasks
    env["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT / "tests")] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    env["NUMBA_NUM_THREADS"] = "1"   # two one-thread workers on this machine's cores
    return env


class Cluster:
    """`dask scheduler` + N `dask worker` processes, each in its own process group."""

    def __init__(self, tmp_path, n=2):
        self.file = tmp_path / "scheduler.json"
        self.procs = [subprocess.Popen([DASK, "scheduler", "--port", "0", "--no-dashboard",
                                        "--scheduler-file", str(self.file)], env=_env(),
                                       start_new_session=True, stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)]
        deadline = time.time() + 60
        while not self.file.exists() and time.time() < deadline:
            time.sleep(0.2)
        time.sleep(0.3)
        self.address = json.loads(self.file.read_text())["address"]
        self.workers = [subprocess.Popen([DASK, "worker", self.address, "--nthreads", "1",
                                          "--no-dashboard"],
                                         env=_env(), start_new_session=True,
                                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                        for _ in range(n)]
        self.procs += self.workers
        with distributed.Client(self.address, timeout=60) as c:
            c.wait_for_workers(n, timeout=120)

    def kill_worker(self, i=0):
        os.killpg(self.workers[i].pid, signal.SIGKILL)

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("dask"))
    yield c
    c.close()


def _read(path):
    ds = gdal.Open(str(path))
    return np.stack([ds.GetRasterBand(i + 1).ReadAsArray() for i in range(ds.RasterCount)])


def _synthetic(path, n, cell=1.0, relief=300.0):
    from synthetic import spectral_fractal
    z = spectral_fractal(n, n, seed=4, relief=relief).astype(np.float32)
    ds = gdal.GetDriverByName("GTiff").Create(str(path), n, n, 1, gdal.GDT_Float32,
                                              ["TILED=YES", "COMPRESS=DEFLATE"])
    ds.SetGeoTransform((500000.0, cell, 0.0, 5600000.0, 0.0, -cell))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25832)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(z)
    ds = None
    return path


# starts a Dask cluster (worker processes): make test-slow
@pytest.mark.slow
def test_scheduler_equals_qgis_on_a_shipped_dem(skyshade_provider, cluster, tmp_path):
    """Delft with a 30 m radius: 4 tiles on the two workers, bit-identical to processing.run."""
    import processing
    processing.run("skyshade:horizon", {"INPUT": str(DELFT), "OUTPUT": str(tmp_path / "q.tif"),
                                        "SKY_VIEW": str(tmp_path / "qs.tif"), "RADIUS": 30.0,
                                        "TILE_SIZE": 64, "SECTORS": 16})
    ex = DaskExecutor(scheduler=cluster.address)
    try:
        log = api.horizon_file(str(DELFT), str(tmp_path / "d.tif"), sky_view=str(
            tmp_path / "ds.tif"), radius=30.0, tile_size=64, sectors=16, executor=ex)
    finally:
        ex.close()
    assert ex.moved["tiles"] >= 4, log
    assert np.array_equal(_read(tmp_path / "q.tif"), _read(tmp_path / "d.tif"))
    assert np.array_equal(_read(tmp_path / "qs.tif"), _read(tmp_path / "ds.tif"))


# starts a Dask cluster (worker processes): make test-slow
@pytest.mark.slow
def test_cancel_leaves_nothing(cluster, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    ex = DaskExecutor(scheduler=cluster.address)
    try:
        with pytest.raises(InterruptedError):
            api.horizon_file(str(DELFT), str(out / "v.tif"), radius=30.0, tile_size=64,
                             sectors=16, executor=ex, progress=lambda f: f > 0)
    finally:
        ex.close()
    assert list(out.iterdir()) == []


# starts a Dask cluster (worker processes): make test-slow
@pytest.mark.slow
def test_local_cluster_from_the_command_line(tmp_path):
    from test_cli import BOOT
    p = subprocess.run([sys.executable, "-c", BOOT, "horizon", str(DELFT), str(tmp_path / "w.tif"),
                        "--radius", "30", "--tile-size", "64", "--sectors", "16", "--workers",
                        "2"], capture_output=True, text=True, env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    api.horizon_file(str(DELFT), str(tmp_path / "s.tif"), radius=30.0, tile_size=64, sectors=16)
    assert np.array_equal(_read(tmp_path / "w.tif"), _read(tmp_path / "s.tif"))
    assert sorted(x.name for x in tmp_path.iterdir()) == ["s.tif", "w.tif"]


def test_scheduler_that_is_not_there(tmp_path):
    from skyshade.core.run.planning import InputProblem
    with pytest.raises(InputProblem, match="--scheduler: no Dask scheduler answers"):
        DaskExecutor(scheduler="tcp://127.0.0.1:9", timeout=2)


@pytest.mark.slow
@pytest.mark.parametrize("n", [int(os.environ.get("SKYSHADE_CLUSTER_N", "4000"))])
def test_synthetic_with_a_worker_killed(skyshade_provider, tmp_path, n, monkeypatch):
    """An n x n synthetic DEM (1 m, 300 m relief) at the default tolerance, the far field
    forced (core.horizon.far_field.MIN_CELLS lowered; 4,000^2 is below where it starts), 8
    sectors: the two-worker cluster, one worker killed after the first tile arrives, gives
    the QGIS algorithm's output to 1e-6, as the run without a kill does, and nothing else is
    left in the folder.  The workers make their windows of the first pyramid level from
    their own reads (core/horizon/pyramid.py); the client sent none of it."""
    import processing
    from skyshade.core.horizon import far_field
    monkeypatch.setattr(far_field, "MIN_CELLS", 0)
    dem = _synthetic(tmp_path / "dem.tif", n)
    out = tmp_path / "out"
    out.mkdir()
    processing.run("skyshade:horizon", {"INPUT": str(dem), "OUTPUT": str(out / "q.tif"),
                                        "SECTORS": 8})
    c = Cluster(tmp_path)
    killed = []

    def progress(f):
        if not killed and f > 0:
            c.kill_worker(0)
            killed.append(f)
        return False
    try:
        ex = DaskExecutor(scheduler=c.address)
        log = api.horizon_file(str(dem), str(out / "whole.tif"), executor=ex, sectors=8)
        log_killed = api.horizon_file(str(dem), str(out / "killed.tif"), executor=ex,
                                      progress=progress, sectors=8)
        ex.close()
    finally:
        c.close()
    assert killed and killed[0] < 1.0 and ex.moved["tiles"] > 2, log_killed
    assert "Far field" in log
    # the first level (2 x 2 blocks) stayed with the workers: the client held and sent
    # only the coarser levels' windows
    assert ex.moved["pyramid_bytes"] * 8 < n * n and ex.moved["window_bytes"] > 0, ex.moved
    q = _read(out / "q.tif")
    for name in ("whole.tif", "killed.tif"):
        np.testing.assert_allclose(_read(out / name), q, atol=1e-6, rtol=0, err_msg=name)
    assert sorted(x.name for x in out.iterdir()) == ["killed.tif", "q.qml", "q.tif", "whole.tif"]
