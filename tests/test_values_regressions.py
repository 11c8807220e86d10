"""Issue 25, the values' rows: skies that would explode refused up front, openness on one-row
and one-column rasters and independent of SKY, HORIZONS at the terrain's SECTORS, overflowing
weights refused, a plain exactly 1 under every sky by multi-hillshade, the documented
``,rgb=`` without a weight, bounded messages, and a Numba cache keyed per plugin version and
sources.  Each test failed on main before the change it covers."""
import math
import os
import shutil

import numpy as np
import pytest
from osgeo import gdal, osr

from conftest import ROOT
from skyshade.core.sky import sky_model, sky_tables, sky_weights
from skyshade.core.sky.sky_weights import sky_samples, samples_to_m

NARROW_100 = ";".join(f"spot:{(i * 37) % 360},{10 + (i * 13) % 70},10000,1" for i in range(100))


def _dem(path, z, cell=10.0):
    z = np.asarray(z, dtype=np.float64)
    ds = gdal.GetDriverByName("GTiff").Create(str(path), z.shape[1], z.shape[0], 1,
                                              gdal.GDT_Float32)
    ds.SetGeoTransform((500000.0, cell, 0.0, 4000000.0, 0.0, -cell))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(25832)
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    band.SetNoDataValue(-9999.0)
    band.WriteArray(z)
    ds = None
    return path


def _bands(path):
    ds = gdal.Open(str(path))
    out, names = [], []
    for b in range(1, ds.RasterCount + 1):
        band = ds.GetRasterBand(b)
        a = band.ReadAsArray().astype(np.float64)
        nd = band.GetNoDataValue()
        if nd is not None:
            a[a == nd] = np.nan
        out.append(a)
        names.append(band.GetDescription())
    return np.stack(out), names


def _run(alg, params):
    import processing

    return processing.run(f"skyshade:{alg}", params)


def _hills(n=40, seed=5):
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:n, 0:n]
    z = 60 * np.sin(x / 6.0) * np.cos(y / 7.0) + rng.normal(0, 2, (n, n))
    return z + 200.0


# --------------------------------------------------------------------------- hangs: the cost cap

def test_a_hundred_narrow_spots_are_refused_before_any_table(monkeypatch):
    def no_tables(*args, **kwargs):
        raise AssertionError("tables made for a sky that should have been refused")

    monkeypatch.setattr(sky_tables, "_combined", no_tables)
    cost = sky_tables.sky_cost(NARROW_100, 48)
    with pytest.raises(sky_model.SkyCostError) as e:
        sky_tables.sweep_tables(NARROW_100, 48)
    assert f"{cost.sectors:,} sectors" in str(e.value)
    assert (cost.sectors > sky_tables.max_sky_sectors(48)
            or cost.table_bytes > sky_tables.MAX_TABLE_BYTES)
    samples = sky_samples(samples_to_m(121))
    with pytest.raises(sky_model.SkyCostError, match="quadrature points"):
        sky_weights.source_weights(NARROW_100, samples)


def test_a_narrow_spot_alone_is_still_allowed():
    """The control: one n = 10000 spot, and the paper's skies, pass the cap."""
    for spec in ("spot:37,23,10000,1", "overcast:0.3;spot:315,45,400,1,rgb=1/0.9/0.7", "overcast"):
        sky_tables.check_sky_cost(sky_model.parse_sky(spec), 48)
        sky_weights.check_weights_cost(sky_model.parse_sky(spec), sky_samples(samples_to_m(121)))


@pytest.mark.parametrize("alg", ["horizon", "multihillshade"])
def test_a_hundred_narrow_spots_name_sky_and_the_cost(skyshade_provider, tmp_path, alg):
    from qgis.core import QgsProcessingException

    dem = _dem(tmp_path / "dem.tif", _hills(10))
    out = tmp_path / "v.tif"
    with pytest.raises(QgsProcessingException) as e:
        _run(alg, {"INPUT": str(dem), "OUTPUT": str(out), "SKY": NARROW_100})
    msg = str(e.value)
    assert "SKY:" in msg
    if alg == "horizon":
        assert f"{sky_tables.sky_cost(NARROW_100, 48).sectors:,} sectors" in msg
    else:
        points = sky_weights.weights_cost(NARROW_100, sky_samples(samples_to_m(121)))
        assert f"{points:,} quadrature points" in msg
    assert len(msg) < 600
    assert not out.exists()


# --------------------------------------------------------------------------- openness

@pytest.mark.parametrize("shape", [(1, 1), (1, 2), (1, 50), (50, 1)])
def test_openness_on_one_row_and_one_column_rasters(skyshade_provider, tmp_path, shape):
    """Nothing is known in any direction there (no sector runs along the row): 90, the open
    plane V sees, not nodata; the ramp is a plane (Yokoyama: 90 on any open plane)."""
    z = 100.0 + 0.3 * np.arange(shape[0] * shape[1]).reshape(shape)
    dem = _dem(tmp_path / "dem.tif", z)
    p = {n: str(tmp_path / f"{n}.tif") for n in ("OUTPUT", "POSITIVE_OPENNESS",
                                                 "NEGATIVE_OPENNESS")}
    _run("horizon", {"INPUT": str(dem), "SECTORS": 16, **p})
    V, _ = _bands(p["OUTPUT"])
    assert np.isfinite(V).all()
    for name in ("POSITIVE_OPENNESS", "NEGATIVE_OPENNESS"):
        o, _ = _bands(p[name])
        assert np.isfinite(o).all(), name
        assert np.array_equal(o, np.full_like(o, 90.0)), (name, o)


def test_openness_still_nodata_at_nodata_and_edges_mean_known():
    """The controls: nodata stays NaN; a cell knowing some directions keeps their mean."""
    from skyshade.core.sky.openness import openness

    H = np.full((4, 2, 2), -np.inf)
    H[:, 0, 1] = np.nan
    H[0, 1, 0] = 1.0
    o = openness(H)
    assert o[0, 0] == 90.0 and np.isnan(o[0, 1]) and o[1, 0] == 45.0 and o[1, 1] == 90.0


def test_positive_openness_and_horizons_do_not_depend_on_sky(skyshade_provider, tmp_path):
    """From the terrain's own SECTORS equal sectors under every sky (was: a spot's refined
    sectors, 0.39 deg apart, and 66 HORIZONS bands at 48 sectors)."""
    dem = _dem(tmp_path / "dem.tif", _hills())
    runs = {}
    for k, spec in enumerate(("uniform", "spot:300,20,400,1", "overcast;spot:100,35,2000,1")):
        p = {n: str(tmp_path / f"{n}{k}.tif") for n in ("POSITIVE_OPENNESS", "HORIZONS")}
        _run("horizon", {"INPUT": str(dem), "SECTORS": 16, "SKY": spec, **p})
        runs[spec] = {n: _bands(path) for n, path in p.items()}
        assert sky_tables.sky_cost(spec, 16).sectors >= 16
    base = runs["uniform"]
    want = [f"horizon at azimuth {(i + 0.5) * 360.0 / 16:.2f} deg" for i in range(16)]
    for spec, r in runs.items():
        H, names = r["HORIZONS"]
        assert H.shape[0] == 16 and names == want, spec
        assert np.array_equal(H, base["HORIZONS"][0], equal_nan=True), spec
        assert np.array_equal(r["POSITIVE_OPENNESS"][0], base["POSITIVE_OPENNESS"][0],
                              equal_nan=True), spec


# --------------------------------------------------------------------------- weights, plains

@pytest.mark.parametrize("alg", ["horizon", "multihillshade"])
def test_overflowing_weights_are_refused_without_talking_of_spots(skyshade_provider, tmp_path,
                                                                  alg):
    from qgis.core import QgsProcessingException

    dem = _dem(tmp_path / "dem.tif", _hills(12))
    out = tmp_path / "v.tif"
    with pytest.raises(QgsProcessingException, match="SKY:") as e:
        _run(alg, {"INPUT": str(dem), "OUTPUT": str(out),
                   "SKY": "overcast:1e308;overcast:1e308"})
    msg = str(e.value)
    assert "weights" in msg and "exponent" not in msg and "NaN" not in msg
    assert not out.exists()
    with pytest.raises(ValueError, match="weights"):
        sky_model.parse_sky("spot:315,45,50,1e308,rgb=2/1/1")


@pytest.mark.parametrize("samples", [25, 121])
def test_multihillshade_plain_is_exactly_one_under_every_sky(skyshade_provider, tmp_path,
                                                              samples):
    dem = _dem(tmp_path / "flat.tif", np.full((20, 24), 321.5))
    for k, spec in enumerate(("overcast", "spot:315,45,50,1", "spot:100,30,400,1",
                              "overcast:0.3;spot:315,45,50,1,rgb=1/0.9/0.7;"
                              "spot:135,30,20,0.5,rgb=0.6/0.7/1")):
        out = tmp_path / f"v{k}.tif"
        _run("multihillshade", {"INPUT": str(dem), "OUTPUT": str(out), "SAMPLES": samples,
                                "SKY": spec})
        V, _ = _bands(out)
        assert np.array_equal(V, np.ones_like(V)), (spec, np.unique(V))


# --------------------------------------------------------------------------- grammar, messages

def test_documented_rgb_without_a_weight_parses():
    assert (sky_model.parse_sky("overcast,rgb=1/0.9/0.7")
            == sky_model.parse_sky("overcast:1,rgb=1/0.9/0.7"))
    assert sky_model.parse_sky("uniform , rgb=1/1/1;spot:315,45,50,rgb=1/0.9/0.7").bands == 3
    with pytest.raises(ValueError, match="rgb=R/G/B"):
        sky_model.parse_sky("overcast,rgb=1/2")


def test_documented_rgb_without_a_weight_runs(skyshade_provider, tmp_path):
    dem = _dem(tmp_path / "dem.tif", _hills(16))
    out = tmp_path / "v.tif"
    _run("horizon", {"INPUT": str(dem), "OUTPUT": str(out), "SECTORS": 8,
                     "SKY": "overcast,rgb=1/0.9/0.7;spot:315,45,50,1,rgb=0.6/0.7/1"})
    V, names = _bands(out)
    assert V.shape[0] == 3 and names[0].endswith("(red)")


@pytest.mark.parametrize("spec", ["x" * 100_000, "spot:1,2," + "9" * 100_000,
                                  "overcast;" + "bad" * 30_000 + ";uniform"])
def test_a_huge_bad_sky_gives_a_short_message(skyshade_provider, tmp_path, spec):
    from qgis.core import QgsProcessingException

    with pytest.raises(ValueError) as e:
        sky_model.parse_sky(spec)
    assert len(str(e.value)) < 800
    dem = _dem(tmp_path / "dem.tif", _hills(8))
    with pytest.raises(QgsProcessingException, match="SKY:") as e:
        _run("horizon", {"INPUT": str(dem), "OUTPUT": str(tmp_path / "v.tif"), "SKY": spec})
    assert len(str(e.value)) < 1200
    assert "characters)" in str(e.value)


# --------------------------------------------------------------------------- the Numba cache

def test_numba_cache_is_keyed_by_version_and_sources(tmp_path, monkeypatch):
    """A plugin updated in place (another version, or any core source changed) never loads
    the kernels cached by the old one (was: AttributeError: Can't get attribute 'FarQuery')."""
    from skyshade.core import numba_runtime

    plugin = tmp_path / "plugin"
    shutil.copytree(ROOT / "core", plugin / "core",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "metadata.txt", plugin / "metadata.txt")
    first = numba_runtime.cache_folder(str(plugin / "core"))
    assert first == numba_runtime.cache_folder(str(plugin / "core"))
    assert first.startswith("skyshade-")
    records = plugin / "core" / "kernels" / "records.py"
    records.write_text(records.read_text() + "\n# a record renamed\n")
    second = numba_runtime.cache_folder(str(plugin / "core"))
    assert second != first
    meta = plugin / "metadata.txt"
    meta.write_text(meta.read_text().replace("version=", "version=9", 1))
    assert numba_runtime.cache_folder(str(plugin / "core")) not in (first, second)
    # the process's cache: a folder of its own under NUMBA_CACHE_DIR, never keyed twice
    import numba

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(numba.config, "CACHE_DIR", numba.config.CACHE_DIR)
    path = numba_runtime.key_cache_dir()
    assert path == os.path.join(str(tmp_path / "cache"), numba_runtime.cache_folder())
    assert os.environ["NUMBA_CACHE_DIR"] == path == numba.config.CACHE_DIR
    assert numba_runtime.key_cache_dir() == path
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache" / "skyshade-0.0.1-old"))
    assert numba_runtime.key_cache_dir() == path


def test_kernels_are_cached_in_the_keyed_folder(tmp_path):
    """In a fresh process the first kernel module is compiled into the keyed folder."""
    import subprocess
    import sys

    code = ("import sys; sys.path.insert(0, {tests!r}); import _pkg; _pkg.ensure_package(); "
            "from skyshade.core import numba_runtime; numba_runtime.kernels('kernels.horizon_entry'); "
            "import numba; print(numba.config.CACHE_DIR)").format(tests=str(ROOT / "tests"))
    base = os.environ.get("NUMBA_CACHE_DIR") or str(ROOT / "build" / "numba-cache")
    base = os.path.dirname(base) if os.path.basename(base).startswith("skyshade-") else base
    env = dict(os.environ, NUMBA_CACHE_DIR=base)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    from skyshade.core import numba_runtime

    assert proc.stdout.strip().splitlines()[-1] == os.path.join(base, numba_runtime.cache_folder())
    assert math.isfinite(1.0)
