"""The parameters of the SkyShade algorithms in QGIS, from core/run/parameters.py's table.

Their names are the ones QGIS's own terrain algorithms use (INPUT, BAND, Z_FACTOR,
CREATION_OPTIONS, OUTPUT) and are defined here once; their definitions (kind, default and
range from the table, label and help through tr()); their values read by kind and checked
by each parameter's one rule.  A broken rule is a QgsProcessingException naming the
parameter, the problem and the fix (:func:`fail`).
"""
import math

from qgis.core import (
    QgsProcessingException,
    QgsProcessingParameterBand,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFolderDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)

from ..core.run import parameters as parameters_
from ..core.run.planning import InputProblem
from . import compat
from .i18n import tr

INPUT = "INPUT"
BAND = "BAND"
Z_FACTOR = "Z_FACTOR"
CREATION_OPTIONS = "CREATION_OPTIONS"
OUTPUT = "OUTPUT"
RADIUS = "RADIUS"
TILE_SIZE = "TILE_SIZE"
SHADOW_WEIGHT = "SHADOW_WEIGHT"
SHADOW_AZIMUTH = "SHADOW_AZIMUTH"
SHADOW_ALTITUDE = "SHADOW_ALTITUDE"
SKY = "SKY"


def definition(spec, metadata=None):
    """The QGIS definition of a :class:`core.run.parameters.Parameter`: its kind, name, default
    and range from the table, its label and help through tr(); ``metadata``: a widget."""
    label = tr(spec.label)
    kind = spec.kind
    if kind == parameters_.RASTER:
        p = QgsProcessingParameterRasterLayer(spec.name, label, optional=spec.optional)
    elif kind == parameters_.BAND:
        p = QgsProcessingParameterBand(spec.name, label, spec.default, parameters_.INPUT.name,
                                       optional=spec.optional)
    elif kind in (parameters_.NUMBER, parameters_.INTEGER):
        number = compat.NUMBER_DOUBLE if kind == parameters_.NUMBER else compat.NUMBER_INTEGER
        bounds = {k: v for k, v in (("minValue", spec.minimum), ("maxValue", spec.maximum))
                  if v is not None}
        p = QgsProcessingParameterNumber(spec.name, label, number, spec.default, **bounds)
    elif kind == parameters_.ENUM:
        p = QgsProcessingParameterEnum(spec.name, label, [tr(v) for v in spec.options],
                                       defaultValue=spec.default)
    elif kind == parameters_.BOOLEAN:
        p = QgsProcessingParameterBoolean(spec.name, label, defaultValue=spec.default)
    elif kind == parameters_.STRING:
        p = QgsProcessingParameterString(spec.name, label, defaultValue=spec.default,
                                         optional=spec.optional)
    elif kind == parameters_.FOLDER_OUT:
        p = QgsProcessingParameterFolderDestination(spec.name, label, optional=spec.optional,
                                                    createByDefault=spec.create)
    else:
        p = QgsProcessingParameterRasterDestination(spec.name, label, optional=spec.optional,
                                                    createByDefault=spec.create)
    if metadata is not None:
        p.setMetadata(metadata)
    p.setHelp(spec.help_text(tr))
    return compat.set_advanced(p) if spec.advanced else p


def add_parameters(alg, specs, metadata=None):
    """Add the definitions of ``specs`` (core.run.parameters' table), in order; ``metadata``:
    {name: widget metadata}.  CREATION_OPTIONS gets its widget here."""
    metadata = dict(metadata or {})
    metadata.setdefault(CREATION_OPTIONS, compat.creation_options_widget())
    for spec in specs:
        alg.addParameter(definition(spec, metadata.get(spec.name)))


def add_dem_parameters(alg):
    """INPUT, BAND and Z_FACTOR (skyshade:settingsreport's first parameters)."""
    add_parameters(alg, parameters_.DEM_PARAMETERS)


def fail(param, problem, fix):
    """A QgsProcessingException naming the parameter, the problem and the fix."""
    return QgsProcessingException(tr("{param}: {problem}. {fix}").format(
        param=param, problem=problem, fix=fix))


def require(ok, param, problem, fix):
    """A parameter rule: raise :func:`fail` (naming ``param``) unless ``ok``."""
    if not ok:
        raise fail(param, problem, fix)


def words(exc):
    """The QgsProcessingException of a core.run.parameters rule's InputProblem, worded through
    tr() from its templates (its English text where it has none)."""
    if exc.code != "rule":
        return QgsProcessingException(str(exc))
    v = exc.values
    return fail(exc.param, tr(v["problem"]).format(**v), tr(v["fix"]).format(**v))


def read(alg, parameters, context, algorithm, name, given=None):
    """Parameter ``name`` of ``algorithm`` read by its kind and checked by its one rule
    (core.run.parameters.check; the ranges are checked by checkParameterValues)."""
    spec = parameters_.parameter(algorithm, name)
    reader = {parameters_.NUMBER: alg.parameterAsDouble, parameters_.INTEGER: alg.parameterAsInt,
              parameters_.ENUM: alg.parameterAsEnum, parameters_.BOOLEAN: alg.parameterAsBoolean,
              parameters_.STRING: alg.parameterAsString}[spec.kind]
    try:
        return parameters_.check(algorithm, name, reader(parameters, name, context), given,
                                 ranges=False)
    except InputProblem as exc:
        raise words(exc) from None


def read_sky(alg, parameters, context):
    """The :class:`core.sky.sky_model.Sky` of SKY (empty: uniform): its one rule."""
    try:
        return parameters_.sky(alg.parameterAsString(parameters, SKY, context))
    except InputProblem as exc:
        raise words(exc) from None


def check_sky_cost(sky, n_sectors=None, samples=None):
    """Refuse, naming SKY and what it would cost, a sky whose sector tables (at
    ``n_sectors``) or multi-hillshade weights (over ``samples``) cost more than a run
    allows (core.run.parameters.sky_cost): before any heavy work."""
    try:
        parameters_.sky_cost(sky, n_sectors, samples)
    except InputProblem as exc:
        raise words(exc) from None


def read_point_shadow(alg, parameters, context, algorithm):
    """(azimuth, altitude) in radians and the weight; weight 0 means off.

    The one rule of SHADOW_WEIGHT, SHADOW_ALTITUDE and SHADOW_AZIMUTH (core.run.parameters)."""
    w = read(alg, parameters, context, algorithm, SHADOW_WEIGHT)
    alt = read(alg, parameters, context, algorithm, SHADOW_ALTITUDE, {SHADOW_WEIGHT: w})
    az = read(alg, parameters, context, algorithm, SHADOW_AZIMUTH)
    return math.radians(az % 360.0), math.radians(alt), w


def read_radius(alg, parameters, context, algorithm="horizon"):
    """RADIUS in metres (0 = automatic): its one rule."""
    return read(alg, parameters, context, algorithm, RADIUS)
