"""The plugin's code uses nothing that QGIS 4 (Qt6) removed: Qt only through ``qgis.PyQt``,
scoped enums, ``exec()``, and no deprecated Processing API.

QGIS 4 builds on PyQt6, where enums are scoped only (``Qt.AlignmentFlag.AlignLeft``, not
``Qt.AlignLeft``; ``QgsProcessingParameterNumber.Double`` is gone in favour of
``Qgis.ProcessingNumberParameterType.Double``), ``exec_()`` no longer exists, and several Qt5
classes are gone. The unscoped QGIS names that 3.22 still needs are reached in one place,
algorithms/compat.py, by ``getattr`` with strings, which this scan (over code tokens, not
strings or comments) does not see.

Scanned: every Python file that ships in the plugin (build_zip.py's list) and scripts/.
"""
import io
import re
import sys
import tokenize

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import build_zip  # noqa: E402


def code_without_strings_and_comments(source):
    """The source with every string literal emptied and every comment removed, lines kept."""
    out = []
    tokens = tokenize.generate_tokens(io.StringIO(source).readline)
    last_line, last_col = 1, 0
    for tok in tokens:
        kind, text, (srow, scol), (erow, ecol), _ = tok
        if srow > last_line:
            out.append("\n" * (srow - last_line))
            last_col = 0
        out.append(" " * max(0, scol - last_col))
        if kind in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE):
            text = ""   # a line end is made by the next token's row (above)
        elif kind == tokenize.STRING or kind == getattr(tokenize, "FSTRING_MIDDLE", -1):
            text = '""' + "\n" * text.count("\n")
        out.append(text)
        last_line, last_col = erow, ecol
    return "".join(out)


# (rule, regex over code, what to do instead)
RULES = [
    ("PyQt5/PyQt6 imported directly", r"^\s*(from|import)\s+PyQt[56]\b",
     "import from qgis.PyQt (from qgis.PyQt.QtCore import ...)"),
    ("sip imported directly", r"^\s*(import\s+sip\b|from\s+sip\s+import)",
     "from qgis.PyQt import sip"),
    ("exec_()", r"\.exec_\s*\(", "exec() (Qt6 has no exec_)"),
    ("Qt5-only class", r"\b(QRegExp|QRegExpValidator|QDesktopWidget|QtWebKit\w*|QGLWidget|"
                       r"QStringListModel\.setStringList|QMatrix)\b",
     "QRegularExpression, QScreen, QtWebEngine, QOpenGLWidget, QTransform"),
    ("QApplication.desktop()", r"\bQ\w*Application\.desktop\s*\(", "QGuiApplication.screens()"),
    ("QFontMetrics.width()", r"\bfontMetrics\(\)\.width\s*\(", "horizontalAdvance()"),
    ("unscoped Qt enum", r"\bQt\.[A-Za-z]\w*\b(?!\s*[.(])",
     "the scoped form, e.g. Qt.AlignmentFlag.AlignLeft"),
    ("unscoped enum of a Qt or QGIS class",
     r"\bQ(?:gs)?[A-Z]\w*\.[A-Z][a-z]\w*\b(?!\s*[.(])",
     "the scoped form (Qgis.ProcessingNumberParameterType.Double, "
     "QgsContrastEnhancement.ContrastEnhancementAlgorithm.StretchToMinimumMaximum), or "
     "algorithms/compat.py for names that 3.22 lacks"),
    ("QVariant type enum", r"\bQVariant\.[A-Z]\w*", "QMetaType.Type (Qt6), via compat"),
    ("Processing plugin internals in the plugin", r"^\s*(from|import)\s+processing\.(algs|gui|"
                                                  r"tools|core|modeler|preconfigured)\b",
     "the C++ API in qgis.core / qgis.gui (processing.* internals change between versions)"),
    ("QGIS 2 API", r"\b(QgsMapLayerRegistry|QgsVectorJoinInfo|QgsGeometryAnalyzer)\b",
     "QgsProject"),
    ("iface at import time", r"^from\s+qgis\.utils\s+import\s+.*\biface\b",
     "the iface given to classFactory (qgis_process has none)"),
]
COMPILED = [(name, re.compile(rx, re.M), fix) for name, rx, fix in RULES]

# The plugin ships these; scripts/ run on developer machines (3.22 here, 3.44 / 4.x elsewhere).
# scripts/screenshots.py runs inside QGIS and may use the Processing plugin's GUI (that is what
# it photographs); tests/ use it too and are not scanned.  scripts/make_model.py and
# scripts/ab_faces.py boot a headless QGIS with the Processing plugin (as pytest-qgis does for
# the tests) to register GDAL's provider or to call processing.run.
# algorithms/compat.py is the one place for version differences: its QGIS < 3.38 branch
# names QgsField's types by QVariant's (unscoped) enum, as those versions require.
ALLOWED = {("scripts/screenshots.py", "Processing plugin internals in the plugin"),
           ("scripts/make_model.py", "Processing plugin internals in the plugin"),
           ("scripts/ab_faces.py", "Processing plugin internals in the plugin"),
           ("algorithms/compat.py", "QVariant type enum"),
           ("algorithms/compat.py", "unscoped enum of a Qt or QGIS class")}


def scanned_files():
    shipped = [f for f in build_zip.plugin_files(str(ROOT)) if f.endswith(".py")]
    scripts = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "scripts").glob("*.py"))
    return sorted(set(shipped) | set(scripts))


def violations(source, rel="<text>"):
    code = code_without_strings_and_comments(source)
    found = []
    for name, rx, fix in COMPILED:
        if (rel, name) in ALLOWED:
            continue
        for m in rx.finditer(code):
            line = code.count("\n", 0, m.start()) + 1
            text = source.splitlines()[line - 1].strip()
            found.append(f"{rel}:{line}: {name}: {text}  ->  {fix}")
    return found


def test_the_scan_covers_the_plugin():
    files = scanned_files()
    for must in ("skyshade_provider.py", "algorithms/base.py", "algorithms/styling.py",
                 "core/horizon/horizons.py", "scripts/screenshots.py"):
        assert must in files, must


def test_no_qt5_only_or_removed_api():
    problems = []
    for rel in scanned_files():
        problems += violations((ROOT / rel).read_text(encoding="utf-8"), rel)
    assert not problems, "Qt5-only / removed API (QGIS 4 runs on Qt6):\n" + "\n".join(problems)


@pytest.mark.parametrize("bad", [
    "from PyQt5.QtCore import QTimer",
    "import PyQt5",
    "import sip",
    "dialog.exec_()",
    "x = Qt.AlignLeft",
    "w.setCheckState(Qt.Checked)",
    "t = QgsProcessingParameterNumber.Double",
    "f = QgsProcessingParameterDefinition.FlagAdvanced",
    "QgsProcessing.TypeRaster",
    "QgsContrastEnhancement.StretchToMinimumMaximum",
    "QVariant.Int",
    "QDialogButtonBox.Ok",
    "r = QRegExp('x')",
    "from processing.algs.gdal.GdalUtils import GdalUtils",
    "from qgis.utils import iface",
    "QgsMapLayerRegistry.instance()",
])
def test_the_scan_catches(bad):
    assert violations(bad + "\n"), bad


@pytest.mark.parametrize("good", [
    "from qgis.PyQt.QtCore import Qt, QTimer",
    "from qgis.PyQt import sip",
    "loop.exec()",
    "x = Qt.AlignmentFlag.AlignLeft",
    "Qt.TransformationMode.SmoothTransformation",
    "t = Qgis.ProcessingNumberParameterType.Double",
    "QgsContrastEnhancement.ContrastEnhancementAlgorithm.StretchToMinimumMaximum",
    "QgsProcessingContext.LayerDetails('a', project, 'OUTPUT')",
    "QUrl.fromLocalFile(path).toString()",
    "getattr(QgsProcessingParameterNumber, 'Double', None)",
    "# Qt.AlignLeft in a comment",
    "s = 'QgsProcessingParameterNumber.Double in a string'",
    "v = Qgis.QGIS_VERSION_INT",
    "QgsProcessing.TEMPORARY_OUTPUT",
])
def test_the_scan_allows(good):
    assert not violations(good + "\n"), good
