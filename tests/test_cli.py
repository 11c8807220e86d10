"""The ``skyshade`` command line (cli.py), run as a subprocess without QGIS.

Exit status 0 done, 2 bad arguments (the message names the parameter and the fix, in the
words of QGIS), 1 failure, 130 Ctrl-C; a failed or cancelled run leaves no output."""
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from osgeo import gdal

from conftest import DATA, DELFT, ROOT
from skyshade.core.run import api

TESTS = pathlib.Path(__file__).resolve().parent
# the repository root as package "skyshade" (tests/_pkg.py), qgis made unimportable first
BOOT = ("import sys, importlib.abc\n"
        "class NoQgis(importlib.abc.MetaPathFinder):\n"
        "    def find_spec(self, name, path, target=None):\n"
        "        if name == 'qgis' or name.startswith('qgis.'):\n"
        "            raise ImportError('qgis is not available here')\n"
        "sys.meta_path.insert(0, NoQgis())\n"
        f"sys.path.insert(0, {str(TESTS)!r}); import _pkg\n"
        "from skyshade.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n")


def _env():
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))
    return env


def skyshade(*args, timeout=600, env=None):
    return subprocess.run([sys.executable, "-c", BOOT, *map(str, args)], capture_output=True,
                          text=True, env=env or _env(), timeout=timeout,
                          stdin=subprocess.DEVNULL)


def _read(path):
    ds = gdal.Open(str(path))   # held: a band outlives no dataset
    a = ds.GetRasterBand(1).ReadAsArray().astype(np.float64)
    a[a == -9999.0] = np.nan
    return a


def test_help_gives_units_and_defaults():
    top = skyshade("--help")
    assert top.returncode == 0 and "horizon" in top.stdout and "multihillshade" in top.stdout
    h = skyshade("horizon", "--help")
    assert h.returncode == 0
    text = " ".join(h.stdout.split())
    for words in ("azimuth sectors, 4..1024, default 48", "[SECTORS; default: 48]",
                  "metres, >= 0, default 0 = automatic", "--sky-view PATH", "--workers N",
                  "--scheduler ADDRESS", "--positive-openness PATH", "--sky SPEC"):
        assert words in text, words
    assert "degrees clockwise from north, 0..360, default 315" in " ".join(
        skyshade("pointshade", "--help").stdout.split())


def test_horizon_writes_what_the_api_writes(tmp_path):
    p = skyshade("horizon", DELFT, tmp_path / "v.tif", "--sectors", "16", "--sky-view",
                 tmp_path / "s.tif")
    assert p.returncode == 0, p.stderr
    assert "100 %" in p.stderr                    # the progress bar reached the end
    api.horizon_file(str(DELFT), str(tmp_path / "a.tif"), sectors=16,
                     sky_view=str(tmp_path / "as.tif"))
    np.testing.assert_array_equal(_read(tmp_path / "v.tif"), _read(tmp_path / "a.tif"))
    np.testing.assert_array_equal(_read(tmp_path / "s.tif"), _read(tmp_path / "as.tif"))


@pytest.mark.parametrize("algorithm, extra", [("pointshade", ["--azimuth", "270"]),
                                              ("multihillshade", ["--samples", "25"])])
def test_other_algorithms(tmp_path, algorithm, extra):
    p = skyshade(algorithm, DELFT, tmp_path / "o.tif", "-q", *extra)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    fn = getattr(api, algorithm + "_file")
    kw = dict(azimuth=270.0) if algorithm == "pointshade" else dict(samples=25)
    fn(str(DELFT), str(tmp_path / "a.tif"), **kw)
    np.testing.assert_array_equal(_read(tmp_path / "o.tif"), _read(tmp_path / "a.tif"))


@pytest.mark.parametrize("args, words", [
    (["--sectors", "3"], "SECTORS: 3 sectors is outside 4..1024. Use 48"),
    (["--radius", "-5"], "RADIUS: -5.0 m is negative. Give 0 for the automatic radius"),
    (["--z-factor", "0"], "Z_FACTOR: 0.0 is not a usable vertical exaggeration. Give"),
    (["--band", "2"], "BAND: band 2 does not exist. Choose a band from 1 to 1"),
    (["--sectors", "many"], "argument --sectors: invalid int value"),
    (["--workers", "2", "--scheduler", "tcp://x:1"], "give one of them"),
])
def test_bad_arguments_exit_2_naming_the_parameter(tmp_path, args, words):
    p = skyshade("horizon", DELFT, tmp_path / "v.tif", *args)
    assert p.returncode == 2
    assert words in p.stderr, p.stderr
    assert list(tmp_path.iterdir()) == []


def test_bad_files(tmp_path):
    p = skyshade("horizon", tmp_path / "missing.tif", tmp_path / "v.tif")
    assert p.returncode == 2 and "INPUT: GDAL cannot read" in p.stderr
    p = skyshade("horizon", DELFT, tmp_path / "v.png")
    assert p.returncode == 2 and "OUTPUT:" in p.stderr and "Save as .tif" in p.stderr
    p = skyshade("horizon", DELFT, tmp_path / "no" / "such" / "dir" / "v.tif")
    assert p.returncode == 2 and "OUTPUT: cannot write into" in p.stderr


def test_failure_exits_1_and_leaves_nothing(tmp_path):
    bad = tmp_path / "cut.tif"
    data = DELFT.read_bytes()
    bad.write_bytes(data[: len(data) // 2])          # a truncated GeoTIFF
    out = tmp_path / "out"
    out.mkdir()
    p = skyshade("horizon", bad, out / "v.tif", "--sectors", "8")
    assert p.returncode in (1, 2), p.stderr
    assert "INPUT" in p.stderr or "failed" in p.stderr
    assert list(out.iterdir()) == []


def test_ctrl_c_exits_130_and_leaves_nothing(tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", BOOT, "horizon", str(DELFT),
                             str(tmp_path / "v.tif"), "--sectors", "1024", "--tile-size", "64",
                             "--sky-view", str(tmp_path / "s.tif")],
                            stderr=subprocess.PIPE, text=True, env=_env())
    first = proc.stderr.readline()                # the bar's first line: tiles under way
    assert first.startswith("["), first
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=120) == 130
    assert "cancelled; no output was written" in rest
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_pip_install_gives_the_command(tmp_path):
    """`pip install .` (no network: the system's setuptools) into a fresh venv gives the
    package and the `skyshade` script; numba comes from this venv (PYTHONPATH)."""
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    pip = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q",
                          "--no-build-isolation", "--no-deps", str(ROOT)],
                         capture_output=True, text=True, cwd=tmp_path)
    assert pip.returncode == 0, pip.stderr
    env = _env()
    import numba
    env["PYTHONPATH"] = str(pathlib.Path(numba.__file__).parents[1])
    check = subprocess.run([str(venv / "bin" / "python"), "-c",
                            "import sys, skyshade; f = skyshade.horizon; "
                            "print(skyshade.__file__, 'qgis' in sys.modules)"],
                           capture_output=True, text=True, env=env, cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    assert str(venv) in check.stdout and check.stdout.split()[-1] == "False"
    run = subprocess.run([str(venv / "bin" / "skyshade"), "horizon", str(DELFT),
                          str(tmp_path / "v.tif"), "--sectors", "8", "-q"],
                         capture_output=True, text=True, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert gdal.Open(str(tmp_path / "v.tif")).RasterXSize == 265


def test_version_matches_metadata():
    import configparser
    import re
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "metadata.txt", encoding="utf-8")
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert re.search(r'^version = "([^"]+)"', text, re.M).group(1) == cfg["general"]["version"]
    assert re.search(r'^dependencies = \[(.*)\]', text, re.M).group(1) == '"numpy", "numba"'
