"""Outputs load as a grayscale stretch fixed per kind of output, named after the algorithm,
nodata transparent.

Two mechanisms, as QGIS offers them:

* a :class:`QgsProcessingLayerPostProcessorInterface` attached to the output when QGIS will load
  it on completion (toolbox dialog, batch, model outputs); it sets the renderer, and the layer's
  name is set through the load details, so that a model output's own name and the user's "use
  file name as layer name" setting still win;
* a ``.qml`` sidecar beside a GeoTIFF, which QGIS reads whenever the raster is opened later
  (drag and drop, another project, qgis_process followed by the desktop).

The stretch is fixed, the same in every run, so that the tiles of a mosaic and two runs over one
area print alike (a per-output percentile cut would map Luxembourg's V of 0.995 to black):

* V (horizon and multi-hillshade) and the sky-view factors (SKY_VIEW, SKY_VIEW_COSINE): black
  at 0.5, white at 1. V = 1 on an
  open plain and (1 + cos slope) / 2 on an open plane, so 0.5 is a vertical wall under open sky;
  only the floors of deep canyons fall below it (method §1, §2);
* the hillshade with cast shadows: black at 0 (in shadow or facing away), white at 1 (lit
  head-on);
* a 3-band V (a coloured SKY: red, green, blue): a multiband colour renderer with V's fixed
  0.5 to 1 stretch on each band, so that a coloured run and a grey one print alike;
* horizon angles: white at 0 degrees (a level horizon), black at 45 degrees, so that a high
  horizon reads dark as it does in V; negative angles (ridges) are white;
* positive and negative openness: black at 60 degrees, white at 95 (RVT's default byte scale
  for both); 90 is an open plane of any slope, so ridges (positive) or valley floors
  (negative) are white and enclosed cells dark.

No statistics are computed, so no histogram ``.aux.xml`` is written beside the output. Cells that
are nodata stay transparent (QGIS's raster renderers draw nothing where the provider's nodata
applies; the renderer keeps using the source nodata), bilinear resampling when zoomed out so that
shaded relief does not shimmer.

A sidecar is never written where it would restyle someone else's raster or replace a user's
style: QGIS finds a raster's style as ``<name without extension>.qml``, so ``mydem.tiff`` written
beside ``mydem.tif`` would share ``mydem.qml`` with the input; there, and wherever a ``.qml`` that
SkyShade did not write exists, the sidecar is skipped (the layer is still styled on load).
"""
import os
import uuid

from qgis.core import (
    QgsBilinearRasterResampler,
    QgsContrastEnhancement,
    QgsMultiBandColorRenderer,
    QgsProcessingLayerPostProcessorInterface,
    QgsRasterLayer,
    QgsSingleBandGrayRenderer,
)

from ..core.gdal_errors import raising

# Scoped enum access works on 3.22 (PyQt5) as well as on Qt6 builds, where it is the only
# form; looked up defensively so that a moved enum can never stop the plugin from loading.
STRETCH = getattr(getattr(QgsContrastEnhancement, "ContrastEnhancementAlgorithm", None),
                  "StretchToMinimumMaximum", None)
_GRADIENT = getattr(QgsSingleBandGrayRenderer, "Gradient", QgsSingleBandGrayRenderer)
BLACK_TO_WHITE = getattr(_GRADIENT, "BlackToWhite", None)
WHITE_TO_BLACK = getattr(_GRADIENT, "WhiteToBlack", None)

#: (value drawn at the first colour, value at the second, gradient) per kind of output
V_STRETCH = (0.5, 1.0, "black-to-white")
SHADE_STRETCH = (0.0, 1.0, "black-to-white")
HORIZON_STRETCH = (0.0, 45.0, "white-to-black")
OPENNESS_STRETCH = (60.0, 95.0, "black-to-white")
#: output parameter name -> stretch; OUTPUT of skyshade:pointshade is the hillshade
STRETCHES = {"OUTPUT": V_STRETCH, "SKY_VIEW": V_STRETCH, "HORIZONS": HORIZON_STRETCH,
             "POSITIVE_OPENNESS": OPENNESS_STRETCH, "NEGATIVE_OPENNESS": OPENNESS_STRETCH,
             "SKY_VIEW_COSINE": V_STRETCH}
ALGORITHM_STRETCHES = {("pointshade", "OUTPUT"): SHADE_STRETCH}

#: the custom property that marks a .qml as SkyShade's (so that it may be replaced)
MARK = "skyshade/style"
#: files beside a raster that belong to it rather than being another raster of the same name
_OWN_SIDECARS = {".qml", ".tfw", ".tifw", ".wld", ".prj", ".ovr", ".msk", ".aux", ".xml"}

_keep = []  # sip lifetime: QGIS holds post-processors by raw pointer


def stretch_for(alg_name, param_name):
    return ALGORITHM_STRETCHES.get((alg_name, param_name), STRETCHES.get(param_name, V_STRETCH))


def gray_renderer(layer, band=1, stretch=V_STRETCH):
    """A QgsSingleBandGrayRenderer with the fixed ``stretch`` (lo, hi, gradient)."""
    lo, hi, gradient = stretch
    provider = layer.dataProvider()
    provider.setUseSourceNoDataValue(band, True)
    renderer = QgsSingleBandGrayRenderer(provider, band)
    wanted = WHITE_TO_BLACK if gradient == "white-to-black" else BLACK_TO_WHITE
    if wanted is not None:
        renderer.setGradient(wanted)
    ce = QgsContrastEnhancement(provider.dataType(band))
    if STRETCH is not None:
        ce.setContrastEnhancementAlgorithm(STRETCH)
    ce.setMinimumValue(lo)
    ce.setMaximumValue(hi)
    renderer.setContrastEnhancement(ce)
    return renderer


def colour_renderer(layer, stretch=V_STRETCH):
    """A QgsMultiBandColorRenderer of bands 1, 2, 3 (red, green, blue), each with ``stretch``."""
    lo, hi, _ = stretch
    provider = layer.dataProvider()
    renderer = QgsMultiBandColorRenderer(provider, 1, 2, 3)
    setters = (renderer.setRedContrastEnhancement, renderer.setGreenContrastEnhancement,
               renderer.setBlueContrastEnhancement)
    for band, setter in enumerate(setters, 1):
        provider.setUseSourceNoDataValue(band, True)
        ce = QgsContrastEnhancement(provider.dataType(band))
        if STRETCH is not None:
            ce.setContrastEnhancementAlgorithm(STRETCH)
        ce.setMinimumValue(lo)
        ce.setMaximumValue(hi)
        setter(ce)
    return renderer


def apply_style(layer, band=1, stretch=V_STRETCH):
    """Style a loaded raster layer as SkyShade outputs are styled (3 bands of V: in colour)."""
    if layer.bandCount() == 3 and stretch != HORIZON_STRETCH:
        layer.setRenderer(colour_renderer(layer, stretch))
    else:
        layer.setRenderer(gray_renderer(layer, band, stretch))
    resample = layer.resampleFilter()
    if resample is not None:
        resample.setZoomedOutResampler(QgsBilinearRasterResampler())
        resample.setMaxOversampling(2.0)
    layer.setCustomProperty(MARK, "fixed stretch %g..%g %s" % stretch)


class GrayPostProcessor(QgsProcessingLayerPostProcessorInterface):
    def __init__(self, band=1, stretch=V_STRETCH):
        super().__init__()
        self.band = band
        self.stretch = stretch

    def postProcessLayer(self, layer, context, feedback):  # noqa: N802
        if not isinstance(layer, QgsRasterLayer) or not layer.isValid():
            return
        apply_style(layer, self.band, self.stretch)
        layer.triggerRepaint()


def style_output(context, dest_id, name, default_name=None, band=1, stretch=V_STRETCH):
    """When QGIS will load the output: name it ``name`` and attach the grayscale post-processor.

    The name replaces only QGIS's default (the output parameter's description,
    ``default_name``), never a name a model gave its output.
    """
    if not dest_id or not context.willLoadLayerOnCompletion(dest_id):
        return None
    details = context.layerToLoadOnCompletionDetails(dest_id)
    if name and (not details.name or details.name == default_name or default_name is None):
        details.name = name
    pp = GrayPostProcessor(band, stretch)
    _keep.append(pp)
    details.setPostProcessor(pp)
    return pp


def sidecar_path(path):
    """Where QGIS looks for the default style of ``path``: the name without its extension."""
    return os.path.splitext(path)[0] + ".qml"


def sidecar_conflict(path):
    """None, or why a sidecar .qml beside ``path`` must not be written."""
    qml = sidecar_path(path)
    folder, base = os.path.split(os.path.splitext(path)[0])
    try:
        names = os.listdir(folder or ".")
    except OSError:
        return "the folder cannot be listed"
    for other in names:
        stem, ext = os.path.splitext(other)
        if stem == base and other != os.path.basename(path) and ext.lower() not in _OWN_SIDECARS:
            return f"{other} beside it would share {os.path.basename(qml)}"
    if os.path.exists(qml):
        try:
            with open(qml, encoding="utf-8", errors="replace") as f:
                if MARK not in f.read():
                    return f"{os.path.basename(qml)} is not SkyShade's (a style of yours)"
        except OSError:
            return f"{os.path.basename(qml)} cannot be read"
    return None


def write_qml_sidecar(path, name="V", stretch=V_STRETCH):
    """A .qml beside the raster so that it opens styled later, or None where it must not be.

    The style is made on a one-cell raster in memory: opening the output itself would make
    QGIS compute its statistics (and GDAL store them in an .aux.xml), which a fixed stretch
    does not need.
    """
    if sidecar_conflict(path):
        return None
    try:
        with raising() as gdal:
            ds = gdal.Open(path)
            data_type = ds.GetRasterBand(1).DataType
            bands = 3 if ds.RasterCount == 3 else 1
            ds = None
    except RuntimeError:
        return None
    layer = QgsRasterLayer(_template(data_type, bands), name, "gdal")
    if not layer.isValid():
        return None
    apply_style(layer, 1, stretch)
    qml = sidecar_path(path)
    message, ok = layer.saveNamedStyle(qml)
    return qml if ok else None


_TEMPLATES = {}


def _template(data_type, bands=1):
    """A georeferenced one-cell GeoTIFF in GDAL's memory file system per data type and band
    count, made once and kept: QGIS may hold a raster's dataset open after its layer is gone,
    so it is never removed under it."""
    path = _TEMPLATES.get((data_type, bands))
    if path is None:
        path = f"/vsimem/skyshade_style_{uuid.uuid4().hex}_{data_type}_{bands}.tif"
        with raising() as gdal:
            mem = gdal.GetDriverByName("GTiff").Create(path, 1, 1, bands, data_type)
            mem.SetGeoTransform((0.0, 1.0, 0.0, 1.0, 0.0, -1.0))
            for b in range(1, bands + 1):
                mem.GetRasterBand(b).SetNoDataValue(-9999.0)
                mem.GetRasterBand(b).Fill(1.0)  # a valid cell, so that QGIS's own look finds one
            mem = None
        _TEMPLATES[(data_type, bands)] = path
    return path


def finish_output(alg, context, path, param_name, name):
    """Sidecar .qml plus styling on load for one raster output of ``alg`` (None: not created)."""
    if not path:
        return
    stretch = stretch_for(alg.name(), param_name)
    write_qml_sidecar(path, name, stretch=stretch)
    definition = alg.parameterDefinition(param_name)
    style_output(context, path, name, definition.description() if definition else None,
                 stretch=stretch)
