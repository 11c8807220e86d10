"""The plugin in a QGIS application: load, register, unload, iface, provider, algorithms.

QGIS and qgis_process call ``classFactory(iface)`` (iface is None under qgis_process) and
then ``initProcessing()``; the desktop calls ``initGui()`` too. These tests run first in the
session (see conftest.py) because they register and remove the ``skyshade`` provider.
"""
import configparser
import os
import re
import subprocess
import sys
import textwrap

import pytest
from qgis.core import QgsApplication, QgsProcessingAlgorithm

import skyshade
from conftest import ROOT

# id -> (file that defines it, exact display name). An algorithm is expected once its file exists.
ALGORITHMS = {
    "horizon": ("algorithms/horizon.py", "Diffuse sky shade (horizon)"),
    "multihillshade": ("algorithms/multihillshade.py", "Diffuse sky shade (multi-hillshade)"),
    "pointshade": ("algorithms/pointshade.py", "Hillshade with cast shadows"),
    "settingsreport": ("algorithms/settingsreport.py", "Sky shade settings report"),
    "installnumba": ("algorithms/installnumba.py", "Install Numba for SkyShade"),
    "horizonprofile": ("algorithms/horizonprofile.py", "Horizon profile at points"),
}
# algorithms that take no DEM (setup tools): no INPUT / BAND, their own outputs
TOOLS = {"installnumba": "NUMBA_VERSION"}


def expected_algorithms():
    return {name: label for name, (path, label) in ALGORITHMS.items() if (ROOT / path).exists()}


def metadata_version():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "metadata.txt", encoding="utf-8")
    return cfg.get("general", "version")


class Tripwire:
    """Stands in for iface: any use of it fails the test."""

    def __getattr__(self, name):
        raise AssertionError(f"iface.{name} was used outside initGui")

    def __bool__(self):
        raise AssertionError("iface was tested outside initGui")


def registry():
    return QgsApplication.processingRegistry()


@pytest.fixture
def loaded(qgis_app):
    """Plugins created in a test, unloaded afterwards even when the test fails."""
    assert registry().providerById("skyshade") is None, "provider registered before the test"
    plugins = []
    yield plugins
    for p in plugins:
        p.unload()
    assert registry().providerById("skyshade") is None


def test_classfactory_none_then_init_processing_registers_provider(loaded):
    plugin = skyshade.classFactory(None)
    loaded.append(plugin)
    plugin.initProcessing()
    provider = registry().providerById("skyshade")
    assert provider is not None
    assert provider.id() == "skyshade"
    assert provider.name() == "SkyShade"
    names = {alg.name(): alg.displayName() for alg in provider.algorithms()}
    assert names == expected_algorithms()
    for name, label in expected_algorithms().items():
        alg = registry().algorithmById(f"skyshade:{name}")
        assert alg is not None and alg.displayName() == label
    # a second initProcessing (initGui after qgis_process-style loading) adds nothing
    plugin.initProcessing()
    assert len([p for p in registry().providers() if p.id() == "skyshade"]) == 1


def test_unload_removes_provider(loaded):
    plugin = skyshade.classFactory(None)
    plugin.initProcessing()
    assert registry().providerById("skyshade") is not None
    plugin.unload()
    assert registry().providerById("skyshade") is None
    assert registry().algorithmById("skyshade:horizon") is None
    plugin.unload()  # a second unload is harmless


def test_init_gui_with_iface_registers_provider(loaded, qgis_iface):
    plugin = skyshade.classFactory(qgis_iface)
    loaded.append(plugin)
    plugin.initGui()
    provider = registry().providerById("skyshade")
    assert provider is not None and provider.name() == "SkyShade"
    assert {a.name() for a in provider.algorithms()} == set(expected_algorithms())


def test_processing_path_never_touches_iface(loaded):
    plugin = skyshade.classFactory(Tripwire())
    loaded.append(plugin)
    plugin.initProcessing()
    provider = registry().providerById("skyshade")
    for alg in provider.algorithms():
        alg.createInstance().initAlgorithm()
        alg.shortHelpString()


def test_import_never_touches_iface(tmp_path):
    """In a fresh interpreter with qgis.utils.iface a tripwire: import every module, load."""
    modules = sorted(
        "skyshade." + os.path.splitext(os.path.relpath(p, ROOT))[0].replace(os.sep, ".")
        for sub in ("algorithms", "core") for p in (ROOT / sub).rglob("*.py"))
    script = textwrap.dedent(f"""
        import importlib, os, sys
        sys.path.insert(0, {str(ROOT / 'tests')!r})
        import qgis.utils
        class Tripwire:
            def __getattr__(self, name):
                raise AssertionError("iface." + name + " touched")
            def __bool__(self):
                raise AssertionError("iface tested")
        qgis.utils.iface = Tripwire()
        import _pkg
        import skyshade
        for name in ["skyshade.skyshade_plugin", "skyshade.skyshade_provider", *{modules!r}]:
            importlib.import_module(name.replace(".__init__", ""))
        from qgis.core import QgsApplication
        app = QgsApplication([], False)
        app.initQgis()
        plugin = skyshade.classFactory(qgis.utils.iface)
        plugin.initProcessing()
        assert QgsApplication.processingRegistry().providerById("skyshade") is not None
        plugin.unload()
        print("IMPORT-OK", flush=True)
        os._exit(0)
    """)
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    proc = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                          text=True, timeout=120, stdin=subprocess.DEVNULL, cwd=tmp_path)
    assert proc.returncode == 0 and "IMPORT-OK" in proc.stdout, proc.stdout + proc.stderr


def test_provider_icon_and_version(loaded):
    plugin = skyshade.classFactory(None)
    loaded.append(plugin)
    plugin.initProcessing()
    provider = registry().providerById("skyshade")
    assert not provider.icon().isNull()
    assert os.path.exists(provider.svgIconPath())
    assert provider.versionInfo() == metadata_version() == "0.1.0"
    assert metadata_version() in provider.longName()


def test_every_algorithm_is_well_formed(loaded):
    """A compliance check over every registered algorithm (names, help, parameters)."""
    plugin = skyshade.classFactory(None)
    loaded.append(plugin)
    plugin.initProcessing()
    provider = registry().providerById("skyshade")
    for alg in provider.algorithms():
        name = alg.name()
        assert re.fullmatch(r"[a-z][a-z0-9_]*", name), name
        assert alg.id() == f"skyshade:{name}"
        assert re.fullmatch(r"[a-z][a-z0-9_]*", alg.groupId()), alg.groupId()
        assert alg.group() and alg.displayName() and alg.shortDescription()
        assert alg.tags(), name
        assert not alg.icon().isNull(), name
        help_text = alg.shortHelpString()
        assert len(help_text) > 100, name
        assert not re.search(r"<(?!/?(b|i|p|br|ul|li|code)\b)[a-zA-Z/]", help_text), \
            f"{name}: shortHelpString is printed raw by qgis_process; keep HTML minimal"
        url = alg.helpUrl()
        assert url.startswith("file://") and os.path.exists(url[len("file://"):]), url
        instance = alg.createInstance()
        assert isinstance(instance, QgsProcessingAlgorithm) and type(instance) is type(alg)
        params = {p.name(): p for p in alg.parameterDefinitions()}
        outputs = {o.name() for o in alg.outputDefinitions()}
        if name in TOOLS:
            assert TOOLS[name] in outputs
            continue
        for required in ("INPUT", "BAND"):
            assert required in params, f"{name} lacks {required}"
        # rasters come out as OUTPUT; a report as OUTPUT_HTML (QGIS's naming for HTML reports)
        main_output = "OUTPUT_HTML" if name == "settingsreport" else "OUTPUT"
        assert main_output in params, f"{name} lacks {main_output}"
        assert params["BAND"].parentLayerParameterName() == "INPUT"
        for pname in params:
            assert re.fullmatch(r"[A-Z][A-Z0-9_]*", pname), f"{name}: parameter {pname}"
        assert main_output in outputs
