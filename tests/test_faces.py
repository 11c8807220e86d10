"""Every face offers every parameter: the QGIS algorithms, the ``skyshade`` command line and
the Python API are made from one table (core/run/parameters.py), so each parameter and output of
a QGIS algorithm is on the command line (with QGIS's default in ``--help``) and in the API
(with QGIS's default as the keyword's), and a run through the command line writes the
numbers qgis_process writes.

The QGIS side is read from the algorithms' own parameterDefinitions(), not from the table.
"""
import inspect
import os
import re

import numpy as np
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingDestinationParameter

from conftest import DELFT
from skyshade.core.run import api, parameters
from test_cli import skyshade

ALGORITHMS = ("horizon", "multihillshade", "pointshade")


_HELD = {}


def qgis_definitions(name):
    """The QGIS algorithm's parameterDefinitions() (the algorithm held: its definitions live
    as long as it does)."""
    from skyshade.algorithms import all_algorithms
    if name not in _HELD:
        alg = next(a for a in all_algorithms() if a.name() == name)
        alg.initAlgorithm()
        _HELD[name] = alg
    return _HELD[name].parameterDefinitions()


def cli_help(name):
    """``skyshade NAME --help``, unwrapped (a wide terminal, whitespace joined)."""
    env = dict(os.environ, COLUMNS="2000")
    p = skyshade(name, "--help", env=env)
    assert p.returncode == 0, p.stderr
    return " ".join(p.stdout.split())


def _same_default(shown, qgis):
    if qgis is None:
        return shown in ("none", "required")
    if isinstance(qgis, bool):
        return shown == ("on" if qgis else "off")
    if isinstance(qgis, (int, float)):
        return float(shown) == float(qgis)
    return shown == str(qgis)


@pytest.mark.parametrize("name", ALGORITHMS)
def test_help_lists_every_parameter_with_qgis_default(qgis_app, name):
    text = cli_help(name)
    missing, wrong = [], []
    for d in qgis_definitions(name):
        m = re.search(rf"(?<![A-Z_]){d.name()}; default: ([^\]]+)\]", text)
        if m is None:
            missing.append(d.name())
        elif not isinstance(d, QgsProcessingDestinationParameter) and not _same_default(
                m.group(1), d.defaultValue()):
            wrong.append(f"{d.name()}: --help {m.group(1)!r}, QGIS {d.defaultValue()!r}")
    assert not missing, f"skyshade {name} --help lacks {missing}"
    assert not wrong, wrong


@pytest.mark.parametrize("name", ALGORITHMS)
def test_api_keywords_have_qgis_defaults(qgis_app, name):
    """Each QGIS parameter has its API keyword (the table's name for it) on the array
    function or the file function, with QGIS's default where the keyword takes one."""
    arrays = inspect.signature(getattr(api, name)).parameters
    files = inspect.signature(getattr(api, name + "_file")).parameters
    for d in qgis_definitions(name):
        kw = parameters.parameter(name, d.name()).api
        assert kw in arrays or kw in files or kw == "dst_path", (d.name(), kw)
        given = arrays.get(kw, files.get(kw))
        if given is None or isinstance(d, QgsProcessingDestinationParameter) or \
                given.default is inspect.Parameter.empty or d.defaultValue() is None:
            continue
        assert type(given.default) is type(d.defaultValue()) or isinstance(
            d.defaultValue(), (int, float)) and not isinstance(d.defaultValue(), bool)
        assert given.default == d.defaultValue(), (d.name(), given.default)


def test_table_order_is_qgis_order(qgis_app):
    for name in ALGORITHMS:
        assert [d.name() for d in qgis_definitions(name)] == \
            [p.name for p in parameters.parameters(name)]


def _bands(path):
    ds = gdal.Open(str(path))
    out = []
    for b in range(1, ds.RasterCount + 1):
        a = ds.GetRasterBand(b).ReadAsArray().astype(np.float64)
        a[a == -9999.0] = np.nan
        out.append(a)
    return np.array(out)


def _close(a, b):
    assert a.shape == b.shape
    assert np.array_equal(np.isnan(a), np.isnan(b))
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-6, equal_nan=True)


@pytest.mark.slow
@pytest.mark.parametrize("sky", ["overcast", "overcast:0.3;spot:315,45,50,1,rgb=1/0.9/0.7"])
def test_cli_sky_and_openness_write_what_qgis_process_writes(tmp_path, plugin_dir_env,
                                                             run_qgis_process, sky):
    """``skyshade horizon dem v --sky ... --positive-openness p --negative-openness n``
    against qgis_process with the same parameters, every band to 1e-6 (a coloured sky's
    three bands too)."""
    cli, qgs = tmp_path / "cli", tmp_path / "qgis"
    cli.mkdir()
    qgs.mkdir()
    p = skyshade("horizon", DELFT, cli / "v.tif", "--sectors", "16", "--sky", sky,
                 "--positive-openness", cli / "p.tif", "--negative-openness", cli / "n.tif",
                 "--shadow-weight", "0.2", "-q")
    assert p.returncode == 0, p.stderr
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--SECTORS=16",
                             f"--SKY={sky}", "--SHADOW_WEIGHT=0.2", f"--OUTPUT={qgs / 'v.tif'}",
                             f"--POSITIVE_OPENNESS={qgs / 'p.tif'}",
                             f"--NEGATIVE_OPENNESS={qgs / 'n.tif'}"], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for f in ("v.tif", "p.tif", "n.tif"):
        _close(_bands(cli / f), _bands(qgs / f))
    assert _bands(cli / "v.tif").shape[0] == (3 if "rgb" in sky else 1)


@pytest.mark.slow
def test_cli_albedo_raster_and_multihillshade_sky_write_what_qgis_process_writes(
        tmp_path, plugin_dir_env, run_qgis_process):
    albedo = tmp_path / "albedo.tif"
    src = gdal.Open(str(DELFT))
    rows, cols = src.RasterYSize, src.RasterXSize
    ds = gdal.GetDriverByName("GTiff").Create(str(albedo), cols, rows, 1, gdal.GDT_Float32)
    ds.SetGeoTransform(src.GetGeoTransform())
    ds.SetProjection(src.GetProjection())
    a = np.random.default_rng(1).uniform(-0.2, 1.2, (rows, cols)).astype(np.float32)
    a[3:9, 4:20] = -1.0
    ds.GetRasterBand(1).SetNoDataValue(-1.0)
    ds.GetRasterBand(1).WriteArray(a)
    ds = src = None
    p = skyshade("horizon", DELFT, tmp_path / "v.tif", "--sectors", "8", "--albedo-raster",
                 albedo, "--interreflection", "-q")
    assert p.returncode == 0, p.stderr
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--SECTORS=8",
                             f"--ALBEDO_RASTER={albedo}", "--INTERREFLECTION=true",
                             f"--OUTPUT={tmp_path / 'q.tif'}"], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    _close(_bands(tmp_path / "v.tif"), _bands(tmp_path / "q.tif"))
    # with interreflection and albedo 1 every cell would be 1: the raster's reflectances are used
    assert np.nanstd(_bands(tmp_path / "v.tif")) > 0.01
    p = skyshade("multihillshade", DELFT, tmp_path / "m.tif", "--samples", "25", "--sky",
                 "overcast", "--no-shadows", "-q")
    assert p.returncode == 0, p.stderr
    proc = run_qgis_process(["run", "skyshade:multihillshade", f"--INPUT={DELFT}",
                             "--SAMPLES=25", "--SKY=overcast", "--SHADOWS=false",
                             f"--OUTPUT={tmp_path / 'qm.tif'}"], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    _close(_bands(tmp_path / "m.tif"), _bands(tmp_path / "qm.tif"))


def test_api_openness_and_coloured_sky():
    """The array API's openness outputs and a coloured sky's three bands, against the
    file API (the command line's path) on the same DEM."""
    z = np.random.default_rng(4).normal(size=(40, 50)).cumsum(0).cumsum(1) * 0.3
    r = api.horizon(z, cell_size=1.0, sectors=8, sky="overcast;spot:315,45,50,1,rgb=1/0.9/0.7",
                    positive_openness=True, negative_openness=True)
    v, sky_view, horizons, log = r          # still four fields
    assert v.shape == (3, 40, 50) and sky_view is None and horizons is None
    assert r.positive_openness.shape == (40, 50) and r.negative_openness.shape == (40, 50)
    # an open plain's openness is 90 degrees; rough terrain averages near it
    assert 60 < np.nanmean(r.positive_openness) < 120
    m = api.multihillshade(z, cell_size=1.0, samples=25, sky="uniform;spot:135,30,20,1,"
                           "rgb=0.6/0.7/1")
    assert m.shape == (3, 40, 50)
    rho = np.random.default_rng(5).uniform(0, 1, z.shape)
    a = api.horizon(z, cell_size=1.0, sectors=8, albedo_raster=rho)
    np.testing.assert_array_equal(a.v, api.horizon(z, cell_size=1.0, sectors=8, albedo=rho).v)
    assert not np.array_equal(a.v, api.horizon(z, cell_size=1.0, sectors=8).v)


def test_rules_are_one_for_api_and_cli(tmp_path):
    """The command line and the API refuse a value by the same rule, in the same words."""
    from skyshade.core.run.planning import InputProblem
    with pytest.raises(InputProblem) as e:
        api.horizon(np.zeros((10, 10)), cell_size=1.0, tolerance=0.0)
    p = skyshade("horizon", DELFT, tmp_path / "v.tif", "--tolerance", "0")
    assert p.returncode == 2 and str(e.value) in p.stderr, (p.stderr, str(e.value))
    assert "TOLERANCE: 0 is out of range. Give a value from 1e-05 to 0.1" in p.stderr
    p = skyshade("horizon", DELFT, tmp_path / "v.tif", "--sky", "cloudy")
    assert p.returncode == 2 and "SKY: 'cloudy' is not a sky" in p.stderr
    p = skyshade("horizon", DELFT, "--sectors", "8")
    assert p.returncode == 2 and "OUTPUT: no output is asked for" in p.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name, kwargs, words", [
    # the words tests/test_failure_regimes.py expects from QGIS for the same values
    ("horizon", dict(tile_size=-1), "TILE_SIZE: -1 is out of range. Give a value of at least 0"),
    ("horizon", dict(tolerance=0.0), "TOLERANCE: 0 is out of range. Give a value from 1e-05 to 0.1"),
    ("horizon", dict(sector_value=7), "SECTOR_VALUE: '7' is not one of the choices. Give the "
                                      "index of one: 0 = Centre ray"),
    ("horizon", dict(albedo=1.5), "ALBEDO: 1.5 is outside 0..1"),
    ("horizon", dict(radius=float("nan")), "RADIUS: nan m is not a finite distance"),
    ("multihillshade", dict(shadow_weight=2.0), "SHADOW_WEIGHT: 2.0 is outside 0..1"),
    ("multihillshade", dict(samples=100), "SAMPLES: 100 sources cannot be spread evenly"),
    ("pointshade", dict(altitude=0.0), "ALTITUDE: 0.0 deg is not a light above the horizon"),
    ("pointshade", dict(azimuth=400.0), "AZIMUTH: 400.0 is outside 0..360"),
    ("pointshade", dict(shadow_darkening=-0.1), "SHADOW_DARKENING: -0.1 is outside 0..1"),
    ("pointshade", dict(z_factor=-2.0), "Z_FACTOR: -2.0 is not a usable vertical exaggeration"),
])
def test_api_refuses_in_qgis_words(name, kwargs, words):
    from skyshade.core.run.planning import InputProblem
    with pytest.raises(InputProblem) as e:
        getattr(api, name)(np.zeros((10, 10)), cell_size=1.0, **kwargs)
    assert str(e.value).startswith(words), str(e.value)
