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


def validate_model(model):
    """(ok, issues) as the model designer sees a model: QgsProcessingModelAlgorithm.validate
    (3.14+), else each child's mandatory parameters checked for a source."""
    if hasattr(model, "validate"):
        ok, issues = model.validate()
        return bool(ok), list(issues)
    issues = []
    for child_id in model.childAlgorithms():
        ok, child_issues = validate_child(model, child_id)
        issues += child_issues
    return not issues, issues


def validate_child(model, child_id):
    """(ok, issues) of one child, as the designer draws it (red when not ok)."""
    if hasattr(model, "validateChildAlgorithm"):
        ok, issues = model.validateChildAlgorithm(child_id)
        return bool(ok), list(issues)
    child = model.childAlgorithm(child_id)
    alg = child.algorithm()
    if alg is None:
        return False, [f"Algorithm {child.algorithmId()} is not available"]
    issues = [f"Parameter {p.name()} is mandatory" for p in alg.parameterDefinitions()
              if not (p.flags() & FLAG_OPTIONAL) and not p.isDestination()
              and not child.parameterSources().get(p.name())]
    return not issues, issues


#: keys that QGIS 3.26 and later add when writing a model (the 3.22 writer has none of them)
MODEL_WRITER_KEYS = ("internal_version", "outputGroup", "outputOrder", "parameterOrder",
                     "designerParameterValues")


def model_output_parameter(model, child_id, output_name):
    """The name of the model's destination parameter for ``child_id``'s ``output_name``:
    "child:output" on 3.22 (and for a model file without "internal_version"), named after the
    model output's description by models QGIS 3.40+ builds."""
    for d in model.destinationParameterDefinitions():
        meta = d.metadata() or {}
        if (meta.get("_modelChildId"), meta.get("_modelChildOutputName")) == \
                (child_id, output_name):
            return d.name()
    return f"{child_id}:{output_name}"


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

