"""Without Numba, SkyShade fails with an actionable message, said once, and QGIS carries on;
skyshade:installnumba installs Numba into the profile's own folder (core/numba_install.py).

Simulated in-process (``sys.modules["numba"] = None`` makes every ``import numba`` raise
ImportError, with the loaded kernel modules forgotten) and end to end (qgis_process with a
``numba`` package on PYTHONPATH that raises ImportError; qgis_process on the system's Python,
which has no Numba, for the installer).
"""
import json
import os
import stat
import sys
import textwrap

import numpy as np
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException

import conftest
from conftest import DELFT, run_qgis_process
from feedbacks import LogFeedback

gdal.UseExceptions()

INSTALL_HINTS = ("pip install numba", "OSGeo4W", "conda install -c conda-forge numba",
                 "python3-numba", "skyshade:installnumba")
HELP_FIRST_LINE = "SkyShade needs the Python package 'numba'"


@pytest.fixture
def numba_hidden(monkeypatch):
    from skyshade.core import numba_runtime

    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.setattr(numba_runtime, "_loaded", {})
    for name in list(sys.modules):
        if name.startswith("skyshade.core.kernels."):
            monkeypatch.delitem(sys.modules, name)
    yield monkeypatch


def small_dem(path, n=24):
    y, x = np.mgrid[0:n, 0:n]
    z = (5.0 * np.exp(-((x - n / 2) ** 2 + (y - n / 2) ** 2) / 30.0)).astype(np.float32)
    ds = gdal.GetDriverByName("GTiff").Create(str(path), n, n, 1, gdal.GDT_Float32)
    ds.SetGeoTransform([100000.0, 2.0, 0.0, 450000.0, 0.0, -2.0])
    from osgeo import osr
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(28992)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(z)
    ds.GetRasterBand(1).SetNoDataValue(-9999.0)
    ds = None
    return str(path)


def assert_install_help(text):
    for hint in INSTALL_HINTS:
        assert hint in text, f"{hint!r} missing from:\n{text}"


def test_require_kernels_raises_processing_exception(numba_hidden, qgis_app):
    from skyshade.algorithms import kernels

    with pytest.raises(QgsProcessingException) as info:
        kernels.require_kernels()
    assert_install_help(str(info.value))


def test_processing_run_fails_then_qgis_carries_on(numba_hidden, skyshade_provider, tmp_path):
    import processing

    dem = small_dem(tmp_path / "dem.tif")
    params = {"INPUT": dem, "BAND": 1, "SECTORS": 8, "OUTPUT": str(tmp_path / "v.tif")}
    feedback = LogFeedback()
    with pytest.raises(QgsProcessingException) as info:
        processing.run("skyshade:horizon", params, feedback=feedback)
    # the instructions once, in the log; the error (which QGIS repeats) one line naming the
    # installer and, on Debian/Ubuntu, the distribution's package
    assert_install_help(feedback.text)
    assert feedback.text.count(HELP_FIRST_LINE) == 1
    short = str(info.value)
    assert "\n" not in short and HELP_FIRST_LINE not in short
    assert "skyshade:installnumba" in short and "Install Numba for SkyShade" in short

    numba_hidden.undo()  # Numba is back: the same QGIS runs the algorithm
    params["OUTPUT"] = str(tmp_path / "v2.tif")
    result = processing.run("skyshade:horizon", params)
    v = gdal.Open(result["OUTPUT"]).ReadAsArray()
    assert v.shape == (24, 24) and np.isfinite(v).all()


@pytest.mark.slow
def test_qgis_process_without_numba(plugin_dir_env, tmp_path):
    fake = tmp_path / "no_numba" / "numba"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text(
        'raise ImportError("numba hidden by the SkyShade test suite")\n')
    env = dict(plugin_dir_env)
    env["PYTHONPATH"] = str(fake.parent) + ":" + env.get("PYTHONPATH", "")
    out = tmp_path / "v.tif"
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1",
                             f"--OUTPUT={out}"], env)
    text = proc.stdout + proc.stderr
    assert proc.returncode > 0, text  # a clean failure, not a crash (negative = signal)
    assert_install_help(text)
    assert text.count(HELP_FIRST_LINE) == 1, text  # said once (QGIS prints errors 3 times)
    assert "numba hidden by the SkyShade test suite" in text


# --------------------------------------------------------------------------------------------
# The installer: the version table, pip's arguments, the message bar, end to end
# --------------------------------------------------------------------------------------------
def test_numba_release_follows_the_numpy_qgis_runs():
    from skyshade.core import numba_install as ni

    assert ni.numba_requirement("1.24.2") == "numba>=0.61,<0.69"   # Debian 12
    assert ni.numba_requirement("2.2.4") == "numba>=0.61,<0.69"    # Debian 13
    assert ni.numba_requirement("1.21.5") == "numba>=0.57,<0.59"
    assert ni.numba_requirement("1.23.0") == "numba>=0.59,<0.61"
    assert ni.numba_requirement("2.6.0") == "numba>=0.69"
    with pytest.raises(ni.NumbaInstallError, match="older than any Numba"):
        ni.numba_requirement("1.20.3")


FAKE_PIP = textwrap.dedent("""\
    #!{python}
    import json, os, sys
    args = sys.argv[1:]
    with open({log!r}, "a") as f:
        f.write(json.dumps(args) + "\\n")
    if "--report" in args:
        with open(args[args.index("--report") + 1], "w") as f:
            json.dump({{"install": [
                {{"metadata": {{"name": "numpy", "version": "1.24.2"}}}},
                {{"metadata": {{"name": "numba", "version": "0.68.1"}}}},
                {{"metadata": {{"name": "llvmlite", "version": "0.50.0"}}}}]}}, f)
    elif "--target" in args:
        target = args[args.index("--target") + 1]
        os.makedirs(os.path.join(target, "numba"), exist_ok=True)
        open(os.path.join(target, "numba", "__init__.py"), "w").write("__version__ = '0.68.1'\\n")
""")


def test_installer_pins_numpy_and_installs_only_numba_and_llvmlite(tmp_path, monkeypatch):
    """pip resolves Numba against numpy==<the NumPy running here>, then installs numba and
    llvmlite alone (--no-deps) with --target into the folder, which goes on sys.path."""
    from skyshade.core import numba_install as ni

    log = tmp_path / "pip.log"
    fake = tmp_path / "python3"
    fake.write_text(FAKE_PIP.format(python=sys.executable, log=str(log)))
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    folder = tmp_path / "profile" / "python" / "skyshade-deps"
    monkeypatch.setattr(sys, "path", list(sys.path))
    versions = ni.install_numba(str(folder), numpy_version="1.24.2", python=str(fake),
                                log=lambda line: None)
    assert versions == {"numba": "0.68.1", "llvmlite": "0.50.0"}
    dry, real = [json.loads(line) for line in log.read_text().splitlines()]
    assert dry[:3] == ["-m", "pip", "install"] and "--dry-run" in dry
    assert "numpy==1.24.2" in dry and "numba>=0.61,<0.69" in dry
    assert real[:3] == ["-m", "pip", "install"] and "--no-deps" in real
    assert real[real.index("--target") + 1] == str(folder)
    assert "numba==0.68.1" in real and "llvmlite==0.50.0" in real
    assert not any(a.startswith("numpy") for a in real)
    assert "--user" not in dry + real
    assert sys.path[-1] == str(folder) and sys.path.count(str(folder)) == 1
    ni.add_to_path(str(folder))
    assert sys.path.count(str(folder)) == 1


def test_installer_failure_names_the_cause(tmp_path):
    from skyshade.core import numba_install as ni

    fake = tmp_path / "python3"
    fake.write_text(f"#!{sys.executable}\nimport sys\nprint('No module named pip', "
                    "file=sys.stderr)\nsys.exit(1)\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    with pytest.raises(ni.NumbaInstallError, match="python3-numba"):
        ni.install_numba(str(tmp_path / "deps"), numpy_version="1.24.2", python=str(fake),
                         log=lambda line: None)
    assert not (tmp_path / "deps").exists()


def test_installer_algorithm_with_numba_present_installs_nothing(skyshade_provider):
    import numba
    import processing

    feedback = LogFeedback()
    result = processing.run("skyshade:installnumba", {}, feedback=feedback)
    assert result["NUMBA_VERSION"] == numba.__version__
    assert "nothing to install" in feedback.text


class FakeIface:
    def __init__(self):
        from qgis.gui import QgsMessageBar
        self.bar = QgsMessageBar()

    def messageBar(self):  # noqa: N802
        return self.bar


def test_message_bar_offers_the_installer_only_without_numba(qgis_app, monkeypatch):
    import skyshade
    from skyshade.algorithms import installnumba

    plugin = skyshade.classFactory(FakeIface())
    assert plugin.offer_numba() is None  # Numba imports: no message
    monkeypatch.setattr(installnumba, "import_numba", lambda: None)
    item = plugin.offer_numba()
    assert item is not None and plugin.iface.bar.currentItem() is item
    assert "Numba" in item.text() and "installnumba" in item.text()


def _system_qgis_env(base):
    """qgis_process on the system's Python alone (no venv site-packages: no Numba), the plugin
    at the stable path (Numba's cache of the kernels reused)."""
    plugins = conftest.qgisenv.link_plugin(str(conftest.STABLE_PLUGINS_DIR), str(conftest.ROOT))
    base_env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return conftest.qgisenv.qgis_process_env(plugins, str(base / "config"), [],
                                             os.environ.get("NUMBA_CACHE_DIR"), base=base_env)


@pytest.mark.slow
def test_qgis_without_numba_installs_it_then_runs_horizon(plugin_dir_env, tmp_path):
    """A QGIS whose Python has no Numba: horizon says how to get it; skyshade:installnumba
    (pip from PyPI) puts Numba and llvmlite, not NumPy, into the profile's skyshade-deps; the
    next qgis_process finds it there and horizon runs."""
    import subprocess
    probe = subprocess.run(["/usr/bin/python3", "-c", "import numba"], capture_output=True)
    if probe.returncode == 0:
        pytest.skip("the system's Python has Numba: no QGIS without it to test")
    env = _system_qgis_env(tmp_path)
    assert run_qgis_process(["plugins", "enable", "skyshade"], env).returncode == 0
    out = tmp_path / "v.tif"
    args = ["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1", "--SECTORS=8",
            f"--OUTPUT={out}"]
    # the kernels compiled once into Numba's cache by the venv's Numba (the same release, the
    # same plugin path), so that the run after the install loads them instead of compiling
    warm = run_qgis_process(args[:-1] + [f"--OUTPUT={tmp_path / 'warm.tif'}"], plugin_dir_env,
                            timeout=1800)
    assert warm.returncode == 0, warm.stdout[-2000:] + warm.stderr[-2000:]
    before = run_qgis_process(args, env)
    assert before.returncode > 0 and "skyshade:installnumba" in before.stdout + before.stderr
    proc = run_qgis_process(["--json", "run", "skyshade:installnumba"], env, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = json.loads(proc.stdout[proc.stdout.index("{"):])["results"]
    folder = tmp_path / "config" / "profiles" / "default" / "python" / "skyshade-deps"
    assert os.path.samefile(results["FOLDER"], folder)
    names = sorted(os.listdir(folder))
    assert "numba" in names and "llvmlite" in names
    assert not [n for n in names if n.lower().startswith("numpy")]
    after = run_qgis_process(args, env, timeout=900)
    assert after.returncode == 0, after.stdout + after.stderr
    v = gdal.Open(str(out)).ReadAsArray()
    assert v.shape == gdal.Open(str(DELFT)).ReadAsArray().shape
