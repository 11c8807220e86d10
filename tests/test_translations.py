"""Translations: the user-facing strings go through tr() and come out in the user's language.

* With a translator installed, an algorithm's name, a parameter's label and a
  QgsProcessingException message come out translated (a QTranslator that prefixes every
  SkyShade string; and a real .qm compiled by lrelease from a generated .ts, loaded the way
  the plugin loads i18n/skyshade_<locale>.qm).
* Without one, every English string is the source text, byte for byte (test_plugin and the
  message tests check the texts themselves).
* A static scan (AST, over algorithms/ and the provider): no display name, group, description,
  label, help text, output description, exception message or log line is a bare string
  literal, and no tr() is given an f-string (a translator would never see a stable string).
"""
import ast
import importlib.util
import os
import shutil
import subprocess

import pytest
from qgis.core import QgsProcessingContext, QgsProcessingException
from qgis.PyQt.QtCore import QCoreApplication, QTranslator

from conftest import ROOT
from skyshade import skyshade_plugin
from skyshade.algorithms import qgis_parameters
from skyshade.algorithms.horizon import HorizonAlgorithm
from skyshade.algorithms.i18n import CONTEXT, tr

PREFIX = "[xx] "


def load_script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class PrefixTranslator(QTranslator):
    """Translates every string of the plugin's context to PREFIX + the source."""

    def translate(self, context, source, disambiguation=None, n=-1):
        if context == CONTEXT and source:
            return PREFIX + source
        return ""

    def isEmpty(self):  # noqa: N802
        return False


@pytest.fixture
def installed():
    """Install a translator for one test, removed afterwards even when it fails."""
    held = []

    def install(translator):
        assert QCoreApplication.installTranslator(translator)
        held.append(translator)
        return translator

    yield install
    for t in held:
        QCoreApplication.removeTranslator(t)


def horizon():
    alg = HorizonAlgorithm()
    alg.initAlgorithm({})
    return alg


def test_without_a_translator_the_english_text_is_unchanged():
    assert tr("Elevation layer") == "Elevation layer"
    alg = horizon()
    assert alg.displayName() == "Diffuse sky shade (horizon)"
    assert alg.parameterDefinition("INPUT").description() == "Elevation layer"


def test_names_labels_and_messages_come_out_translated(installed):
    installed(PrefixTranslator())
    assert tr("Elevation layer") == PREFIX + "Elevation layer"
    alg = horizon()  # descriptions are translated when the algorithm defines them
    assert alg.displayName() == PREFIX + "Diffuse sky shade (horizon)"
    assert alg.group() == PREFIX + "Terrain shading"
    assert alg.groupId() == "terrainshading" and alg.name() == "horizon"  # ids never
    assert alg.parameterDefinition("INPUT").description() == PREFIX + "Elevation layer"
    assert alg.parameterDefinition("SECTORS").help().startswith(PREFIX + "Number of azimuth")
    assert alg.parameterDefinition("SECTOR_VALUE").options()[0] == PREFIX + "Centre ray (unbiased)"
    assert alg.parameterDefinition("BAND").name() == "BAND"
    tags = alg.tags()  # the English ones kept for the search, the translated ones added
    assert "sky view factor" in tags and PREFIX + "sky view factor" in tags
    with pytest.raises(QgsProcessingException) as err:
        qgis_parameters.read_radius(alg, {"RADIUS": -5.0}, QgsProcessingContext())
    # the template of fail() and each of its pieces, formatted after translation
    assert str(err.value) == (PREFIX + "RADIUS: " + PREFIX + "-5.0 m is negative. " + PREFIX
                              + "Give 0 for the automatic radius or a distance in metres.")


def test_a_compiled_catalogue_is_loaded_for_the_users_locale(tmp_path):
    """The plugin's loader with a real .qm: a .ts written by the extractor, one string
    translated, compiled by lrelease."""
    mod = load_script("update_translations")
    if not (shutil.which("lrelease") or shutil.which("lrelease-qt5") or shutil.which("lrelease6")):
        pytest.skip("no lrelease on this machine")
    ts = tmp_path / "skyshade_de.ts"
    mod.write_ts(str(ts), mod.collect(), "de")
    text = ts.read_text(encoding="utf-8")
    src = "<source>Diffuse sky shade (horizon)</source>"
    assert src in text
    start = text.index(src) + len(src)
    end = text.index("</message>", start)
    text = (text[:start] + "\n      <translation>Diffuse Himmelsschattierung (Horizont)"
            "</translation>\n    " + text[end:])
    ts.write_text(text, encoding="utf-8")
    qm = mod.release(str(ts))
    assert qm and (tmp_path / "skyshade_de.qm").exists()
    assert skyshade_plugin.load_translator("fr", str(tmp_path)) is None  # no French catalogue
    translator = skyshade_plugin.load_translator("de_AT", str(tmp_path))  # falls back to "de"
    assert translator is not None  # and installed
    try:
        assert HorizonAlgorithm().displayName() == "Diffuse Himmelsschattierung (Horizont)"
        assert HorizonAlgorithm().group() == "Terrain shading"  # unfinished: the source text
    finally:
        QCoreApplication.removeTranslator(translator)
    assert HorizonAlgorithm().displayName() == "Diffuse sky shade (horizon)"


def test_the_extractor_sees_every_marked_string():
    mod = load_script("update_translations")
    messages = mod.collect()
    for text in ("Elevation layer", "{param}: {problem}. {fix}", "Terrain shading",
                 "Centre ray (unbiased)", "{radius} m is negative",
                 "Warp it to a north-up grid first (Raster > Projections > Warp)."):
        assert text in messages, text
    assert not [t for t in messages if "{" in t and "}" not in t], "a broken template"


# ---- the static scan -----------------------------------------------------------------------

#: methods whose returned text the user reads
TEXT_METHODS = {"displayName", "group", "shortDescription", "shortHelpString"}
#: calls whose first argument the user reads
TEXT_CALLS = {"setHelp", "QgsProcessingException", "pushInfo", "pushWarning", "reportError"}


def _name(call):
    f = call.func
    return f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""


def _bare(node):
    """Whether ``node`` is, or holds outside any call, a string literal or f-string."""
    if isinstance(node, ast.Constant):
        return isinstance(node.value, str) and node.value.strip() != ""
    if isinstance(node, ast.JoinedStr):
        return True
    if isinstance(node, ast.BinOp):
        return _bare(node.left) or _bare(node.right)
    if isinstance(node, ast.IfExp):
        return _bare(node.body) or _bare(node.orelse)
    if isinstance(node, ast.Tuple):
        return any(_bare(e) for e in node.elts)
    return False


def untranslated(source, rel="<text>"):
    """'file:line: what' for every user-facing text that does not go through tr()."""
    found = []
    tree = ast.parse(source)

    def check(node, what):
        if node is not None and _bare(node):
            found.append(f"{rel}:{node.lineno}: {what}: {ast.get_source_segment(source, node)}")

    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef) and node.name == "tags":
            for r in ast.walk(node):
                if isinstance(r, ast.Return) and isinstance(r.value, ast.List):
                    for e in r.value.elts:
                        check(e, "tag")
        if isinstance(node, ast.FunctionDef) and node.name in TEXT_METHODS:
            for r in ast.walk(node):
                if isinstance(r, ast.Return):
                    check(r.value, node.name + "()")
        if not isinstance(node, ast.Call):
            continue
        n = _name(node)
        if n.startswith(("QgsProcessingParameter", "QgsProcessingOutput")) or n == "RasterOutput":
            if len(node.args) > 1:
                check(node.args[1], n + " description")
            for k in node.keywords:
                if k.arg == "description":
                    check(k.value, n + " description")
            if n == "QgsProcessingParameterEnum":
                opts = node.args[2] if len(node.args) > 2 else next(
                    (k.value for k in node.keywords if k.arg == "options"), None)
                if isinstance(opts, ast.List):
                    for e in opts.elts:
                        check(e, "enum option")
        elif n in TEXT_CALLS and node.args:
            check(node.args[0], n)
        elif n == "fail":
            for a in node.args[1:3]:
                check(a, "fail() problem / fix")
        elif n == "require":
            for a in node.args[2:4]:
                check(a, "require() problem / fix")
        elif n in ("tr", "tr_noop") and node.args and isinstance(node.args[0], ast.JoinedStr):
            found.append(f"{rel}:{node.lineno}: tr() of an f-string (translate the template, "
                         f"then .format())")
    return found


def scanned():
    files = sorted((ROOT / "algorithms").glob("*.py"))
    return files + [ROOT / "skyshade_provider.py", ROOT / "skyshade_plugin.py"]


def test_every_user_facing_string_goes_through_tr():
    problems = []
    for path in scanned():
        rel = str(path.relative_to(ROOT))
        problems += untranslated(path.read_text(encoding="utf-8"), rel)
    assert not problems, "not marked for translation:\n" + "\n".join(problems)


@pytest.mark.parametrize("bad", [
    "class A:\n    def displayName(self):\n        return 'Diffuse sky shade'\n",
    "p = QgsProcessingParameterNumber(SECTORS, 'Azimuth sectors', NUMBER_INTEGER)\n",
    "p = QgsProcessingParameterBoolean(SHADOWS, description='Cast shadows')\n",
    "p.setHelp('Number of azimuth sectors')\n",
    "p.setHelp(tr('a') + ' b')\n",
    "raise QgsProcessingException(f'{x} is wrong')\n",
    "feedback.pushInfo(f'{n} tiles')\n",
    "raise fail(RADIUS, f'{r} m is negative', tr('Give 0.'))\n",
    "require(ok, ALBEDO, tr('{a} outside').format(a=a), 'Give 0..1.')\n",
    "x = tr(f'{n} sectors')\n",
    "class A:\n    def tags(self):\n        return ['hillshade', 'relief']\n",
    "QgsProcessingParameterEnum(SECTOR_VALUE, tr('Horizon'), ['Centre ray'])\n",
    "self.addOutput(QgsProcessingOutputNumber(RECOMMENDED, 'Recommended setting'))\n",
])
def test_the_scan_catches(bad):
    assert untranslated(bad), bad


@pytest.mark.parametrize("good", [
    "class A:\n    def displayName(self):\n        return self.tr('Diffuse sky shade')\n",
    "class A:\n    def name(self):\n        return 'horizon'\n",
    "p = QgsProcessingParameterNumber(SECTORS, tr('Azimuth sectors'), NUMBER_INTEGER)\n",
    "p.setHelp(tr('Number of azimuth sectors, up to {n}').format(n=MAX))\n",
    "raise QgsProcessingException(str(exc))\n",
    "raise fail(RADIUS, tr('{r} m is negative').format(r=r), tr('Give 0.'))\n",
    "QgsProcessingParameterEnum(SECTOR_VALUE, tr('Horizon'), [tr(v) for v in VALUES])\n",
    "x = tr(_WARP)\n",
])
def test_the_scan_allows(good):
    assert not untranslated(good), good


def test_the_plugin_loads_no_catalogue_it_does_not_have(tmp_path):
    assert skyshade_plugin.load_translator("xx", str(tmp_path)) is None
    assert skyshade_plugin.load_translator("", str(tmp_path)) is None


def test_lrelease_compiles_the_shipped_template(tmp_path):
    """i18n/skyshade.ts (what `make translations` writes) is a catalogue lrelease accepts."""
    exe = shutil.which("lrelease")
    if exe is None:
        pytest.skip("no lrelease on this machine")
    assert (ROOT / "i18n" / "skyshade.ts").exists()
    out = subprocess.run([exe, str(ROOT / "i18n" / "skyshade.ts"), "-qm",
                          str(tmp_path / "t.qm")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


@pytest.mark.slow
def test_qgis_process_shows_the_users_language(tmp_path):
    """End to end as qgis_process runs the plugin (classFactory(None), then initProcessing):
    with 'locale/userLocale' = zz in the profile and i18n/skyshade_zz.qm in the plugin, the
    algorithm's name and a parameter label come out translated (a copy of the plugin, so the
    checkout's i18n/ is never written)."""
    if shutil.which("lrelease") is None:
        pytest.skip("no lrelease on this machine")
    from conftest import interpreter_site_packages, qgisenv, run_qgis_process

    copy = tmp_path / "skyshade"
    keep = ["__init__.py", "metadata.txt", "icon.png", "icon.svg", "skyshade_plugin.py",
            "skyshade_provider.py", "algorithms", "core", "i18n"]
    copy.mkdir()
    for name in keep:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, copy / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, copy / name)
    mod = load_script("update_translations")
    ts = tmp_path / "skyshade_zz.ts"
    mod.write_ts(str(ts), mod.collect(), "zz")
    text = ts.read_text(encoding="utf-8")
    for source, translation in (("Diffuse sky shade (horizon)", "ZZ Himmelsschatten"),
                                ("Elevation layer", "ZZ Hoehenmodell")):
        tag = f"<source>{source}</source>"
        start = text.index(tag) + len(tag)
        end = text.index("</message>", start)
        text = text[:start] + f"<translation>{translation}</translation>" + text[end:]
    ts.write_text(text, encoding="utf-8")
    subprocess.run(["lrelease", "-silent", str(ts), "-qm", str(copy / "i18n" / "skyshade_zz.qm")],
                   check=True)
    env = qgisenv.qgis_process_env(
        qgisenv.link_plugin(str(tmp_path / "plugins"), str(copy)), str(tmp_path / "config"),
        interpreter_site_packages(), os.environ.get("NUMBA_CACHE_DIR"))
    qgisenv.enable_plugin(env)
    ini = next((tmp_path / "config").rglob("QGIS3.ini"))
    with open(ini, "a", encoding="utf-8") as f:
        f.write("\n[locale]\nuserLocale=zz\noverrideFlag=true\n")
    out = run_qgis_process(["help", "skyshade:horizon"], env)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "ZZ Himmelsschatten (skyshade:horizon)" in out.stdout
    assert "INPUT: ZZ Hoehenmodell" in out.stdout
    assert "Z factor (vertical exaggeration)" in out.stdout  # untranslated: the English
