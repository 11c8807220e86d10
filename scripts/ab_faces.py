"""A/B of every output through every face: this checkout against a base commit (issue 23).

    python scripts/ab_faces.py                        # against main, every face, every DEM
    python scripts/ab_faces.py --base HEAD~3 --quick  # the two smallest DEMs
    python scripts/ab_faces.py --faces cli,qgis_process --dems delft colorado --keep
    python scripts/ab_faces.py --runs horizon_sky --jobs 2   # the two trees side by side
    python scripts/ab_faces.py --list                 # the runs, without running them

Run it with the venv's Python (Numba, Dask, rioxarray; QGIS's own modules come from the
system).  The base commit is exported (``git archive``) to ``--base-dir``
(``$TMPDIR/ab_faces_base/pkg/skyshade``, re-exported when the base moves, every file's time
made from its contents so that Numba's cache, keyed by a kernel's path and file time, serves
a later base whose kernels did not change); this checkout, as it is on disk (uncommitted
changes included), is linked as ``build/ab_faces/pkg/skyshade``.  Each tree runs in its own
processes (its folder ``pkg`` first on PYTHONPATH, its own NUMBA_CACHE_DIR and QGIS
profile), so the two trees' modules never mix.  Only SkyShade's public faces are used, so the
script keeps working whatever the module layout:

* ``cli``: ``python -m skyshade ALGORITHM ...`` (qgis made unimportable, as for a pip user),
  one process per run;
* ``dask``: the same command with ``--scheduler`` to one 2-worker LocalCluster per tree
  (``--workers 2`` for horizon_far, whose environment the client must see);
* ``api``: ``skyshade.horizon / pointshade / multihillshade`` on NumPy arrays read with GDAL
  (``geotransform``, ``crs``, ``nodata`` of the file; ALBEDO_RASTER as an array);
* ``dataarray``: the same functions on ``rioxarray.open_rasterio`` DataArrays;
* ``dataarray_dask``: the same on chunked (Dask-backed) DataArrays, the outputs of a call
  computed together with ``dask.compute``;
* ``qgis``: ``processing.run("skyshade:...")`` in a headless QgsApplication with the plugin's
  provider registered (``classFactory(None).initProcessing()``, as qgis_process does);
* ``qgis_process``: ``qgis_process.bin run skyshade:...`` (QT_QPA_PLATFORM=offscreen,
  QGIS_PLUGINPATH = the tree's ``pkg`` folder, a profile of its own with the plugin
  enabled, the venv's site-packages on PYTHONPATH), one process per run.

The runs (``--list`` prints them, ``--runs`` picks some), on each DEM of data/ (or
``--dems``: parts of names or paths; ``--quick``: luxembourg and delft):

* ``horizon_all``: skyshade:horizon, 16 sectors, every output: OUTPUT (V), SKY_VIEW,
  HORIZONS, POSITIVE_OPENNESS, NEGATIVE_OPENNESS, SKY_VIEW_COSINE and the HORIZONS_GRASS
  folder (HORIZON_STEP 45: 8 maps);
* ``horizon_sky``: SKY 'overcast:0.3;spot:315,45,50,1' (one band; a sky without rgb= is one
  band), an ALBEDO_RASTER made on the DEM's grid (0.15..0.85, some NaN and nodata cells),
  SHADOW_WEIGHT 0.2, SKY_VIEW and both openness outputs, TOLERANCE 0.02, TILE_SIZE 128;
* ``horizon_tiles``: a coloured sky (3 bands), SECTOR_VALUE 2, ALBEDO 0.3 with
  INTERREFLECTION, Z_FACTOR 2, RADIUS 12 cells, TILE_SIZE 64 (several tiles, the direct
  march), OUTPUT, SKY_VIEW_COSINE, HORIZONS;
* ``horizon_far``: 16 sectors, TILE_SIZE 128 with the far field forced on every raster
  (SKYSHADE_FAR_FIELD_MIN_CELLS=0 in the run's environment), OUTPUT and SKY_VIEW;
* ``pointshade``: AZIMUTH 300, ALTITUDE 30, TILE_SIZE 128;
* ``multihillshade``: SAMPLES 25 (shadows on), SHADOW_WEIGHT 0.2, TILE_SIZE 128.

Table 1, the base against this checkout (a row per face and run, a column per DEM):
every file a run wrote (the same names); every raster's every band bit for bit
(``np.array_equal``, NaN equal to NaN, the raw stored values, nodata included), its data
type, size, band count, geotransform, CRS, nodata, band descriptions and metadata; the
.qml beside it (parsed: Qt writes XML attributes in a random order); the array faces'
values, dtype and shape, and the DataArrays' dims, coords (values and attrs), name and
attrs.  "identical"; "same refusal" where both trees refused the run with the same message
(and wrote nothing); else "DIFF" or "FAILED", listed below the table with the largest
|difference| and the number of cells that differ (NaN against a number counted) per output.

Table 2, the faces against each other within this checkout (the CLI the reference, nodata
as NaN): the largest |difference| over the run's outputs, in brackets the cells beyond
``--cross-tol`` (1e-6) or NaN against a number; then CLI ``skyshade horizon --sky ...``
with both openness outputs against qgis_process (horizon_sky), per output, which the issue
wants equal to 1e-6.

Exit status 0: every output of every face identical to the base's and every face agreeing
with the CLI; 1: some output not identical to the base's (or a run failed in one tree);
3: identical to the base, but the faces disagree (or a run fails in some faces only);
2: bad arguments.  Main at 817e94e6 exits 3: on a geographic DEM (colorado, luxembourg) the
CLI, Dask and file API refuse horizon_sky's ALBEDO_RASTER ("in another CRS than the DEM",
even for the DEM itself as its albedo: core/rasters.py AlbedoSource compares the DEM's
GetSpatialRef(), axis mapping [2, 1], with the WKT imported anew, [1, 2]) where QGIS,
qgis_process and the array API run it.

Work files in ``--work`` (build/ab_faces/: the checkout's link, Numba cache, QGIS profile,
the albedo rasters and outputs; ``--keep`` keeps the outputs, deleted by default).  One A/B
at a time per --base-dir (a lock).  Runtime, 2 cores shared with other work, warm caches:
every face and DEM 402 s (load 1.5; 7 faces x 24 runs x 2 trees), ``--quick`` about 2
minutes; under load 3-4 with a base to compile, 16 minutes.  ``--jobs 2``
runs the two trees side by side; ``--threads 1`` (NUMBA_NUM_THREADS) is steadier on a
loaded machine.  A base whose core changed compiles its kernels once (a few minutes more).
"""
import argparse
import concurrent.futures
import fcntl
import json
import os
import pathlib
import resource
import shutil
import site
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
FACES = ("cli", "dask", "api", "dataarray", "dataarray_dask", "qgis", "qgis_process")
INNER_FACES = ("api", "dataarray", "dataarray_dask", "qgis")
QUICK_DEMS = ("luxembourg", "delft")
QGIS_PROCESS = "/usr/bin/qgis_process.bin"
#: the outputs of skyshade:horizon that are folders
FOLDERS = ("HORIZONS_GRASS",)
HORIZON_OUTPUTS = ("OUTPUT", "SKY_VIEW", "HORIZONS", "POSITIVE_OPENNESS", "NEGATIVE_OPENNESS",
                   "SKY_VIEW_COSINE", "HORIZONS_GRASS")
#: the HorizonResult field of each output
RESULT_FIELDS = {"OUTPUT": "v", "SKY_VIEW": "sky_view", "HORIZONS": "horizons",
                 "POSITIVE_OPENNESS": "positive_openness",
                 "NEGATIVE_OPENNESS": "negative_openness", "SKY_VIEW_COSINE": "sky_view_cosine",
                 "HORIZONS_GRASS": "horizons_grass"}
SKY = "overcast:0.3;spot:315,45,50,1"
RGB_SKY = "overcast:0.2;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1"
# the CLI with qgis unimportable (a pip user's Python), then ``python -m skyshade``
CLI_BOOT = ("import runpy, sys, importlib.abc\n"
            "class NoQgis(importlib.abc.MetaPathFinder):\n"
            "    def find_spec(self, name, path, target=None):\n"
            "        if name == 'qgis' or name.startswith('qgis.'):\n"
            "            raise ImportError('qgis is not available here')\n"
            "sys.meta_path.insert(0, NoQgis())\n"
            "sys.argv[0] = 'skyshade'\n"
            "runpy.run_module('skyshade', run_name='__main__', alter_sys=True)\n")


# -- the runs -----------------------------------------------------------------------------

def cell_metres(path):
    """The DEM's larger cell side in metres (degrees: 111.32 km a degree of latitude)."""
    from osgeo import gdal, osr
    ds = gdal.Open(str(path))
    gt = ds.GetGeoTransform()
    srs = osr.SpatialReference(wkt=ds.GetProjection()) if ds.GetProjection() else None
    side = max(abs(gt[1]), abs(gt[5]))
    return side * 111320.0 if srs is not None and srs.IsGeographic() else side


def runs_for(dem, albedo):
    """[(run name, algorithm, {QGIS parameter: value}, [outputs], {env})] on one DEM."""
    radius = float(round(12 * cell_metres(dem)))
    return [
        ("horizon_all", "horizon", dict(SECTORS=16, HORIZON_STEP=45), list(HORIZON_OUTPUTS),
         {}),
        ("horizon_sky", "horizon", dict(SECTORS=16, SKY=SKY, ALBEDO_RASTER=str(albedo),
                                        SHADOW_WEIGHT=0.2, TOLERANCE=0.02, TILE_SIZE=128),
         ["OUTPUT", "SKY_VIEW", "POSITIVE_OPENNESS", "NEGATIVE_OPENNESS"], {}),
        ("horizon_tiles", "horizon", dict(SECTORS=8, SKY=RGB_SKY, SECTOR_VALUE=2, ALBEDO=0.3,
                                          INTERREFLECTION=True, Z_FACTOR=2.0, RADIUS=radius,
                                          TILE_SIZE=64),
         ["OUTPUT", "SKY_VIEW_COSINE", "HORIZONS"], {}),
        ("horizon_far", "horizon", dict(SECTORS=16, TILE_SIZE=128), ["OUTPUT", "SKY_VIEW"],
         {"SKYSHADE_FAR_FIELD_MIN_CELLS": "0"}),
        ("pointshade", "pointshade", dict(AZIMUTH=300.0, ALTITUDE=30.0, TILE_SIZE=128),
         ["OUTPUT"], {}),
        ("multihillshade", "multihillshade", dict(SAMPLES=25, SHADOW_WEIGHT=0.2, TILE_SIZE=128),
         ["OUTPUT"], {}),
    ]


def make_albedo(dem, path):
    """A reflectance raster on the DEM's grid: 0.15..0.85, NaN and nodata (-9999) cells."""
    from osgeo import gdal
    src = gdal.Open(str(dem))
    rows, cols = src.RasterYSize, src.RasterXSize
    i, j = np.mgrid[0:rows, 0:cols]
    a = (0.15 + 0.7 * (0.5 + 0.5 * np.sin(i / 7.0) * np.cos(j / 11.0))).astype(np.float32)
    a.flat[::97] = np.nan
    a.flat[13::89] = -9999.0
    tmp = str(path) + ".part.tif"
    # a copy of the DEM (its georeferencing exactly), the values replaced
    ds = gdal.GetDriverByName("GTiff").CreateCopy(tmp, src)
    band = ds.GetRasterBand(1)
    band.SetNoDataValue(-9999.0)
    band.WriteArray(a)
    ds = band = None
    os.replace(tmp, path)


# -- the trees ----------------------------------------------------------------------------

def git(*args):
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True,
                          text=True).stdout.strip()


def export_base(rev, home):
    """``home/pkg/skyshade``: the base commit, exported unless it is there already.

    One folder for every base, each file's time made from its contents (git archive gives
    every file the commit's time): Numba's cache, keyed by a kernel's path and its file's
    time (and SkyShade's by the sources of core/), then serves a later base whose kernels
    did not change, e.g. main after a commit of documents only."""
    import zlib
    sha = git("rev-parse", "--verify", rev + "^{commit}")
    pkg = home / "pkg" / "skyshade"
    marker = home / "base.sha"
    if not (marker.is_file() and marker.read_text().strip() == sha and
            (pkg / "__init__.py").is_file()):
        home.mkdir(parents=True, exist_ok=True)
        marker.unlink(missing_ok=True)
        work = pathlib.Path(tempfile.mkdtemp(prefix="export_", dir=home))
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", sha], check=True,
                             capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(work)], input=tar, check=True)
        for f in work.rglob("*"):
            if f.is_file() and not f.is_symlink():
                stamp = 1_500_000_000 + zlib.crc32(f.read_bytes()) % 100_000_000
                os.utime(f, (stamp, stamp))
        pkg.parent.mkdir(parents=True, exist_ok=True)
        if pkg.exists():
            shutil.rmtree(pkg)
        work.rename(pkg)
        marker.write_text(sha + "\n")
    return sha


def link_checkout(work):
    """build/ab_faces/pkg/skyshade -> this checkout."""
    pkg = work / "pkg"
    pkg.mkdir(parents=True, exist_ok=True)
    link = pkg / "skyshade"
    if link.is_symlink() and os.readlink(link) != str(ROOT):
        link.unlink()
    if not link.is_symlink():
        link.symlink_to(ROOT, target_is_directory=True)
    return work


def venv_site_packages():
    """This interpreter's own site-packages where it runs in a venv (Numba for QGIS)."""
    if sys.prefix == sys.base_prefix:
        return []
    prefix = os.path.realpath(sys.prefix)
    return [p for p in site.getsitepackages()
            if os.path.realpath(p).startswith(prefix + os.sep) and os.path.isdir(p)]


class Tree:
    """One tree: its ``pkg`` folder (holding ``skyshade``), Numba cache, QGIS profile and
    output folder, and the environment its processes get."""

    def __init__(self, label, home, out):
        self.label, self.home, self.out = label, pathlib.Path(home), pathlib.Path(out)
        self.pkg = self.home / "pkg"
        self.cluster = None
        self.address = None
        env = dict(os.environ)
        for k in ("SKYSHADE_FAR_FIELD_MIN_CELLS", "QGIS_PREFIX_PATH", "PYTHONHOME"):
            env.pop(k, None)
        config = self.home / "qgis-config"
        runtime = config / "runtime"
        runtime.mkdir(parents=True, exist_ok=True, mode=0o700)
        paths = [str(self.pkg), *venv_site_packages()]
        env.update(PYTHONPATH=os.pathsep.join(paths), NUMBA_CACHE_DIR=str(self.home / "numba-cache"),
                   QT_QPA_PLATFORM="offscreen", QGIS_PLUGINPATH=str(self.pkg),
                   QGIS_CUSTOM_CONFIG_PATH=str(config), QGIS_OPTIONS_PATH=str(config),
                   XDG_RUNTIME_DIR=str(runtime), PYTHONDONTWRITEBYTECODE="1")
        self.env = env
        self.qgis_enabled = False

    def enable_plugin(self):
        if self.qgis_enabled:
            return
        p = subprocess.run([QGIS_PROCESS, "plugins", "enable", "skyshade"], env=self.env,
                           stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=300)
        if p.returncode != 0 and "already enabled" not in p.stdout + p.stderr:
            raise RuntimeError(f"{self.label}: qgis_process plugins enable skyshade exited "
                               f"{p.returncode}:\n{p.stdout}\n{p.stderr}")
        self.qgis_enabled = True

    def start_cluster(self):
        """One LocalCluster of 2 worker processes (one thread each) in the tree's env."""
        if self.cluster is not None:
            return self.address
        code = ("import logging, sys\n"
                "from distributed import LocalCluster\n"
                "c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, "
                "dashboard_address=None, silence_logs=logging.CRITICAL)\n"
                "print(c.scheduler_address, flush=True)\n"
                "sys.stdin.read()\n"
                "c.close()\n")
        self.cluster = subprocess.Popen([sys.executable, "-c", code], env=self.env,
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=subprocess.DEVNULL, text=True, cwd=self.home)
        self.address = self.cluster.stdout.readline().strip()
        if not self.address.startswith("tcp://"):
            raise RuntimeError(f"{self.label}: the Dask cluster did not start")
        return self.address

    def stop_cluster(self):
        if self.cluster is not None:
            try:
                self.cluster.stdin.close()
                self.cluster.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.cluster.kill()
                self.cluster.wait()
            self.cluster = None


# -- running a face -----------------------------------------------------------------------

def cli_option(name):
    return "--" + name.lower().replace("_", "-")


def cli_args(task, folder):
    """``ALGORITHM INPUT [OUTPUT] --options`` of one run."""
    args = [task["algorithm"], task["dem"]]
    if "OUTPUT" in task["outputs"]:
        args.append(str(folder / "OUTPUT.tif"))
    for k, v in task["params"].items():
        if isinstance(v, bool):
            args.append(cli_option(k) if v else "--no-" + cli_option(k)[2:])
        else:
            args += [cli_option(k), str(v)]
    for name in task["outputs"]:
        if name != "OUTPUT":
            args += [cli_option(name), str(folder / (name if name in FOLDERS else name + ".tif"))]
    return args


def qgis_params(task, folder):
    """processing.run's / qgis_process's parameters of one run."""
    p = dict(INPUT=task["dem"], BAND=1, **task["params"])
    for name in task["outputs"]:
        p[name] = str(folder / (name if name in FOLDERS else name + ".tif"))
    return p


def qgis_process_args(task, folder):
    args = ["run", f"skyshade:{task['algorithm']}"]
    for k, v in qgis_params(task, folder).items():
        args.append(f"--{k}={str(v).lower() if isinstance(v, bool) else v}")
    return args


def write_status(folder, **status):
    (folder / "_status.json").write_text(json.dumps(status, indent=1))


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_subprocess(cmd, env, folder, cwd):
    t0, c0 = time.perf_counter(), children_cpu()
    try:
        p = subprocess.run(cmd, env=env, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                           text=True, timeout=900)
        ok = p.returncode == 0
        # qgis_process exits 0 on a few failures of 3.22: its own words then
        if ok and cmd[0] == QGIS_PROCESS and ("Traceback" in p.stderr or
                                              "Error encountered" in p.stdout + p.stderr):
            ok = False
        tail = (p.stdout + p.stderr)[-3000:]
        rc = p.returncode
    except subprocess.TimeoutExpired:
        ok, tail, rc = False, "timed out", None
    write_status(folder, ok=ok, returncode=rc, seconds=time.perf_counter() - t0,
                 cpu=children_cpu() - c0, message="" if ok else tail)


def run_face(tree, face, tasks):
    """Every task of ``face`` in ``tree``; each writes its folder and its _status.json."""
    for t in tasks:
        folder = tree.out / face / t["dem_name"] / t["run"]
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        t["folder"] = str(folder)
    if face in INNER_FACES:
        groups = {}
        for t in tasks:   # an environment is read when modules load: a process per env
            groups.setdefault(json.dumps(t["env"], sort_keys=True), []).append(t)
        for key, group in groups.items():
            spec = tree.out / face / f"_tasks_{len(key)}_{abs(hash(key)) % 10**8}.json"
            spec.write_text(json.dumps(group))
            env = dict(tree.env, **json.loads(key))
            p = subprocess.run([sys.executable, str(pathlib.Path(__file__).resolve()),
                                "--inner", face, "--pkg", str(tree.pkg), "--tasks", str(spec)],
                               env=env, cwd=tree.home, stdin=subprocess.DEVNULL,
                               capture_output=True, text=True, timeout=3600)
            for t in group:   # a crash of the whole process: every unfinished run failed
                folder = pathlib.Path(t["folder"])
                if not (folder / "_status.json").exists():
                    write_status(folder, ok=False, returncode=p.returncode, seconds=0,
                                 message=(p.stdout + p.stderr)[-3000:])
        return
    if face == "qgis_process":
        tree.enable_plugin()
    for t in tasks:
        folder = pathlib.Path(t["folder"])
        env = dict(tree.env, **t["env"])
        if face == "qgis_process":
            cmd = [QGIS_PROCESS, *qgis_process_args(t, folder)]
        else:
            cmd = [sys.executable, "-c", CLI_BOOT, *cli_args(t, folder), "-q"]
            if face == "dask":
                if t["env"]:   # read when the client plans: a cluster of its own
                    cmd += ["--workers", "2"]
                else:
                    cmd += ["--scheduler", tree.start_cluster()]
        run_subprocess(cmd, env, folder, tree.home)


# -- inside a tree's process (--inner) ----------------------------------------------------

def inner_main(face, pkg, tasks_path):
    sys.path.insert(0, pkg)
    import skyshade
    where = os.path.realpath(os.path.dirname(skyshade.__file__))
    if where != os.path.realpath(os.path.join(pkg, "skyshade")):
        raise SystemExit(f"skyshade imported from {where}, not from {pkg}")
    tasks = json.loads(pathlib.Path(tasks_path).read_text())
    run = {"api": inner_api, "dataarray": inner_dataarray, "dataarray_dask": inner_dataarray,
           "qgis": None}[face]
    finish = None
    if face == "qgis":
        run, finish = boot_qgis()
    for t in tasks:
        folder = pathlib.Path(t["folder"])
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            run(skyshade, t, folder, face)
        except Exception as exc:  # noqa: BLE001  (reported, the next run goes on)
            import traceback
            write_status(folder, ok=False, returncode=None, seconds=time.perf_counter() - t0,
                         cpu=time.process_time() - c0,
                         message=f"{type(exc).__name__}: {exc}\n{traceback.format_exc()[-2000:]}")
        else:
            write_status(folder, ok=True, returncode=0, seconds=time.perf_counter() - t0,
                         cpu=time.process_time() - c0, message="")
    if finish:
        finish()
    return 0


def read_raster(path):
    """(array (rows, cols) float64 with nodata as NaN, geotransform, WKT, nodata)."""
    from osgeo import gdal
    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    a = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    if nd is not None:
        a[a == nd] = np.nan
    return a, ds.GetGeoTransform(), ds.GetProjection(), nd


def api_kwargs(task):
    """The API's keywords of a run: QGIS's names in lower case, outputs as True."""
    kw = {k.lower(): v for k, v in task["params"].items() if k != "ALBEDO_RASTER"}
    if task["algorithm"] == "horizon":
        for name in task["outputs"]:
            if name != "OUTPUT":
                kw[RESULT_FIELDS[name]] = True
    return kw


def outputs_of(task, result):
    """{output name: array or DataArray} of an API call's result."""
    if task["algorithm"] != "horizon":
        return {"OUTPUT": result}
    return {name: getattr(result, RESULT_FIELDS[name]) for name in task["outputs"]}


def save_result(folder, values):
    """Each output of an API call as NAME.npz (values; a DataArray's coords too) and
    NAME.json (dtype, shape; a DataArray's dims, name, attrs, coords' dims and attrs)."""
    for name, value in values.items():
        arrays, meta = {}, {}
        if value is None:
            meta["missing"] = True
        else:
            if hasattr(value, "dims"):   # a DataArray
                meta.update(dims=list(value.dims), name=str(value.name),
                            attrs={k: repr(v) for k, v in value.attrs.items()}, coords={})
                for c, coord in value.coords.items():
                    arrays[f"coord_{c}"] = np.asarray(coord.values)
                    meta["coords"][c] = dict(dims=list(coord.dims), attrs={
                        k: repr(v) for k, v in coord.attrs.items()})
                value = value.values
            value = np.asarray(value)
            arrays["data"] = value
            meta.update(dtype=str(value.dtype), shape=list(value.shape))
        np.savez(folder / f"{name}.npz", **arrays)
        (folder / f"{name}.json").write_text(json.dumps(meta, indent=1, sort_keys=True))


def inner_api(skyshade, task, folder, face):
    from osgeo import gdal
    ds = gdal.Open(task["dem"])
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray()
    kw = api_kwargs(task)
    if "ALBEDO_RASTER" in task["params"]:
        kw["albedo_raster"] = read_raster(task["params"]["ALBEDO_RASTER"])[0]
    fn = getattr(skyshade, task["algorithm"])
    result = fn(z, geotransform=ds.GetGeoTransform(), crs=ds.GetProjection() or None,
                nodata=band.GetNoDataValue(), **kw)
    save_result(folder, outputs_of(task, result))


def inner_dataarray(skyshade, task, folder, face):
    import rioxarray
    chunks = {"x": 100, "y": 100} if face == "dataarray_dask" else None
    dem = rioxarray.open_rasterio(task["dem"], chunks=chunks)
    kw = api_kwargs(task)
    if "ALBEDO_RASTER" in task["params"]:
        kw["albedo_raster"] = rioxarray.open_rasterio(
            task["params"]["ALBEDO_RASTER"], masked=True, chunks=chunks).squeeze("band",
                                                                                 drop=True)
    values = outputs_of(task, getattr(skyshade, task["algorithm"])(dem, **kw))
    if face == "dataarray_dask":   # the lazy outputs of one call, computed together
        import dask
        names = list(values)
        values = dict(zip(names, dask.compute(*[values[n] for n in names],
                                               scheduler="threads")))
    save_result(folder, values)


def boot_qgis():
    """A headless QgsApplication with Processing and SkyShade's provider: (run, finish)."""
    from qgis.core import QgsApplication
    QgsApplication.setPrefixPath("/usr", True)
    app = QgsApplication([], False)
    app.initQgis()
    sys.path.append(os.path.join(QgsApplication.prefixPath(), "share", "qgis", "python",
                                 "plugins"))
    sys.path.append("/usr/share/qgis/python/plugins")
    from processing.core.Processing import Processing
    Processing.initialize()
    import processing
    from qgis.core import QgsProcessingFeedback

    import skyshade
    plugin = skyshade.classFactory(None)
    plugin.initProcessing()

    def run(_skyshade, task, folder, face):   # a failure raises QgsProcessingException
        processing.run(f"skyshade:{task['algorithm']}", qgis_params(task, folder),
                       feedback=QgsProcessingFeedback())

    def finish():
        plugin.unload()
        app.exitQgis()
    return run, finish


# -- comparing ----------------------------------------------------------------------------

class Diff:
    """Largest |a - b| over cells finite in both; cells that differ (NaN against a number
    and inf counted too); notes on everything else that differs (dtype, grid, names)."""

    def __init__(self):
        self.max_abs = 0.0
        self.cells = 0
        self.notes = []

    def add(self, a, b):
        a, b = np.asarray(a), np.asarray(b)
        if a.shape != b.shape:
            self.notes.append(f"shape {a.shape} vs {b.shape}")
            return
        if a.dtype.kind in "fc" or b.dtype.kind in "fc":
            same = (a == b) | (np.isnan(a) & np.isnan(b))
        else:
            same = a == b
        self.cells += int(np.count_nonzero(~same))
        if not same.all() and a.dtype.kind in "fciub" and b.dtype.kind in "fciub":
            a64, b64 = a.astype(np.float64), b.astype(np.float64)
            both = np.isfinite(a64) & np.isfinite(b64) & ~same
            if both.any():
                self.max_abs = max(self.max_abs, float(np.max(np.abs(a64[both] - b64[both]))))

    def note(self, text):
        self.notes.append(text)

    @property
    def identical(self):
        return self.cells == 0 and not self.notes

    def text(self):
        if self.identical:
            return "identical"
        parts = []
        if self.cells:
            parts.append(f"max|diff| {self.max_abs:.3g}, {self.cells} cells")
        return "; ".join(parts + self.notes)


def tif_meta(ds):
    bands = [ds.GetRasterBand(i + 1) for i in range(ds.RasterCount)]
    from osgeo import gdal
    return dict(size=(ds.RasterXSize, ds.RasterYSize, ds.RasterCount),
                geotransform=ds.GetGeoTransform(), crs=ds.GetProjection(),
                metadata=ds.GetMetadata(),
                dtype=[gdal.GetDataTypeName(b.DataType) for b in bands],
                nodata=[b.GetNoDataValue() for b in bands],
                descriptions=[b.GetDescription() for b in bands],
                band_metadata=[b.GetMetadata() for b in bands])


def compare_file(a, b, diff, rel):
    if a.suffix.lower() in (".tif", ".tiff"):
        from osgeo import gdal
        da, db = gdal.Open(str(a)), gdal.Open(str(b))
        ma, mb = tif_meta(da), tif_meta(db)
        for k in ma:
            if ma[k] != mb[k]:
                diff.note(f"{rel}: {k} differs")
        if ma["size"] == mb["size"]:
            for i in range(da.RasterCount):
                diff.add(da.GetRasterBand(i + 1).ReadAsArray(),
                         db.GetRasterBand(i + 1).ReadAsArray())
    elif a.suffix == ".npz":
        with np.load(a) as za, np.load(b) as zb:
            if sorted(za.files) != sorted(zb.files):
                diff.note(f"{rel}: arrays {sorted(za.files)} vs {sorted(zb.files)}")
            for k in set(za.files) & set(zb.files):
                x, y = za[k], zb[k]
                if x.dtype != y.dtype:
                    diff.note(f"{rel}:{k} dtype {x.dtype} vs {y.dtype}")
                diff.add(x, y)
    elif a.suffix.lower() in (".qml", ".xml"):
        # Qt writes a process's XML attributes in a random order: compared parsed
        if canonical_xml(a) != canonical_xml(b):
            diff.note(f"{rel} differs")
    elif a.read_bytes() != b.read_bytes():
        diff.note(f"{rel} differs")


def canonical_xml(path):
    """An XML file as nested (tag, sorted attributes, text, tail, children) tuples."""
    import xml.etree.ElementTree as ET

    def node(e):
        return (e.tag, tuple(sorted(e.attrib.items())), (e.text or "").strip(),
                (e.tail or "").strip(), tuple(node(c) for c in e))
    try:
        return node(ET.parse(path).getroot())
    except ET.ParseError:
        return path.read_bytes()


def files_of(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")
                  if p.is_file() and not p.name.startswith("_"))


def status_of(folder):
    try:
        return json.loads((folder / "_status.json").read_text())
    except (OSError, ValueError):
        return dict(ok=False, message="no status (not run)")


def last_line(status):
    lines = status.get("message", "").strip().splitlines()
    return lines[-1] if lines else "?"


def compare_run(fa, fb):
    """(text, identical, per-output Diffs) of one run's folder in the base and in the new."""
    sa, sb = status_of(fa), status_of(fb)
    if not sa["ok"] and not sb["ok"] and sa.get("returncode") == sb.get("returncode") and \
            last_line(sa) == last_line(sb) and files_of(fa) == files_of(fb) == []:
        return f"identical refusal: {last_line(sa)}", True, {}
    if not (sa["ok"] and sb["ok"]):
        why = [f"{name} FAILED: {last_line(s)}" for name, s in (("base", sa), ("new", sb))
               if not s["ok"]]
        return " ; ".join(why), False, {}
    la, lb = files_of(fa), files_of(fb)
    overall = Diff()
    if la != lb:
        overall.note(f"files differ: only base {sorted(set(la) - set(lb))}, only new "
                     f"{sorted(set(lb) - set(la))}")
    per_output = {}
    for rel in sorted(set(la) & set(lb)):
        out = rel.split(os.sep)[0].split(".")[0]
        d = per_output.setdefault(out, Diff())
        compare_file(fa / rel, fb / rel, d, rel)
    bad = {k: d for k, d in per_output.items() if not d.identical}
    if overall.identical and not bad:
        return f"identical ({len(per_output)} outputs, {len(la)} files)", True, per_output
    text = "; ".join([*overall.notes, *(f"{k}: {d.text()}" for k, d in bad.items())])
    return "DIFF " + text, False, per_output


def normalised(folder, name):
    """An output as float64 (bands, rows, cols) with nodata as NaN, whatever the face."""
    from osgeo import gdal
    path = folder / f"{name}.npz"
    if path.exists():
        with np.load(path) as z:
            a = z["data"].astype(np.float64)
        return a.reshape((-1,) + a.shape[-2:])
    files = ([folder / name / f for f in sorted(os.listdir(folder / name)) if f.endswith(".tif")]
             if (folder / name).is_dir() else [folder / f"{name}.tif"])
    bands = []
    for f in files:
        ds = gdal.Open(str(f))
        for i in range(ds.RasterCount):
            b = ds.GetRasterBand(i + 1)
            a = b.ReadAsArray().astype(np.float64)
            if b.GetNoDataValue() is not None:
                a[a == b.GetNoDataValue()] = np.nan
            bands.append(a)
    return np.stack(bands)


def cross_compare(tree, faces, tasks, tol):
    """(reference face, {(run, dem): {face: Cross}}): each face against the CLI's outputs."""
    table = {}
    ref_face = "cli" if "cli" in faces else faces[0]
    for t in tasks:
        ref = tree.out / ref_face / t["dem_name"] / t["run"]
        row = table.setdefault((t["run"], t["dem_name"]), {})
        ref_ok = status_of(ref)["ok"]
        for face in faces:
            if face == ref_face:
                continue
            ok = status_of(tree.out / face / t["dem_name"] / t["run"])["ok"]
            if not (ok and ref_ok):
                row[face] = Cross(problem="both failed" if not (ok or ref_ok) else
                                  f"ran; {ref_face} failed" if ok else f"failed; {ref_face} ran")
                continue
            other = tree.out / face / t["dem_name"] / t["run"]
            c = row[face] = Cross()
            for name in t["outputs"]:
                x, y = normalised(ref, name), normalised(other, name)
                if x.shape != y.shape:
                    c.problem = f"{name}: shape {x.shape} vs {y.shape}"
                    break
                both = ~np.isnan(x) & ~np.isnan(y)
                d = np.abs(x[both] - y[both])
                c.outputs[name] = (float(d.max()) if d.size else 0.0,
                                   int(np.count_nonzero(d > tol)) +
                                   int(np.count_nonzero(np.isnan(x) != np.isnan(y))))
    return ref_face, table


class Cross:
    """One face against the reference on one run: {output: (max |diff|, cells beyond the
    tolerance or NaN against a number)}, or the problem (a failed run, another shape)."""

    def __init__(self, problem=None):
        self.problem = problem
        self.outputs = {}

    @property
    def ok(self):
        return self.problem is None and not any(n for _, n in self.outputs.values())

    def text(self):
        if self.problem:
            return self.problem
        worst = max(self.outputs, key=lambda k: (self.outputs[k][1], self.outputs[k][0]))
        m, n = self.outputs[worst]
        m = max(v for v, _ in self.outputs.values())
        return f"{m:.2g}" + (f" ({n} cells, {worst})" if n else "")


# -- main ---------------------------------------------------------------------------------

def select_dems(names, quick):
    dems = sorted((ROOT / "data").glob("*.tif"))
    if quick and not names:
        names = QUICK_DEMS
    if not names:
        return dems
    chosen = []
    for n in names:
        p = pathlib.Path(n)
        if p.is_file():
            chosen.append(p.resolve())
            continue
        hits = [d for d in dems if n.lower() in d.name.lower()]
        if not hits:
            raise SystemExit(f"--dems: no DEM in data/ matches {n!r} "
                             f"({', '.join(d.name for d in dems)})")
        chosen += [h for h in hits if h not in chosen]
    return chosen


def make_tasks(dems, work):
    inputs = work / "inputs"
    inputs.mkdir(parents=True, exist_ok=True)
    tasks = []
    for dem in dems:
        albedo = inputs / f"{dem.stem}_albedo.tif"
        make_albedo(dem, albedo)
        for run, algorithm, params, outs, env in runs_for(dem, albedo):
            tasks.append(dict(run=run, algorithm=algorithm, params=params, outputs=outs,
                              env=env, dem=str(dem), dem_name=dem.stem))
    return tasks


def print_table(rows, header):
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header) - 1)]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths)) + "  " + header[-1]
    print(line)
    print("-" * min(len(line) + 20, 140))
    for r in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(r, widths)) + "  " + str(r[-1]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[2:7]))
    ap.add_argument("--base", default="main", help="the base commit (default: main)")
    ap.add_argument("--faces", default=",".join(FACES),
                    help=f"comma-separated, of {', '.join(FACES)} (default: all)")
    ap.add_argument("--dems", nargs="+", help="DEMs of data/ (a part of the name) or paths")
    ap.add_argument("--runs", help="comma-separated run names (default: all; --list)")
    ap.add_argument("--quick", action="store_true",
                    help=f"only the DEMs {', '.join(QUICK_DEMS)} (unless --dems)")
    ap.add_argument("--cross-tol", type=float, default=1e-6,
                    help="faces agree with the CLI within this (default 1e-6)")
    ap.add_argument("--work", default=str(ROOT / "build" / "ab_faces"),
                    help="this checkout's link, Numba cache, QGIS profile and outputs")
    ap.add_argument("--base-dir", default=os.path.join(tempfile.gettempdir(), "ab_faces_base"),
                    help="where the base is exported, with its Numba cache and QGIS profile "
                    "(default: $TMPDIR/ab_faces_base)")
    ap.add_argument("--threads", type=int, default=0,
                    help="NUMBA_NUM_THREADS of every run (default 0: Numba's, one per core); "
                    "1 is steadier on a loaded machine")
    ap.add_argument("--jobs", type=int, default=1,
                    help="2: the two trees run side by side (default 1: one after the other)")
    ap.add_argument("--keep", action="store_true", help="keep the outputs in --work")
    ap.add_argument("--list", action="store_true", help="print the runs and exit")
    ap.add_argument("--inner", help=argparse.SUPPRESS)
    ap.add_argument("--pkg", help=argparse.SUPPRESS)
    ap.add_argument("--tasks", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.inner:
        return inner_main(a.inner, a.pkg, a.tasks)

    faces = [f.strip() for f in a.faces.split(",") if f.strip()]
    bad = [f for f in faces if f not in FACES]
    if bad:
        ap.error(f"--faces: unknown {bad}; give some of {', '.join(FACES)}")
    work = pathlib.Path(a.work).resolve()
    dems = select_dems(a.dems, a.quick)
    tasks = make_tasks(dems, work)
    if a.runs:
        wanted = [r.strip() for r in a.runs.split(",")]
        tasks = [t for t in tasks if t["run"] in wanted]
    if a.list:
        for t in tasks:
            print(f"{t['dem_name']:36s} {t['run']:15s} skyshade:{t['algorithm']} "
                  f"{t['params']} -> {','.join(t['outputs'])}"
                  f"{' env ' + str(t['env']) if t['env'] else ''}")
        return 0

    base_home = pathlib.Path(a.base_dir).resolve()
    base_home.mkdir(parents=True, exist_ok=True)
    lock = open(base_home / ".lock", "w")
    fcntl.flock(lock, fcntl.LOCK_EX)   # one A/B at a time uses the base folder
    sha = export_base(a.base, base_home)
    head = git("rev-parse", "HEAD")
    dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    trees = {"base": Tree("base", base_home, work / "out" / "base"),
             "new": Tree("new", link_checkout(work), work / "out" / "new")}
    if a.threads > 0:
        for tree in trees.values():
            tree.env["NUMBA_NUM_THREADS"] = str(a.threads)
    print(f"base: {a.base} = {sha[:12]} (exported to {base_home / 'pkg' / 'skyshade'})")
    print(f"new:  this checkout {ROOT} at {head[:12]}{' + uncommitted changes' if dirty else ''}")
    print(f"faces: {', '.join(faces)}; DEMs: {', '.join(d.stem for d in dems)}; "
          f"{len(tasks)} runs per face and tree; load {os.getloadavg()[0]:.1f}", flush=True)
    t_all = time.perf_counter()
    try:
        with concurrent.futures.ThreadPoolExecutor(max(1, a.jobs)) as pool:
            for face in faces:
                t0 = time.perf_counter()
                for f in [pool.submit(run_face, tree, face, [dict(t) for t in tasks])
                          for tree in trees.values()]:
                    f.result()
                took = {label: [sum(status_of(tree.out / face / t["dem_name"] / t["run"]).get(
                    k, 0) for t in tasks) for k in ("seconds", "cpu")]
                    for label, tree in trees.items()}
                print(f"  {face:15s} {time.perf_counter() - t0:6.1f} s  (runs: base "
                      f"{took['base'][0]:.1f} s, CPU {took['base'][1]:.1f} s; new "
                      f"{took['new'][0]:.1f} s, CPU {took['new'][1]:.1f} s)", flush=True)
    finally:
        for tree in trees.values():
            tree.stop_cluster()

    # table 1: face x run, a column per DEM
    dem_names = list(dict.fromkeys(t["dem_name"] for t in tasks))
    short = {d: d.split("_")[0] for d in dem_names}
    cells, details, all_same = {}, [], True
    for face in faces:
        for t in tasks:
            text, same, _ = compare_run(trees["base"].out / face / t["dem_name"] / t["run"],
                                        trees["new"].out / face / t["dem_name"] / t["run"])
            all_same &= same
            brief = ("identical" if text.startswith("identical (") else
                     "same refusal" if text.startswith("identical refusal") else
                     "FAILED" if "FAILED" in text else "DIFF")
            cells[face, t["run"], t["dem_name"]] = brief
            if brief != "identical":
                details.append(f"{face} {t['run']} {t['dem_name']}: {text}")
    print(f"\nTable 1: base {sha[:12]} against this checkout, every output bit for bit")
    runs = list(dict.fromkeys(t["run"] for t in tasks))
    print_table([(f, r, *(cells.get((f, r, d), "-") for d in dem_names), "")
                 for f in faces for r in runs], ("face", "run", *short.values(), ""))
    for line in details:
        print("  " + line)

    ref_face, cross = cross_compare(trees["new"], faces, tasks, a.cross_tol)
    others = [f for f in faces if f != ref_face]
    cross_ok = all(c.ok for row in cross.values() for c in row.values())
    if others:
        print(f"\nTable 2: this checkout, each face against {ref_face}: max |diff| over the "
              f"run's outputs (nodata as NaN); in brackets the cells beyond {a.cross_tol:g} "
              "or NaN against a number, and the output")
        print_table([(r, short[d], *(row[f].text() if f in row else "-" for f in others), "")
                     for (r, d), row in cross.items()], ("run", "DEM", *others, ""))
        if "qgis_process" in others and any(r == "horizon_sky" for r, _ in cross):
            print(f"\n{ref_face} against qgis_process, horizon_sky (SKY "
                  f"'{SKY}', ALBEDO_RASTER, SHADOW_WEIGHT 0.2), max |diff| per output:")
            for (r, d), row in cross.items():
                c = row.get("qgis_process")
                if r == "horizon_sky" and c is not None:
                    print(f"  {short[d]:12s} " + (c.problem or ", ".join(
                        f"{k} {m:.2g}" + (f" ({n} cells)" if n else "")
                        for k, (m, n) in c.outputs.items())))
    print(f"\nwall time {time.perf_counter() - t_all:.0f} s; load {os.getloadavg()[0]:.1f}")
    print("ALL IDENTICAL to the base" if all_same else "NOT IDENTICAL to the base",
          "; every face agrees with " + ref_face if cross_ok else
          f"; FACES DISAGREE (beyond --cross-tol {a.cross_tol:g}, or a run failed in some)",
          sep="")
    if not a.keep:
        for tree in trees.values():
            shutil.rmtree(tree.out, ignore_errors=True)
    return 0 if all_same and cross_ok else 1 if not all_same else 3


if __name__ == "__main__":
    sys.exit(main())
