"""The toolbox dialog of every SkyShade algorithm, built offscreen as the toolbox builds it
(``processing.gui.AlgorithmDialog``), its widgets, ranges, defaults and advanced group, its help
panel and help page; the batch dialog too; and how outputs load (grayscale, named, nodata
transparent).
"""
import html.parser
import pathlib
import re

import pytest
from qgis.core import QgsApplication, QgsProcessingContext

from conftest import DELFT, ROOT
from test_plugin import expected_algorithms

# the shading algorithms (raster in, shaded raster out); every registered algorithm gets the
# generic dialog test below
SHADERS = [n for n in ("horizon", "multihillshade", "pointshade") if n in expected_algorithms()]
GROUP, GROUP_ID = "Terrain shading", "terrainshading"
SETUP_GROUP = ("Setup", "setup")  # skyshade:installnumba, which takes no DEM


@pytest.fixture(scope="module")
def gui(qgis_iface, skyshade_provider):
    """pytest-qgis's iface lacks browserModel(), which QGIS 3.22's ParametersPanel calls."""
    from qgis.gui import QgsBrowserGuiModel

    from qgis.core import QgsLayerTreeModel, QgsProject
    from qgis.gui import QgsLayerTreeView

    model = QgsBrowserGuiModel()
    original = qgis_iface.browserModel, qgis_iface.layerTreeView
    qgis_iface.browserModel = lambda: model
    # and a real layer tree view: QGIS 3.44's result loading hands it to C++
    view = QgsLayerTreeView()
    tree = QgsLayerTreeModel(QgsProject.instance().layerTreeRoot())
    view.setModel(tree)
    qgis_iface.layerTreeView = lambda: view
    yield qgis_iface
    qgis_iface.browserModel, qgis_iface.layerTreeView = original


@pytest.fixture(scope="module")
def dem_layer(gui):
    from qgis.core import QgsProject, QgsRasterLayer

    layer = QgsRasterLayer(str(DELFT), "delft", "gdal")
    assert layer.isValid()
    QgsProject.instance().addMapLayer(layer)
    yield layer
    QgsProject.instance().removeMapLayer(layer.id())


def make_dialog(alg_id):
    from processing.gui.AlgorithmDialog import AlgorithmDialog

    alg = QgsApplication.processingRegistry().createAlgorithmById(alg_id)
    assert alg is not None, alg_id
    return alg, AlgorithmDialog(alg)


def all_ids(provider):
    return sorted(a.id() for a in provider.algorithms())


def is_advanced(param):
    from skyshade.algorithms import compat

    return bool(param.flags() & compat.FLAG_ADVANCED)


def is_optional(param):
    from skyshade.algorithms import compat

    return bool(param.flags() & compat.FLAG_OPTIONAL)


def in_advanced_group(widget):
    """Inside the dialog's collapsible "Advanced Parameters" group (object name grpAdvanced)."""
    w = widget
    while w is not None:
        if w.objectName() == "grpAdvanced":
            return True
        w = w.parentWidget()
    return False


def wrapped(wrapper):
    getter = getattr(wrapper, "wrappedWidget", None)
    w = getter() if getter else None
    return w if w is not None else getattr(wrapper, "widget", None)


# --------------------------------------------------------------------------------------------
def test_every_algorithm_has_a_dialog_with_a_widget_per_parameter(gui, skyshade_provider):
    """Every registered algorithm, whoever added it."""
    for alg_id in all_ids(skyshade_provider):
        alg, dialog = make_dialog(alg_id)
        try:
            wrappers = dialog.mainWidget().wrappers
            names = [p.name() for p in alg.parameterDefinitions()]
            missing = [n for n in names if n not in wrappers]
            assert not missing, f"{alg_id}: no widget for {missing}"
            expected = SETUP_GROUP if alg_id == "skyshade:installnumba" else (GROUP, GROUP_ID)
            assert (alg.group(), alg.groupId()) == expected, alg_id
            assert alg.shortHelpString().strip(), alg_id
            assert alg.helpUrl().startswith("file:"), alg_id
        finally:
            dialog.deleteLater()


@pytest.mark.parametrize("name", SHADERS)
def test_dialog_widgets_show_ranges_defaults_and_advanced(gui, name):
    from qgis.gui import QgsDoubleSpinBox, QgsSpinBox
    from qgis.PyQt.QtWidgets import QCheckBox, QComboBox

    alg, dialog = make_dialog(f"skyshade:{name}")
    try:
        wrappers = dialog.mainWidget().wrappers
        for p in alg.parameterDefinitions():
            w = wrapped(wrappers[p.name()])
            assert "&" not in p.description(), \
                f"{p.name()}: '&' in a label becomes a keyboard mnemonic"
            assert p.help().strip(), f"{name}.{p.name()}: no help text (units, range, default)"
            if p.name() == "SAMPLES":  # a choice of the valid counts; the value is the count
                from skyshade.core.sky.sky_weights import valid_counts

                assert isinstance(w, QComboBox), type(w)
                assert [w.itemData(i) for i in range(w.count())] == valid_counts()
                assert w.currentData() == p.defaultValue()
            elif p.type() == "number":
                assert isinstance(w, (QgsSpinBox, QgsDoubleSpinBox)), (p.name(), type(w))
                assert w.value() == pytest.approx(p.defaultValue()), p.name()
                if p.minimum() > -1e300:
                    assert w.minimum() == pytest.approx(p.minimum()), p.name()
                if p.maximum() < 1e300:
                    assert w.maximum() == pytest.approx(p.maximum()), p.name()
            elif p.type() == "enum":
                assert isinstance(w, QComboBox)
                assert w.count() == len(p.options())
                assert w.currentIndex() == p.defaultValue()
            elif p.type() == "boolean":
                assert isinstance(w, QCheckBox)
                assert w.isChecked() == bool(p.defaultValue())
            if w is not None and p.type() not in ("rasterDestination",):
                assert in_advanced_group(w) == is_advanced(p), \
                    f"{p.name()}: advanced flag {is_advanced(p)} but the widget is " \
                    f"{'in' if in_advanced_group(w) else 'outside'} the advanced group"
        # the tuning knobs are advanced, the main choices are not
        advanced = {p.name() for p in alg.parameterDefinitions() if is_advanced(p)}
        assert {"TILE_SIZE", "CREATION_OPTIONS", "RADIUS"} <= advanced
        assert not advanced & {"INPUT", "BAND", "Z_FACTOR", "OUTPUT"}
    finally:
        dialog.deleteLater()


@pytest.mark.parametrize("name", SHADERS)
def test_dialog_help_panel(gui, name):
    from qgis.PyQt.QtWidgets import QTextBrowser

    alg, dialog = make_dialog(f"skyshade:{name}")
    try:
        panel = dialog.findChild(QTextBrowser, "textShortHelp")
        assert panel is not None
        text = panel.toPlainText()
        assert alg.displayName() in text
        assert "Kennelly" in text and "Stewart" in text  # the paper
        assert "When to use which" in text
        assert "Figure" in text  # the paper's figures and the illustrated page
        assert f"help/{name}.html" in text
        # QGIS splits shortHelpString into paragraphs at newlines; keep them few and plain
        help_text = alg.shortHelpString()
        assert not re.search(r"</?[a-zA-Z][^>]*>", help_text), "HTML in shortHelpString"
        assert len(help_text.splitlines()) <= 10
    finally:
        dialog.deleteLater()


@pytest.mark.parametrize("name", SHADERS)
def test_dialog_parameters_are_a_valid_run(gui, dem_layer, name):
    """What the dialog sends, with only the input chosen, passes the algorithm's checks."""
    from qgis.core import QgsProject

    alg, dialog = make_dialog(f"skyshade:{name}")
    try:
        dialog.setParameters({"INPUT": dem_layer.id()})
        params = dialog.createProcessingParameters()
        unset = {p.name() for p in alg.parameterDefinitions()} - set(params)
        assert all(is_optional(alg.parameterDefinition(n)) for n in unset), unset
        context = QgsProcessingContext()
        context.setProject(QgsProject.instance())
        ok, message = alg.checkParameterValues(params, context)
        assert ok, message
    finally:
        dialog.deleteLater()


def test_batch_dialog_builds(gui):
    from processing.gui.BatchAlgorithmDialog import BatchAlgorithmDialog

    for name in SHADERS:
        alg = QgsApplication.processingRegistry().createAlgorithmById(f"skyshade:{name}")
        dialog = BatchAlgorithmDialog(alg)
        dialog.deleteLater()


# --------------------------------------------------------------------------------------------
class _Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.links, self.codes, self.comments = [], [], set(), []
        self._in_code = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a.get("src"))
        if tag == "a" and a.get("href"):
            self.links.append(a["href"])
        self._in_code = tag == "code"

    def handle_endtag(self, tag):
        self._in_code = False

    def handle_data(self, data):
        if self._in_code:
            self.codes.add(data.strip())

    def handle_comment(self, data):
        self.comments.append(data.strip())


@pytest.mark.parametrize("name", SHADERS)
def test_help_url_is_a_page_with_every_parameter_and_its_images(skyshade_provider, name):
    from qgis.PyQt.QtCore import QUrl

    alg = QgsApplication.processingRegistry().algorithmById(f"skyshade:{name}")
    url = QUrl(alg.helpUrl())
    assert url.isLocalFile()
    page = pathlib.Path(url.toLocalFile())
    assert page == ROOT / "help" / f"{name}.html"
    parser = _Page()
    parser.feed(page.read_text(encoding="utf-8"))
    missing = [p.name() for p in alg.parameterDefinitions() if p.name() not in parser.codes]
    assert not missing, f"{page.name} does not document {missing}"
    assert "tradeoff" in parser.comments, "keep the <!-- tradeoff --> marker for the charts"
    assert parser.images, "no figure"
    for src in parser.images + [h for h in parser.links if not re.match(r"\w+:", h)]:
        target = (page.parent / src.split("#")[0]).resolve()
        assert target.exists(), f"{page.name}: {src} does not exist"
    assert f"images/dialog_{name}.png" in parser.images
    text = page.read_text(encoding="utf-8")
    assert "Kennelly" in text and "When to use which" in text
    assert f"qgis_process run skyshade:{name}" in text


def test_index_links_every_page():
    text = (ROOT / "help" / "index.html").read_text(encoding="utf-8")
    for name in SHADERS:
        assert f'href="{name}.html"' in text
    assert "relief_composite.model3" in text


# --------------------------------------------------------------------------------------------
# Styled output
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def loaded_outputs(gui, tmp_path_factory):
    """Each shading algorithm run with load-on-completion, as the dialog runs it."""
    import processing
    from qgis.core import QgsProject

    out = tmp_path_factory.mktemp("styled")
    dem = ROOT / "data" / "luxembourg_30arcsec_wgs84_nodata.tif"  # nodata outside the border
    layers = {}
    for name in SHADERS:
        extra = {"SAMPLES": 25} if name == "multihillshade" else {}
        before = set(QgsProject.instance().mapLayers())
        processing.runAndLoadResults(f"skyshade:{name}", {
            "INPUT": str(dem), "BAND": 1, "OUTPUT": str(out / f"{name}.tif"), **extra})
        added = [QgsProject.instance().mapLayer(i)
                 for i in set(QgsProject.instance().mapLayers()) - before]
        layers[name] = added
    yield layers
    for added in layers.values():
        for layer in added:
            QgsProject.instance().removeMapLayer(layer.id())


@pytest.mark.parametrize("name", SHADERS)
def test_output_loads_gray_named_after_the_algorithm(loaded_outputs, name):
    from qgis.core import QgsContrastEnhancement, QgsSingleBandGrayRenderer

    (layer,) = loaded_outputs[name]
    alg = QgsApplication.processingRegistry().algorithmById(f"skyshade:{name}")
    assert layer.name() == alg.displayName()
    renderer = layer.renderer()
    assert isinstance(renderer, QgsSingleBandGrayRenderer)
    ce = renderer.contrastEnhancement()
    assert ce.contrastEnhancementAlgorithm() == \
        QgsContrastEnhancement.ContrastEnhancementAlgorithm.StretchToMinimumMaximum
    # V's range, cut (25 sources overshoot 1 by a little on some slopes)
    assert 0.0 <= ce.minimumValue() < ce.maximumValue() <= 1.01
    sidecar = pathlib.Path(layer.source()).with_suffix(".qml")
    assert sidecar.exists() and "singlebandgray" in sidecar.read_text()


@pytest.mark.parametrize("name", SHADERS)
def test_output_nodata_is_transparent(loaded_outputs, name):
    import numpy as np
    from osgeo import gdal

    (layer,) = loaded_outputs[name]
    provider = layer.dataProvider()
    assert provider.sourceHasNoDataValue(1) and provider.useSourceNoDataValue(1)
    block = layer.renderer().block(1, layer.extent(), layer.width(), layer.height())
    image = block.image()
    ds = gdal.Open(layer.source())  # keep the dataset alive while its band is used
    band = ds.GetRasterBand(1)
    a = band.ReadAsArray()
    nodata = band.GetNoDataValue()
    holes = np.argwhere(a == nodata)
    cells = np.argwhere(a != nodata)
    assert len(holes) and len(cells)
    for r, c in holes[:: max(1, len(holes) // 50)]:
        assert image.pixelColor(int(c), int(r)).alpha() == 0, (r, c)
    for r, c in cells[:: max(1, len(cells) // 50)]:
        assert image.pixelColor(int(c), int(r)).alpha() == 255, (r, c)


def test_a_model_output_keeps_its_own_name(skyshade_provider, tmp_path):
    """The algorithm's name replaces only QGIS's default layer name, never a chosen one."""
    from qgis.core import QgsProject

    from skyshade.algorithms import styling

    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    path = str(tmp_path / "x.tif")
    details = QgsProcessingContext.LayerDetails("Relief composite", QgsProject.instance(),
                                                "OUTPUT")
    context.addLayerToLoadOnCompletion(path, details)
    styling.style_output(context, path, "Diffuse sky shade (horizon)", "Diffuse sky shade")
    assert context.layerToLoadOnCompletionDetails(path).name == "Relief composite"
    assert context.layerToLoadOnCompletionDetails(path).postProcessor() is not None
    details = QgsProcessingContext.LayerDetails("Diffuse sky shade", QgsProject.instance(),
                                                "OUTPUT")
    context.addLayerToLoadOnCompletion(path, details)
    styling.style_output(context, path, "Diffuse sky shade (horizon)", "Diffuse sky shade")
    assert context.layerToLoadOnCompletionDetails(path).name == "Diffuse sky shade (horizon)"


@pytest.mark.parametrize("name", SHADERS)
def test_model_designer_dialog_takes_every_parameter(gui, name):
    """The dialog the model designer opens when the algorithm is added to a model: a widget
    for every parameter, model inputs offered for the elevation layer, and a child algorithm
    that carries a value for every parameter."""
    from processing.modeler.ModelerParametersDialog import ModelerParametersDialog
    from qgis.core import (
        QgsProcessingModelAlgorithm,
        QgsProcessingModelChildParameterSource,
        QgsProcessingModelParameter,
        QgsProcessingParameterRasterLayer,
    )

    model = QgsProcessingModelAlgorithm("m", "g")
    model.addModelParameter(QgsProcessingParameterRasterLayer("DEM", "DEM"),
                            QgsProcessingModelParameter("DEM"))
    alg = QgsApplication.processingRegistry().createAlgorithmById(f"skyshade:{name}")
    dialog = ModelerParametersDialog(alg, model)
    try:
        wrappers = dialog.widget.widget.wrappers
        missing = [p.name() for p in alg.parameterDefinitions() if p.name() not in wrappers]
        assert not missing, f"no model-designer widget for {missing}"
        wrappers["INPUT"].setWidgetValue(
            QgsProcessingModelChildParameterSource.fromModelParameter("DEM"))
        child = dialog.createAlgorithm()
        assert child is not None
        sources = child.parameterSources()
        inputs = [p.name() for p in alg.parameterDefinitions() if not p.isDestination()]
        assert set(inputs) <= set(sources), set(inputs) - set(sources)
        assert sources["INPUT"][0].parameterName() == "DEM"
    finally:
        dialog.deleteLater()
