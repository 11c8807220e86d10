"""End to end through qgis_process (Debian: /usr/bin/qgis_process.bin), as users and CI run it.

Each call starts a QGIS (about 2 s here). The plugin is loaded from a temporary QGIS_PLUGINPATH
holding a ``skyshade`` symlink to the checkout, with a temporary profile (conftest.py).
"""
import json
import re

import numpy as np
import pytest
from osgeo import gdal

from conftest import DELFT, ROOT, make_qgis_env, run_qgis_process
from test_plugin import expected_algorithms

gdal.UseExceptions()


def output_of(proc):
    return proc.stdout + proc.stderr


def test_plugins_enable(tmp_path):
    env = make_qgis_env(tmp_path)
    before = run_qgis_process(["list"], env)
    assert before.returncode == 0, output_of(before)
    assert "skyshade:horizon" not in before.stdout  # not enabled in a fresh profile
    proc = run_qgis_process(["plugins", "enable", "skyshade"], env)
    assert proc.returncode == 0, output_of(proc)
    after = run_qgis_process(["list"], env)
    assert "skyshade:horizon" in after.stdout, output_of(after)


def test_list_shows_algorithms_under_skyshade(plugin_dir_env):
    proc = run_qgis_process(["list"], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    lines = proc.stdout.splitlines()
    assert "SkyShade" in [line.strip() for line in lines]
    start = [line.strip() for line in lines].index("SkyShade")
    listed = {}
    for line in lines[start + 1:]:
        if not line.startswith("\t"):
            break  # the next provider's heading
        alg_id, _, name = line.strip().partition("\t")
        listed[alg_id] = name.strip()
    assert listed == {f"skyshade:{k}": v for k, v in expected_algorithms().items()}


@pytest.mark.slow
def test_run_horizon_keeps_the_grid(plugin_dir_env, tmp_path):
    out = tmp_path / "v.tif"
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1",
                             f"--OUTPUT={out}"], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    assert "Traceback" not in output_of(proc)
    assert out.exists()
    src, dst = gdal.Open(str(DELFT)), gdal.Open(str(out))
    assert (dst.RasterXSize, dst.RasterYSize) == (src.RasterXSize, src.RasterYSize)
    assert dst.RasterCount == 1
    np.testing.assert_allclose(dst.GetGeoTransform(), src.GetGeoTransform(), rtol=0, atol=1e-9)
    src_srs, dst_srs = src.GetSpatialRef(), dst.GetSpatialRef()
    assert dst_srs is not None and dst_srs.IsSame(src_srs)
    band = dst.GetRasterBand(1)
    v = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    valid = v[np.isfinite(v) & (v != nd)] if nd is not None else v[np.isfinite(v)]
    assert valid.size > 0.5 * v.size
    assert valid.min() >= 0.0 and valid.max() <= 1.0 + 1e-6


@pytest.mark.slow
def test_json_run_returns_outputs(plugin_dir_env, tmp_path):
    out = tmp_path / "v.tif"
    sv = tmp_path / "svf.tif"
    proc = run_qgis_process(["--json", "run", "skyshade:horizon", f"--INPUT={DELFT}",
                             "--BAND=1", "--SECTORS=16", f"--OUTPUT={out}",
                             f"--SKY_VIEW={sv}"], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    doc = json.loads(proc.stdout[proc.stdout.index("{"):])
    assert doc["algorithm_details"]["id"] == "skyshade:horizon"
    assert doc["results"]["OUTPUT"] == str(out)
    assert doc["results"]["SKY_VIEW"] == str(sv)
    assert out.exists() and sv.exists()


def test_bad_parameter_fails_naming_it(plugin_dir_env, tmp_path):
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1",
                             "--SECTORS=2", f"--OUTPUT={tmp_path / 'v.tif'}"], plugin_dir_env)
    assert proc.returncode != 0
    assert "SECTORS" in output_of(proc)
    assert "Traceback" not in output_of(proc)
    assert not (tmp_path / "v.tif").exists()


def test_help_prints_clean_text(plugin_dir_env):
    proc = run_qgis_process(["help", "skyshade:horizon"], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    text = proc.stdout
    assert "Diffuse sky shade (horizon)" in text
    for name in ("INPUT", "BAND", "Z_FACTOR", "SECTORS", "OUTPUT"):
        assert re.search(rf"^{name}: ", text, re.M), name
    description = text.split("\nArguments\n")[0]  # QGIS itself prints <outputRaster> later
    assert not re.search(r"</?[a-zA-Z][^>]*>", description), "HTML tags in qgis_process help"
    assert "Traceback" not in output_of(proc)


def test_checkout_name_does_not_matter():
    """The plugin is always loaded through a link named skyshade, whatever the folder."""
    assert (ROOT / "__init__.py").exists()


# --- every shading algorithm on the command line (issue 7) ----------------------------------
SHADERS = [n for n in ("horizon", "multihillshade", "pointshade") if n in expected_algorithms()]
# a run of each, every output asked for; small settings keep each to a few seconds
RUNS = {
    "horizon": ["--SECTORS=8", "--OUTPUT={d}/v.tif", "--SKY_VIEW={d}/svf.tif",
                "--HORIZONS={d}/hz.tif", "--POSITIVE_OPENNESS={d}/po.tif",
                "--NEGATIVE_OPENNESS={d}/no.tif", "--SKY_VIEW_COSINE={d}/svfc.tif",
                "--HORIZONS_GRASS={d}/grass", "--HORIZON_STEP=90"],
    "multihillshade": ["--SAMPLES=25", "--OUTPUT={d}/v.tif"],
    "pointshade": ["--AZIMUTH=300", "--ALTITUDE=30", "--OUTPUT={d}/s.tif"],
}
# a bad value of each, and the parameter the message must name
BAD = {
    "horizon": ("--SECTORS=2", "SECTORS"),
    "multihillshade": ("--SAMPLES=50", "SAMPLES"),
    "pointshade": ("--ALTITUDE=0", "ALTITUDE"),
}


def outputs_of(name):
    from qgis.core import QgsApplication

    alg = QgsApplication.processingRegistry().algorithmById(f"skyshade:{name}")
    return {o.name() for o in alg.outputDefinitions()}


@pytest.mark.parametrize("name", SHADERS)
def test_help_of_every_algorithm_is_clean_text(plugin_dir_env, skyshade_provider, name):
    proc = run_qgis_process(["help", f"skyshade:{name}"], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    description = proc.stdout.split("\nArguments\n")[0]
    assert not re.search(r"</?[a-zA-Z][^>]*>", description), "HTML tags in qgis_process help"
    assert "&amp;" not in description and "&lt;" not in description
    assert "Kennelly" in description
    from qgis.core import QgsApplication

    alg = QgsApplication.processingRegistry().algorithmById(f"skyshade:{name}")
    for p in alg.parameterDefinitions():
        assert re.search(rf"^{p.name()}: ", proc.stdout, re.M), p.name()


@pytest.mark.slow
@pytest.mark.parametrize("name", SHADERS)
def test_json_run_of_every_algorithm_returns_every_output(plugin_dir_env, skyshade_provider,
                                                          tmp_path, name):
    args = [a.format(d=tmp_path) for a in RUNS[name]]
    proc = run_qgis_process(["--json", "run", f"skyshade:{name}", f"--INPUT={DELFT}",
                             "--BAND=1", *args], plugin_dir_env)
    assert proc.returncode == 0, output_of(proc)
    doc = json.loads(proc.stdout[proc.stdout.index("{"):])
    results = doc["results"]
    assert set(results) == outputs_of(name), results
    for value in results.values():
        assert value and (tmp_path / value).exists(), results


@pytest.mark.parametrize("name", SHADERS)
def test_bad_parameter_of_every_algorithm_exits_nonzero_naming_it(plugin_dir_env, tmp_path,
                                                                   name):
    bad, param = BAD[name]
    out = tmp_path / "out.tif"
    proc = run_qgis_process(["run", f"skyshade:{name}", f"--INPUT={DELFT}", "--BAND=1", bad,
                             f"--OUTPUT={out}"], plugin_dir_env)
    assert proc.returncode != 0, output_of(proc)
    assert param in output_of(proc)
    assert "Traceback" not in output_of(proc)
    assert not out.exists()
