"""Shared fixtures of the SkyShade test suite.

* The repository root is importable as the package ``skyshade`` (tests/_pkg.py), whatever the
  checkout's folder is called.
* ``skyshade_provider`` (session): the provider registered through the plugin class
  (``classFactory(None).initProcessing()``, as qgis_process does), with Processing initialised,
  so tests can call ``processing.run("skyshade:...", ...)``.
* ``plugin_dir_env`` (session): an environment for ``qgis_process.bin`` with a
  QGIS_PLUGINPATH holding a ``skyshade`` symlink to the repository root (under build/, at a
  fixed path so that Numba's cache is reused), a temporary QGIS_CUSTOM_CONFIG_PATH in which
  the plugin is enabled, and this interpreter's (the venv's)
  site-packages on PYTHONPATH (Numba). ``make_qgis_env(dir)`` builds one without enabling.
* ``run_qgis_process(args, env)``: a plain function (also a fixture of that name) running
  ``qgis_process.bin ARGS`` without stdin, returning a text CompletedProcess.

pytest-qgis starts the QgsApplication before this file is imported, offscreen when
QT_QPA_PLATFORM=offscreen is set (``make test`` sets it).
"""
import importlib.util
import os
import pathlib
import signal
import site
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import _pkg  # noqa: E402  (registers the repository root as package "skyshade")

ROOT = _pkg.ROOT
DATA = ROOT / "data"
DELFT = DATA / "delft_ahn3_dsm_1m.tif"
BIG_TUJUNGA = DATA / "bigtujunga_srtm1_utm11n_30m.tif"

# Compiled kernels go to build/, never beside the sources (set before anything imports numba).
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))

# A suite started as a background job of a non-interactive shell inherits SIGINT ignored, and
# so would every command line it starts (an ignored signal stays ignored across exec): the
# tests of Ctrl-C would see a run that never hears it.  Their children hear it as a terminal's.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


def run_readme_example(marker, tmp_path, python=None):
    """The README's Python block between ``<!-- marker -->`` lines, run in a fresh interpreter
    in ``tmp_path`` (with the Delft DEM under data/ and the checkout as package skyshade; with
    ``python``, that interpreter and the skyshade installed there); returns the
    CompletedProcess."""
    import re
    import shutil
    import subprocess
    import sys
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    code = re.search(rf"<!-- {marker} -->\n```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "data").mkdir()
    shutil.copy(DELFT, tmp_path / "data" / DELFT.name)
    tests = os.path.dirname(os.path.abspath(__file__))
    boot = "" if python else f"import sys; sys.path.insert(0, {tests!r}); import _pkg\n"
    env = dict(os.environ)
    env.setdefault("NUMBA_CACHE_DIR", str(ROOT / "build" / "numba-cache"))
    return subprocess.run([python or sys.executable, "-c", boot + code], cwd=tmp_path,
                          capture_output=True, text=True, env=env, timeout=600)


def _load_qgisenv():
    spec = importlib.util.spec_from_file_location("skyshade_qgisenv",
                                                  ROOT / "scripts" / "qgisenv.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


qgisenv = _load_qgisenv()
QGIS_PROCESS = qgisenv.qgis_process_executable


def interpreter_site_packages():
    """The running interpreter's own site-packages (the venv's), not the system's."""
    if sys.prefix == sys.base_prefix:
        return []
    prefix = os.path.realpath(sys.prefix)
    return [p for p in site.getsitepackages()
            if os.path.realpath(p).startswith(prefix + os.sep) and os.path.isdir(p)]


# Numba's cache is keyed by the kernel file's path, so the plugin link that qgis_process runs
# through stays at one path across sessions (a new temporary path would recompile, ~20 s).
STABLE_PLUGINS_DIR = ROOT / "build" / "qgis" / "plugins"  # the one `make demo` uses


def make_qgis_env(base_dir, extra_pythonpath=(), plugins_dir=None):
    """A qgis_process env: a profile in base_dir/config, QGIS_PLUGINPATH = plugins_dir (default
    base_dir/plugins) holding a ``skyshade`` symlink to ROOT; the plugin is not enabled."""
    base_dir = pathlib.Path(base_dir)
    plugins = qgisenv.link_plugin(str(plugins_dir or base_dir / "plugins"), str(ROOT))
    return qgisenv.qgis_process_env(
        plugins, str(base_dir / "config"),
        [*extra_pythonpath, *interpreter_site_packages()],
        os.environ.get("NUMBA_CACHE_DIR"))


def run_qgis_process(args, env, timeout=600):
    """Run ``qgis_process.bin ARGS`` without stdin; returns CompletedProcess (text)."""
    return qgisenv.run_qgis_process(list(args), env, timeout=timeout)


@pytest.fixture(scope="session")
def plugin_dir_env(tmp_path_factory):
    """Env dict for qgis_process.bin with SkyShade enabled in a temporary profile."""
    env = make_qgis_env(tmp_path_factory.mktemp("qgis_process"), plugins_dir=STABLE_PLUGINS_DIR)
    proc = run_qgis_process(["plugins", "enable", "skyshade"], env)
    assert proc.returncode == 0, f"plugins enable skyshade failed:\n{proc.stdout}\n{proc.stderr}"
    return env


@pytest.fixture(name="run_qgis_process", scope="session")
def run_qgis_process_fixture():
    return run_qgis_process


@pytest.fixture(scope="session")
def skyshade_provider(qgis_app, qgis_processing):
    """The 'skyshade' provider, registered as qgis_process does it (classFactory(None))."""
    from qgis.core import QgsApplication

    import skyshade

    registry = QgsApplication.processingRegistry()
    assert registry.providerById("skyshade") is None, \
        "a 'skyshade' provider is already registered (a test did not unload its plugin)"
    plugin = skyshade.classFactory(None)
    plugin.initProcessing()
    provider = registry.providerById("skyshade")
    assert provider is not None
    yield provider
    plugin.unload()


def pytest_collection_modifyitems(session, config, items):
    """Run tests/test_plugin.py first: it registers and unregisters the provider itself, which
    must happen before the session-wide ``skyshade_provider`` holds the provider id."""
    first = [i for i in items if i.path.name == "test_plugin.py"]
    if first:
        items[:] = first + [i for i in items if i.path.name != "test_plugin.py"]


# pytest's exit status, kept for pytest_unconfigure
_STATUS = pytest.StashKey[int]()


def pytest_sessionfinish(session, exitstatus):
    session.config.stash[_STATUS] = int(exitstatus)


@pytest.hookimpl(tryfirst=True)
def pytest_unconfigure(config):
    """The suite's process ends with its status once pytest has reported (the summary and
    --junitxml are written by then), skipping the teardown of QGIS, Qt and Numba's threads:
    a fresh-clone CI run saw glibc abort there ("corrupted size vs. prev_size while
    consolidating") after every test had passed.  Subprocesses the tests start are not
    affected."""
    status = config.stash.get(_STATUS, None)
    if status is None:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
