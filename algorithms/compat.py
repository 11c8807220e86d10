"""QGIS 3.22 .. 4.x differences in one place (scoped enums arrived in 3.36)."""
from qgis.core import Qgis, QgsProcessingParameterDefinition, QgsProcessingParameterNumber


def _pick(scoped, name, legacy):
    enum = getattr(Qgis, scoped, None)
    if enum is not None and hasattr(enum, name):
        return getattr(enum, name)
    return legacy


NUMBER_DOUBLE = _pick("ProcessingNumberParameterType", "Double",
                      getattr(QgsProcessingParameterNumber, "Double", None))
NUMBER_INTEGER = _pick("ProcessingNumberParameterType", "Integer",
                       getattr(QgsProcessingParameterNumber, "Integer", None))
FLAG_ADVANCED = _pick("ProcessingParameterFlag", "Advanced",
                      getattr(QgsProcessingParameterDefinition, "FlagAdvanced", None))
FLAG_OPTIONAL = _pick("ProcessingParameterFlag", "Optional",
                      getattr(QgsProcessingParameterDefinition, "FlagOptional", None))


def qgis_version_int():
    return Qgis.versionInt() if hasattr(Qgis, "versionInt") else Qgis.QGIS_VERSION_INT


def creation_options_widget():
    """Metadata for the raster creation-options widget (moved to C++ in 3.40)."""
    if qgis_version_int() >= 34000:
        return {"widget_wrapper": {"widget_type": "rasteroptions"}}
    return {"widget_wrapper": {
        "class": "processing.algs.gdal.ui.RasterOptionsWidget.RasterOptionsWidgetWrapper"}}


def set_advanced(param):
    param.setFlags(param.flags() | FLAG_ADVANCED)
    return param


def context_max_threads(context):
    """QGIS's 'maximum threads' processing setting where the version offers it (3.28+)."""
    getter = getattr(context, "maximumThreads", None)
    if getter is None:
        return 0
    try:
        return int(getter())
    except Exception:
        return 0
