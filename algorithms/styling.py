"""Outputs load as a grayscale stretch that suits V, named after the algorithm, nodata transparent.

Two mechanisms, as QGIS offers them:

* a :class:`QgsProcessingLayerPostProcessorInterface` attached to the output when QGIS will load
  it on completion (toolbox dialog, batch, model outputs); it sets the renderer, and the layer's
  name is set through the load details, so that a model output's own name and the user's "use
  file name as layer name" setting still win;
* a ``.qml`` sidecar beside a GeoTIFF, which QGIS reads whenever the raster is opened later
  (drag and drop, another project, qgis_process followed by the desktop).

The stretch: black to white between the 2 % and 98 % cumulative cut of the band (V is 1 on open
ground and drops in hollows, so a min-max stretch would spend most greys on a few cells), cells
that are nodata stay transparent (QGIS's raster renderers draw nothing where the provider's
nodata applies; the renderer keeps using the source nodata), bilinear resampling when zoomed out
so that shaded relief does not shimmer.
"""
import os

from qgis.core import (
    QgsBilinearRasterResampler,
    QgsContrastEnhancement,
    QgsProcessingLayerPostProcessorInterface,
    QgsRasterLayer,
    QgsSingleBandGrayRenderer,
)

# Scoped enum access works on 3.22 (PyQt5) as well as on Qt6 builds, where it is the only
# form; looked up defensively so that a moved enum can never stop the plugin from loading.
STRETCH = getattr(getattr(QgsContrastEnhancement, "ContrastEnhancementAlgorithm", None),
                  "StretchToMinimumMaximum", None)
CUT = (0.02, 0.98)

_keep = []  # sip lifetime: QGIS holds post-processors by raw pointer


def gray_renderer(layer, band=1, lo=None, hi=None):
    """A black-to-white QgsSingleBandGrayRenderer stretched over the band's 2-98 % cut."""
    provider = layer.dataProvider()
    provider.setUseSourceNoDataValue(band, True)
    renderer = QgsSingleBandGrayRenderer(provider, band)  # black to white by default
    ce = QgsContrastEnhancement(provider.dataType(band))
    if STRETCH is not None:
        ce.setContrastEnhancementAlgorithm(STRETCH)
    if lo is None or hi is None:
        lo, hi = provider.cumulativeCut(band, *CUT)
    if not hi > lo:  # a constant raster (an open plain): any stretch, no division by 0
        hi = lo + 1e-6
    ce.setMinimumValue(lo)
    ce.setMaximumValue(hi)
    renderer.setContrastEnhancement(ce)
    return renderer


def apply_style(layer, band=1):
    """Style a loaded raster layer as SkyShade outputs are styled."""
    layer.setRenderer(gray_renderer(layer, band))
    resample = layer.resampleFilter()
    if resample is not None:
        resample.setZoomedOutResampler(QgsBilinearRasterResampler())
        resample.setMaxOversampling(2.0)


class GrayPostProcessor(QgsProcessingLayerPostProcessorInterface):
    def __init__(self, band=1):
        super().__init__()
        self.band = band

    def postProcessLayer(self, layer, context, feedback):  # noqa: N802
        if not isinstance(layer, QgsRasterLayer) or not layer.isValid():
            return
        apply_style(layer, self.band)
        layer.triggerRepaint()


def style_output(context, dest_id, name, default_name=None, band=1):
    """When QGIS will load the output: name it ``name`` and attach the grayscale post-processor.

    The name replaces only QGIS's default (the output parameter's description,
    ``default_name``), never a name a model gave its output.
    """
    if not dest_id or not context.willLoadLayerOnCompletion(dest_id):
        return None
    details = context.layerToLoadOnCompletionDetails(dest_id)
    if name and (not details.name or details.name == default_name or default_name is None):
        details.name = name
    pp = GrayPostProcessor(band)
    _keep.append(pp)
    details.setPostProcessor(pp)
    return pp


def write_qml_sidecar(path, name="V", band=1):
    """A .qml beside the raster so that it opens styled later (cheap: one statistics pass)."""
    layer = QgsRasterLayer(path, name, "gdal")
    if not layer.isValid():
        return None
    apply_style(layer, band)
    qml = os.path.splitext(path)[0] + ".qml"
    message, ok = layer.saveNamedStyle(qml)
    return qml if ok else None


def finish_output(alg, context, path, param_name, name):
    """Sidecar .qml plus styling on load for one raster output of ``alg`` (None: not created)."""
    if not path:
        return
    write_qml_sidecar(path, name)
    definition = alg.parameterDefinition(param_name)
    style_output(context, path, name, definition.description() if definition else None)
