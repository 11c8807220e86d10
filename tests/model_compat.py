"""QGIS 3.22 .. 4.x differences of the Processing models that only the tests need: the model
designer's validation and how a model names its outputs (algorithms/compat.py has the
plugin's own).  Import it inside a test that holds QGIS (the ``skyshade_provider`` fixture)."""
import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.algorithms.compat import FLAG_OPTIONAL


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
