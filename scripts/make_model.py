"""Build help/relief_composite.model3, the example Processing model shipped with the help.

    /usr/bin/python3 scripts/make_model.py [--out help/relief_composite.model3]

The model (group "SkyShade examples", name "Relief composite"):

    DEM ──> skyshade:horizon (SECTORS) ─────────────────────┐
     └───> skyshade:pointshade (SUN_AZIMUTH, SUN_ALTITUDE) ─┴─> gdal:rastercalculator
                                                      (1 - W) * A + W * B  ->  Relief composite

a diffuse sky shade blended with a hillshade with cast shadows, W = SUN_WEIGHT (default 0.2).
This composite is not the paper's recipe: Kennelly and Stewart's Figures 7(b) and 8(b) combine the
diffuse rendering with a point source's *shadows* only ("weights of four and one": shadowed cells
20 % darker, lit cells unchanged, no sunlit shading), which the diffuse algorithms' SHADOW_WEIGHT
= 0.2 does in one step; here the sun's hillshade itself is blended in as well. The blend is
GDAL's raster calculator, which runs headless under qgis_process on 3.22 and later (QGIS's own
raster calculator names layers by their layer names, which a model cannot know); its formula is
an expression over the model's SUN_WEIGHT. Output: the composite (float32, nodata -9999).

The model is written by the QGIS API (rather than by hand) so that the file is what the model
designer itself would save; open it in the designer to see or change it. Every parameter of
the SkyShade children is set (the algorithm's default where the model has no input for it):
the designer marks a child whose mandatory parameter has no value as invalid, defaults or not.
The model's inputs are named so that they sort with DEM first, since QGIS 3.22's run dialog
lists a model's inputs by name. Write it with QGIS 3.22 (`make model` on Debian 12): the file
then has no "internal_version", which every later QGIS reads as the old naming, so the output
is ``blend:COMPOSITE`` on every version (a model written by 3.40 names it after its
description).
"""
import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODEL_PATH = os.path.join(ROOT, "help", "relief_composite.model3")
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")
from skyshade.core.horizon.horizons import DEFAULT_SECTORS  # noqa: E402

# Model parameter names (also the qgis_process arguments: --DEM=... --SECTORS=...)
DEM, SECTORS, SUN_AZIMUTH, SUN_ALTITUDE, SUN_WEIGHT = (
    "DEM", "SECTORS", "SUN_AZIMUTH", "SUN_ALTITUDE", "SUN_WEIGHT")
# The model's output; QGIS names its destination parameter "<child id>:<output name>". (One
# output only: on 3.22 a model output is a mandatory argument of qgis_process whatever its
# "mandatory" flag says, so intermediate outputs stay intermediate.)
COMPOSITE = "COMPOSITE"
COMPOSITE_PARAM = f"blend:{COMPOSITE}"
NODATA = -9999.0
DEFAULT_WEIGHT = 0.2


def build_model():
    """The model as a QgsProcessingModelAlgorithm (needs a running QgsApplication)."""
    from qgis.core import (
        QgsProcessingModelAlgorithm,
        QgsProcessingModelChildAlgorithm,
        QgsProcessingModelChildParameterSource as Source,
        QgsProcessingModelOutput,
        QgsProcessingModelParameter,
        QgsProcessingParameterNumber,
        QgsProcessingParameterRasterLayer,
    )
    from qgis.PyQt.QtCore import QPointF

    from qgis.core import Qgis
    kinds = getattr(Qgis, "ProcessingNumberParameterType", None)  # QGIS 3.36+
    if kinds is None:
        kinds = type("Kinds", (), {k: getattr(QgsProcessingParameterNumber, k)
                                   for k in ("Double", "Integer")})
    number, integer = kinds.Double, kinds.Integer

    model = QgsProcessingModelAlgorithm(
        "Relief composite", "SkyShade examples", "skyshade_relief_composite")
    model.setHelpContent({
        "ALG_DESC": ("A relief composite: the diffuse sky shade of the DEM (skyshade:horizon) "
                     "blended with a hillshade with cast shadows (skyshade:pointshade), "
                     "(1 - w) * diffuse + w * sun, by GDAL's raster calculator, w = 0.2 by "
                     "default. Not the paper's Figure 7(b), which darkens the diffuse shade "
                     "by a point source's shadows only (weights four and one, sunlit "
                     "shading left out): for that set SHADOW_WEIGHT = 0.2 in "
                     "skyshade:horizon or skyshade:multihillshade."),
        "ALG_CREATOR": "SkyShade",
        "DEM": "Elevation raster (heights in metres, band 1).",
        "SECTORS": f"Azimuth sectors of the diffuse sky shade, 4..1024 (default {DEFAULT_SECTORS}).",
        "SUN_AZIMUTH": "Direction of the sun, degrees clockwise from north (default 315).",
        "SUN_ALTITUDE": "Height of the sun above the horizon, degrees (default 45).",
        "SUN_WEIGHT": "Share of the hillshade in the blend, 0..1 (default 0.2).",
    })

    def add_input(definition, x, y):
        model.addModelParameter(definition, QgsProcessingModelParameter(definition.name()))
        model.parameterComponent(definition.name()).setPosition(QPointF(x, y))

    add_input(QgsProcessingParameterRasterLayer(DEM, "Elevation layer"), 120, 60)
    add_input(QgsProcessingParameterNumber(SECTORS, "Azimuth sectors", integer, DEFAULT_SECTORS,
                                           minValue=4, maxValue=1024), 120, 140)
    add_input(QgsProcessingParameterNumber(SUN_AZIMUTH, "Sun azimuth (degrees from north)", number,
                                           315.0, minValue=0.0, maxValue=360.0), 420, 60)
    add_input(QgsProcessingParameterNumber(SUN_ALTITUDE, "Sun altitude (degrees)", number, 45.0,
                                           minValue=0.0, maxValue=90.0), 420, 140)
    add_input(QgsProcessingParameterNumber(SUN_WEIGHT, "Sun weight in the blend (0..1)",
                                           number, DEFAULT_WEIGHT, minValue=0.0, maxValue=1.0),
              700, 60)

    def child(alg_id, child_id, description, sources, x, y, outputs=()):
        c = QgsProcessingModelChildAlgorithm(alg_id)
        c.setChildId(child_id)
        c.setDescription(description)
        for name, source in sources.items():
            c.addParameterSources(name, [source])
        if alg_id.startswith("skyshade:"):
            set_every_parameter(c, alg_id, sources)
        model_outputs = {}
        for child_output, (output_name, output_description) in outputs:
            out = QgsProcessingModelOutput(output_name, output_description)
            out.setChildId(child_id)
            out.setChildOutputName(child_output)
            out.setPosition(QPointF(x + 200, y + 60))
            model_outputs[output_name] = out
        c.setModelOutputs(model_outputs)
        c.setPosition(QPointF(x, y))
        model.addChildAlgorithm(c)
        return c

    child("skyshade:horizon", "diffuse", "Diffuse sky shade", {
        "INPUT": Source.fromModelParameter(DEM),
        "BAND": Source.fromStaticValue(1),
        "SECTORS": Source.fromModelParameter(SECTORS),
    }, 200, 260)
    child("skyshade:pointshade", "sun", "Hillshade with cast shadows", {
        "INPUT": Source.fromModelParameter(DEM),
        "BAND": Source.fromStaticValue(1),
        "AZIMUTH": Source.fromModelParameter(SUN_AZIMUTH),
        "ALTITUDE": Source.fromModelParameter(SUN_ALTITUDE),
    }, 520, 260)
    child("gdal:rastercalculator", "blend", "Blend (1 - w) A + w B", {
        "INPUT_A": Source.fromChildOutput("diffuse", "OUTPUT"),
        "BAND_A": Source.fromStaticValue(1),
        "INPUT_B": Source.fromChildOutput("sun", "OUTPUT"),
        "BAND_B": Source.fromStaticValue(1),
        # coalesce: QGIS 3.22 leaves an omitted model parameter out of the expression context
        # (qgis_process, processing.run) instead of using its default
        "FORMULA": Source.fromExpression(
            f"'(1 - ' || to_string(coalesce(@{SUN_WEIGHT}, {DEFAULT_WEIGHT})) || ') * A + ' "
            f"|| to_string(coalesce(@{SUN_WEIGHT}, {DEFAULT_WEIGHT})) || ' * B'"),
        "NO_DATA": Source.fromStaticValue(NODATA),
        "RTYPE": Source.fromStaticValue(5),  # Float32
    }, 360, 420, [("OUTPUT", (COMPOSITE, "Relief composite"))])
    model.updateDestinationParameters()
    return model


def set_every_parameter(child, alg_id, sources):
    """Give each parameter of ``alg_id`` that the model leaves unset its default, as a static
    value (the designer's "Parameter ... is mandatory" otherwise); destinations stay outputs."""
    from qgis.core import (
        QgsApplication,
        QgsProcessingDestinationParameter,
        QgsProcessingModelChildParameterSource as Source,
    )

    alg = QgsApplication.processingRegistry().algorithmById(alg_id)
    if alg is None:
        raise RuntimeError(f"{alg_id} is not registered: the SkyShade provider must be loaded")
    for p in alg.parameterDefinitions():
        if isinstance(p, QgsProcessingDestinationParameter) or p.name() in sources:
            continue
        if p.defaultValue() is not None:
            child.addParameterSources(p.name(), [Source.fromStaticValue(p.defaultValue())])


def register_providers():
    """GDAL's (Processing plugin) and SkyShade's providers, so that the model's destination
    parameters can be derived from its children's outputs."""
    sys.path.append("/usr/share/qgis/python/plugins")  # Debian's Processing plugin
    from processing.core.Processing import Processing

    Processing.initialize()
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import _pkg  # noqa: F401  (the checkout as the package "skyshade")
    import skyshade

    plugin = skyshade.classFactory(None)
    plugin.initProcessing()
    return plugin


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=MODEL_PATH)
    args = parser.parse_args(argv)
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    plugin = register_providers()  # noqa: F841  (keeps the provider alive)
    model = build_model()
    if not model.toFile(args.out):
        sys.exit(f"could not write {args.out}")
    print(f"wrote {args.out}: parameters "
          + ", ".join(p.name() for p in model.parameterDefinitions()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
