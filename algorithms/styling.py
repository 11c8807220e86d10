"""Outputs load as a grayscale stretch that suits V, with nodata transparent."""
import os

from qgis.core import (
    QgsContrastEnhancement,
    QgsProcessingLayerPostProcessorInterface,
    QgsRasterLayer,
    QgsSingleBandGrayRenderer,
)

_keep = []  # sip lifetime: QGIS holds post-processors by raw pointer


def gray_renderer(layer, band=1, lo=None, hi=None):
    provider = layer.dataProvider()
    renderer = QgsSingleBandGrayRenderer(provider, band)
    ce = QgsContrastEnhancement(provider.dataType(band))
    ce.setContrastEnhancementAlgorithm(QgsContrastEnhancement.StretchToMinimumMaximum
                                       if hasattr(QgsContrastEnhancement, "StretchToMinimumMaximum")
                                       else QgsContrastEnhancement.ContrastEnhancementAlgorithm.StretchToMinimumMaximum)
    if lo is None or hi is None:
        lo, hi = provider.cumulativeCut(band, 0.02, 0.98)
    if not hi > lo:
        hi = lo + 1e-6
    ce.setMinimumValue(lo)
    ce.setMaximumValue(hi)
    renderer.setContrastEnhancement(ce)
    return renderer


class GrayPostProcessor(QgsProcessingLayerPostProcessorInterface):
    def __init__(self, name):
        super().__init__()
        self.name = name

    def postProcessLayer(self, layer, context, feedback):  # noqa: N802
        if not isinstance(layer, QgsRasterLayer) or not layer.isValid():
            return
        layer.setRenderer(gray_renderer(layer))
        layer.setName(self.name)
        layer.triggerRepaint()


def style_output(context, dest_id, name):
    """Attach the grayscale post-processor when QGIS will load the output."""
    if not dest_id or not context.willLoadLayerOnCompletion(dest_id):
        return
    pp = GrayPostProcessor(name)
    _keep.append(pp)
    context.layerToLoadOnCompletionDetails(dest_id).setPostProcessor(pp)


def write_qml_sidecar(path, name="V"):
    """A .qml beside the raster so that it opens styled later (cheap: one stats pass)."""
    layer = QgsRasterLayer(path, name, "gdal")
    if not layer.isValid():
        return None
    layer.setRenderer(gray_renderer(layer))
    qml = os.path.splitext(path)[0] + ".qml"
    layer.saveNamedStyle(qml)
    return qml
