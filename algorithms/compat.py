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


def _source_and_field_types():
    from qgis.core import QgsProcessing, QgsWkbTypes
    from qgis.PyQt.QtCore import QMetaType, QVariant

    point = _pick("ProcessingSourceType", "VectorPoint",
                  getattr(QgsProcessing, "TypeVectorPoint", None))
    table = _pick("ProcessingSourceType", "Vector", getattr(QgsProcessing, "TypeVector", None))
    no_geometry = _pick("WkbType", "NoGeometry", getattr(QgsWkbTypes, "NoGeometry", None))
    # QgsField takes QMetaType.Type from 3.38 on (QVariant's types are deprecated there)
    if qgis_version_int() >= 33800 and hasattr(QMetaType, "Type"):
        kinds = {"int": QMetaType.Type.Int, "double": QMetaType.Type.Double,
                 "long": QMetaType.Type.LongLong}
    else:
        kinds = {"int": QVariant.Int, "double": QVariant.Double, "long": QVariant.LongLong}
    return point, table, no_geometry, kinds


#: point layers (a source's type), a table without geometry (a sink's), its WKB type, and
#: QgsField's type of "int", "double", "long"
SOURCE_POINT, SINK_TABLE, NO_GEOMETRY, FIELD_TYPES = _source_and_field_types()


def field(name, kind):
    """A QgsField of ``kind`` ("int", "double", "long") on every supported QGIS."""
    from qgis.core import QgsField

    return QgsField(name, FIELD_TYPES[kind])


def fast_insert():
    """QgsFeatureSink's FastInsert flag: scoped (Flag.FastInsert) where PyQt has it (Qt6,
    QGIS 4), the plain name on QGIS 3 (which accepts both from 3.22 on)."""
    from qgis.core import QgsFeatureSink
    flag = getattr(QgsFeatureSink, "Flag", None)
    return getattr(flag, "FastInsert", None) or getattr(QgsFeatureSink, "FastInsert")

