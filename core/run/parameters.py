"""The one table of the algorithms' parameters, for every face (QGIS, the command line, the
Python API, Dask): each parameter's QGIS name, kind, default, range or choices, unit, help,
whether it is advanced, its command-line option and API keyword, and its rule.

No ``qgis`` import.  The QGIS glue (algorithms/qgis_parameters.py ``add_parameters``) makes
the Processing definitions from it and adds only ``tr()``, widgets and layer handling; cli.py
makes its options and ``--help`` from it; core/run/api.py takes its keyword defaults from it,
and the types of its keywords from the kinds (:func:`arguments`); :func:`check` is the one
rule of a value, used by QGIS's ``read_settings`` and by core/run/jobs.py alike.  A problem is an :class:`~core.run.planning.InputProblem` whose ``code`` is
``"rule"`` and whose ``values`` hold the English templates (``problem``, ``fix``) and what
fills them, so that the QGIS glue words it through ``tr()``; the texts are marked with
:func:`tr_noop` for the translation extractor (scripts/update_translations.py).

A parameter added here appears on every face: QGIS through ``add_parameters``, the command
line through ``cli.parser`` (its option's name from :attr:`Parameter.cli`), the API through
``DEFAULTS`` and the keyword of the same name.
"""
import math
from dataclasses import dataclass, replace
from typing import Optional, Tuple

import numpy as np

from ..horizon import grass_horizons
from ..geometry import DEFAULT_TOLERANCE
from ..horizon.horizons import DEFAULT_SECTORS
from .planning import DEFAULT_TILE, MAX_Z_FACTOR, InputProblem, is_number, short
from ..hillshade.shadows import PAPER_SHADOW_WEIGHT
from ..sky.sky_weights import DEFAULT_SAMPLES, MAX_M, TABLE1_COUNTS

MAX_SECTORS = 1024
MAX_SAMPLES = (MAX_M - 1) ** 2
COUNTS_TEXT = ", ".join(str(c) for c in TABLE1_COUNTS)
#: values filling the help templates ({MAX_SECTORS} ...)
HELP_VALUES = dict(COUNTS_TEXT=COUNTS_TEXT, MAX_SAMPLES=MAX_SAMPLES,
                   DEFAULT_SAMPLES=DEFAULT_SAMPLES, MAX_SECTORS=MAX_SECTORS,
                   DEFAULT_SECTORS=DEFAULT_SECTORS)


def tr_noop(text):
    """Mark ``text`` for the translation extractor; the QGIS glue translates it where used."""
    return text


#: kinds of parameter: the QGIS definition each becomes
RASTER, BAND, NUMBER, INTEGER, ENUM, BOOLEAN, STRING, RASTER_OUT, FOLDER_OUT = (
    "raster", "band", "number", "integer", "enum", "boolean", "string", "raster_out",
    "folder_out")


@dataclass(frozen=True)
class Parameter:
    """One parameter (or raster output) of an algorithm.

    ``label``: QGIS's description; ``help``: its help, one or more sentences (templates
    filled from :data:`HELP_VALUES`, each translated on its own in QGIS); ``minimum``,
    ``maximum``: the range (None: unbounded); ``options``: an enum's choices; ``cli``: the
    command-line option (``"input"`` / ``"output"``: the positional arguments; None: not on
    the command line); ``api``: the API keyword; ``optional`` / ``create``: QGIS's optional
    flag and a destination's createByDefault."""
    name: str
    kind: str
    label: str
    help: Tuple[str, ...]
    default: object = None
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    options: Tuple[str, ...] = ()
    unit: str = ""
    advanced: bool = False
    optional: bool = False
    create: bool = False
    cli: Optional[str] = None
    api: Optional[str] = None
    metavar: Optional[str] = None

    def help_text(self, translate=lambda s: s):
        """The help, its sentences translated by ``translate`` and filled in."""
        return " ".join(translate(h).format(**HELP_VALUES) for h in self.help)

    @property
    def is_output(self):
        return self.kind in (RASTER_OUT, FOLDER_OUT)


def _p(name, kind, label, *help, **kw):
    return Parameter(name, kind, label, tuple(help), **kw)


# -- the shared parameters ---------------------------------------------------------------------

INPUT = _p("INPUT", RASTER, tr_noop("Elevation layer"), tr_noop(
    "A DEM (DTM or lidar DSM), heights in metres, on a north-up grid. Projected "
    "rasters use their cell size in metres; geographic (degree) rasters get a "
    "metric cell size per row."), cli="input", api="dem")
# Optional, so that an omitted BAND means its default everywhere: QGIS 3.22 refuses a
# mandatory parameter left out of qgis_process or processing.run even when it has one.
BAND_ = _p("BAND", BAND, tr_noop("Band number"), tr_noop("The band holding the heights, "
           "default 1."), default=1, optional=True, cli="--band", api="band")
Z_FACTOR = _p("Z_FACTOR", NUMBER, tr_noop("Z factor (vertical exaggeration)"), tr_noop(
    "Multiplies heights before anything else; > 0, default 1 (heights as they are). "
    "The paper used 5 for a mountain range."), default=1.0, minimum=0.0, cli="--z-factor",
    api="z_factor")
TILE_SIZE = _p("TILE_SIZE", INTEGER, tr_noop("Tile size (cells; 0 = whole raster)"), tr_noop(
    "Rows and columns of a tile, default 1024; each tile is read with a halo as wide "
    "as the search radius, so tiles reproduce an untiled run. Smaller tiles use less "
    "memory (sizes below 4 halos, 16 cells, or a 64th of the raster are raised and "
    "evened out, said in the log); 0 processes the raster in one piece."), default=DEFAULT_TILE,
    minimum=0, unit="cells", advanced=True, cli="--tile-size", api="tile_size")
# no default rather than "": QGIS 3.40 reads a saved "" default back as none
CREATION_OPTIONS = _p("CREATION_OPTIONS", STRING, tr_noop("Creation options"), tr_noop(
    "GDAL creation options separated by |, e.g. COMPRESS=DEFLATE|PREDICTOR=3. "
    "Default for GeoTIFF: COMPRESS=DEFLATE|PREDICTOR=3|TILED=YES."), optional=True,
    advanced=True, cli="--co", api="creation_options", metavar="NAME=VALUE")
OUTPUT = _p("OUTPUT", RASTER_OUT, tr_noop("Diffuse sky shade"), tr_noop(
    "Float32 raster on the input's grid; nodata (-9999) where the input is nodata. "
    "Written under a temporary name and renamed when the run succeeds, so a failed "
    "run leaves the previous file. Loads with a fixed grayscale stretch, the same in "
    "every run (V: black 0.5 to white 1; a .qml beside a GeoTIFF keeps it)."), create=True,
    cli="output", api="dst_path")
RADIUS = _p("RADIUS", NUMBER, tr_noop("Search radius (m; 0 = automatic)"), tr_noop(
    "How far to look for the horizon, metres, >= 0, default 0 = automatic from "
    "the scene's relief and the tolerance. A radius larger than the raster "
    "searches it all; a smaller one is faster but misses distant terrain."), default=0.0,
    minimum=0.0, unit="m", advanced=True, cli="--radius", api="radius")
SHADOW_RADIUS = tr_noop("Shadow search radius (m; 0 = automatic, exact)")
SHADOW_WEIGHT = _p("SHADOW_WEIGHT", NUMBER, tr_noop(
    "Point-shadow weight (0 = off; 0.2 = the paper's 4:1)"), tr_noop(
    "Darkens the point source's cast shadows: out = V (1 - w (1 - S)), S = 1 lit, "
    "0 in shadow. 0..1, default 0 (off); 0.2 is the paper's 4 : 1 (Figures 7(b), "
    "8(b))."), default=0.0, minimum=0.0, maximum=1.0, advanced=True, cli="--shadow-weight",
    api="shadow_weight")
SHADOW_AZIMUTH = _p("SHADOW_AZIMUTH", NUMBER, tr_noop(
    "Point-shadow azimuth (degrees clockwise from north)"), tr_noop(
    "Direction of the point source, degrees clockwise from north, 0..360, "
    "default 315 (north-west). Used only when the weight is above 0."), default=315.0,
    minimum=0.0, maximum=360.0, unit="degrees", advanced=True, cli="--shadow-azimuth",
    api="shadow_azimuth")
SHADOW_ALTITUDE = _p("SHADOW_ALTITUDE", NUMBER, tr_noop(
    "Point-shadow altitude (degrees above the horizon)"), tr_noop(
    "Height of the point source above the horizon, degrees, above 0 and at most 90, "
    "default 45. Lower sources cast longer shadows."), default=45.0, minimum=0.0,
    maximum=90.0, unit="degrees", advanced=True, cli="--shadow-altitude",
    api="shadow_altitude")
POINT_SHADOW = (SHADOW_WEIGHT, SHADOW_AZIMUTH, SHADOW_ALTITUDE)

SKY_HELP = tr_noop(
    "The sky that lights the terrain (the paper's section 2.1), one line of text; default "
    "'uniform' (the paper's uniform sky, unchanged numbers). Components joined by ';': "
    "'uniform[:WEIGHT]'; 'overcast[:WEIGHT]', the CIE standard overcast sky (radiance "
    "(1 + 2 sin(elevation))/3 of the zenith's: brighter overhead); "
    "'spot:AZIMUTH,ALTITUDE,N[,WEIGHT]', a cos^N spot (azimuth 0..360 deg clockwise from north, "
    "altitude 0..90 deg, N 1..10000: 10 is a broad glow, 400 a sun about 3 deg wide; soft "
    "shadows); any component may end with ',rgb=R/G/B' (numbers >= 0) and then the output has "
    "3 bands, red, green and blue. WEIGHT (>= 0, default 1) is the share of an open plain's "
    "light, so an open horizontal plain is 1 under every sky, per band. Examples: 'overcast', "
    "'spot:315,45,50', 'overcast:0.3;spot:315,45,50,1', "
    "'overcast:0.2;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1'. "
    "Sectors across a narrow spot are subdivided (SECTORS is the base count).")
# the help is a template filled from HELP_VALUES: its braces would be read as fields
SKY = _p("SKY", STRING, tr_noop("Sky (uniform, overcast, spots, colours)"), SKY_HELP,
         default="uniform", optional=True, cli="--sky", api="sky", metavar="SPEC")

# -- skyshade:horizon --------------------------------------------------------------------------

SECTOR_VALUES = (tr_noop("Centre ray (unbiased)"), tr_noop("Mean of 4 sub-rays"),
                 tr_noop("Maximum of 4 sub-rays (paper; biased dark)"))

HORIZON = (
    INPUT, BAND_, Z_FACTOR,
    _p("SECTORS", INTEGER, tr_noop("Azimuth sectors"), tr_noop(
        "Number of azimuth sectors, 4..1024, default 48 (mean error within 0.002 "
        "of a dense reference on mountains and urban lidar alike); 32 is enough "
        "for natural terrain, 16 is a preview. Time grows in proportion."),
       default=DEFAULT_SECTORS, minimum=4, maximum=MAX_SECTORS, cli="--sectors", api="sectors"),
    SKY,
    _p("SECTOR_VALUE", ENUM, tr_noop("Horizon of a sector"), tr_noop(
        "0 (default): the horizon of the ray at the sector's centre, unbiased. "
        "1: the mean of 4 sub-rays. 2: the maximum of 4 sub-rays, as in the paper "
        "(biased dark: by 0.025 at 48 sectors, 0.038 at 32, on the floor of a canyon "
        "as deep as wide). 1 and 2 "
        "cost 4 sweeps per sector."), default=0, options=SECTOR_VALUES, advanced=True,
       cli="--sector-value", api="sector_value"),
    RADIUS,
    _p("ALBEDO", NUMBER, tr_noop("Albedo (0..1)"), tr_noop(
        "Reflectance scaling the output, 0..1, default 1."), default=1.0, minimum=0.0,
       maximum=1.0, cli="--albedo", api="albedo"),
    _p("ALBEDO_RASTER", RASTER, tr_noop(
        "Albedo raster (0..1, same grid; overrides the constant)"), tr_noop(
        "Optional reflectance per cell, 0..1 (values outside are clipped; nodata and "
        "NaN cells give nodata), on exactly the DEM's grid and CRS (Raster > Align "
        "rasters). Overrides the constant albedo."), optional=True, cli="--albedo-raster",
       api="albedo_raster", metavar="PATH"),
    _p("INTERREFLECTION", BOOLEAN, tr_noop("Interreflection (Stewart and Langer)"), tr_noop(
        "Off (default): direct sky light only. On: light reflected by the surrounding "
        "terrain too, rho V / (1 - rho (1 - V)); with albedo 1 every cell becomes 1."),
       default=False, cli="--interreflection", api="interreflection"),
    _p("TOLERANCE", NUMBER, tr_noop("Tolerance of the automatic radius (V units)"), tr_noop(
        "How much terrain beyond the automatic radius may still change V, "
        "0.00001..0.1, default 0.002 (half a grey level of 8 bits). Smaller is a "
        "larger radius."), default=DEFAULT_TOLERANCE, minimum=1e-5, maximum=0.1,
       advanced=True, cli="--tolerance", api="tolerance"),
    *POINT_SHADOW, TILE_SIZE, CREATION_OPTIONS,
    replace(OUTPUT, help=OUTPUT.help + (tr_noop(
        "Optional when another output (SKY_VIEW, HORIZONS, POSITIVE_OPENNESS, "
        "NEGATIVE_OPENNESS, SKY_VIEW_COSINE, HORIZONS_GRASS) is given: skipped, V and its radiance terms are not computed "
        "(the horizons, most of the run's time, still are; help/benchmarks.md has the "
        "saving)."),), optional=True),
    _p("SKY_VIEW", RASTER_OUT, tr_noop("Sky-view factor"), tr_noop(
        "Optional: the visible fraction of the sky hemisphere, 0..1 (float32); not "
        "created unless a path is given."), optional=True, cli="--sky-view", api="sky_view",
       metavar="PATH"),
    _p("SKY_VIEW_COSINE", RASTER_OUT, tr_noop(
        "Sky-view factor, cosine-weighted (horizontal surface)"), tr_noop(
        "Optional: the cosine-weighted sky-view factor of a horizontal surface, "
        "0..1 (float32): the share of a uniform sky's diffuse light that a level "
        "receiver gets, (1/2 pi) int cos^2(max(horizon, 0)) dphi (the SVF of urban "
        "climate models: UMEP, SOLWEIG; Oke's canyon formula). 1 on an open plain, "
        "0.447 on the floor of a long street canyon as deep as wide. Not created "
        "unless a path is given."), optional=True, cli="--sky-view-cosine",
       api="sky_view_cosine", metavar="PATH"),
    _p("HORIZONS", RASTER_OUT, tr_noop("Horizon angles (degrees, one band per sector)"), tr_noop(
        "Optional: the horizon angle of each sector, degrees above the horizontal "
        "(band i: azimuth (i - 1/2) 360 / SECTORS); not created unless a path is "
        "given. Large: SECTORS bands."), optional=True, cli="--horizons", api="horizons",
       metavar="PATH"),
    _p("POSITIVE_OPENNESS", RASTER_OUT, tr_noop("Positive openness (degrees)"), tr_noop(
        "Optional: Yokoyama's positive openness, degrees (float32): the mean over "
        "the SECTORS directions of 90 minus the horizon angle within the search "
        "radius (Yokoyama's L; it depends on RADIUS). 90 on any open plane, less in "
        "valleys and pits, more than 90 on ridges and peaks (0..180). Loads black at "
        "60 to white at 95 (RVT's stretch); not created unless a path is given."),
       optional=True, cli="--positive-openness", api="positive_openness", metavar="PATH"),
    _p("NEGATIVE_OPENNESS", RASTER_OUT, tr_noop("Negative openness (degrees)"), tr_noop(
        "Optional: Yokoyama's negative openness, degrees (float32): the positive "
        "openness of the surface upside down (-z), i.e. 90 plus the mean lowest "
        "elevation angle within the search radius. 90 on any open plane, less on "
        "ridges and peaks, more in valleys and pits (0..180). A second sweep (about "
        "doubles the run time); not created unless a path is given."),
       optional=True, cli="--negative-openness", api="negative_openness", metavar="PATH"),
    _p("HORIZONS_GRASS", FOLDER_OUT, tr_noop(
        "Horizons for GRASS r.sun (folder, one GeoTIFF per direction)"), tr_noop(
        "Optional: a folder (created if missing) of the horizon heights as GRASS's "
        "r.horizon writes them, for r.sun's horizon_basename and horizon_step: one "
        "float32 GeoTIFF per direction, named BASENAME_ANGLE.tif as r.horizon names its "
        "maps (horangle_000.tif, horangle_015.tif; a step of 7.5: horangle_007_5.tif), "
        "ANGLE degrees counter-clockwise from east (0 = east, 90 = north), heights in "
        "radians above the horizontal, 0..pi/2 (never below 0: r.sun keeps heights in "
        "unsigned bytes and takes a negative one for a near-vertical horizon). Each "
        "direction is one more exact sweep. Link them into GRASS under the same names "
        "(r.external) and run r.sun horizon_basename=BASENAME horizon_step=STEP. Not "
        "created unless a folder is given; files of the same names there are replaced."),
       optional=True, cli="--horizons-grass", api="horizons_grass", metavar="FOLDER"),
    _p("HORIZON_STEP", NUMBER, tr_noop("Direction step of the GRASS horizons (degrees)"),
       tr_noop(
        "r.horizon's and r.sun's step between directions, degrees, 1..90, default 15 "
        "(24 maps); 360 / step must be a whole number and the step have at most 4 "
        "decimals (7.5, 2.8125). Give r.sun the same horizon_step, written the same way "
        "(15, not 15.0: r.sun reads the names' decimals from it). Used only with "
        "HORIZONS_GRASS."), default=grass_horizons.DEFAULT_STEP, minimum=1.0,
       maximum=90.0, unit="degrees", advanced=True, cli="--horizon-step",
       api="horizon_step"),
    _p("HORIZON_BASENAME", STRING, tr_noop("Basename of the GRASS horizons"), tr_noop(
        "The maps' basename, r.sun's horizon_basename: a letter, then letters, digits "
        "or underscores, default 'horangle'. Used only with HORIZONS_GRASS."),
       default=grass_horizons.DEFAULT_BASENAME, optional=True, advanced=True,
       cli="--horizon-basename", api="horizon_basename", metavar="NAME"),
)

# -- skyshade:multihillshade -------------------------------------------------------------------

MULTIHILLSHADE = (
    INPUT, BAND_, Z_FACTOR,
    _p("SAMPLES", INTEGER, tr_noop("Number of point sources"), tr_noop(
        "(m - 1)^2 for an even m: {COUNTS_TEXT} (Table 1), up to {MAX_SAMPLES}; "
        "default {DEFAULT_SAMPLES}. 121 is the paper's 15 deg spacing; 529 for "
        "smooth flats. Time grows with the count."), default=DEFAULT_SAMPLES, minimum=9,
       maximum=MAX_SAMPLES, cli="--samples", api="samples"),
    SKY,
    _p("SHADOWS", BOOLEAN, tr_noop("Cast shadows of every source"), tr_noop(
        "On (default): each source lights only the cells that see it. Off: the "
        "shading without shadowing (paper section 2), faster."), default=True,
       cli="--shadows", api="shadows"),
    *POINT_SHADOW,
    replace(RADIUS, label=SHADOW_RADIUS, help=(tr_noop(
        "Metres, >= 0, default 0 = automatic: relief / tan(lowest source), beyond "
        "which nothing can cast a shadow. A smaller radius is faster but misses "
        "long shadows."),)),
    TILE_SIZE, CREATION_OPTIONS,
    replace(OUTPUT, label=tr_noop("Diffuse sky shade (multi-hillshade)")),
)

# -- skyshade:pointshade -----------------------------------------------------------------------

POINTSHADE = (
    INPUT, BAND_, Z_FACTOR,
    _p("AZIMUTH", NUMBER, tr_noop("Azimuth of the light (degrees clockwise from north)"),
       tr_noop("Direction the light comes from, degrees clockwise from north, 0..360, "
               "default 315 (north-west, the cartographic convention)."), default=315.0,
       minimum=0.0, maximum=360.0, unit="degrees", cli="--azimuth", api="azimuth"),
    _p("ALTITUDE", NUMBER, tr_noop("Altitude of the light (degrees above the horizon)"),
       tr_noop("Height of the light above the horizon, degrees, above 0 and at most 90, "
               "default 45. Lower lights cast longer shadows (and take longer)."),
       default=45.0, minimum=0.0, maximum=90.0, unit="degrees", cli="--altitude",
       api="altitude"),
    _p("SHADOW_DARKENING", NUMBER, tr_noop(
        "Shadow darkening (fraction; the paper's 0.2 = 20 %)"), tr_noop(
        "Cells in cast shadow are multiplied by 1 - this fraction; 0..1, default "
        "0.2 (the paper's 20 %). 0: no shadows (a plain hillshade), 1: black shadows."),
       default=PAPER_SHADOW_WEIGHT, minimum=0.0, maximum=1.0, cli="--shadow-darkening",
       api="shadow_darkening"),
    replace(RADIUS, label=SHADOW_RADIUS, help=(tr_noop(
        "Metres, >= 0, default 0 = automatic: relief / tan(altitude), beyond which "
        "nothing can cast a shadow. A smaller radius is faster but cuts long shadows."),)),
    TILE_SIZE, CREATION_OPTIONS,
    replace(OUTPUT, label=tr_noop("Hillshade with cast shadows")),
)

TABLE = {"horizon": HORIZON, "multihillshade": MULTIHILLSHADE, "pointshade": POINTSHADE}
#: the API's keywords of an array's grid, a number or None (the DataArray's own); no QGIS or
#: command-line parameter (QGIS reads them from the layer)
GRID = tuple(_p(n, NUMBER, n.lower(), api=n.lower(), optional=True) for n in ("NODATA",
                                                                           "SCALE", "OFFSET"))
#: the input parameters every raster algorithm (and skyshade:settingsreport) starts with
DEM_PARAMETERS = (INPUT, BAND_, Z_FACTOR)


def parameters(algorithm):
    """The algorithm's parameters and outputs, in QGIS's order."""
    return TABLE[algorithm]


def parameter(algorithm, name):
    """The :class:`Parameter` ``name`` (QGIS's) of ``algorithm`` (or of :data:`GRID`)."""
    for p in TABLE[algorithm] + GRID:
        if p.name == name:
            return p
    raise KeyError(f"{algorithm} has no parameter {name}")


def defaults(algorithm):
    """{API keyword: default} of the algorithm's settings (outputs and the DEM left out)."""
    return {p.api: p.default for p in TABLE[algorithm]
            if not p.is_output and p.kind not in (RASTER,) and p.api}


def default(algorithm, name):
    return parameter(algorithm, name).default


# -- the rules -----------------------------------------------------------------------------------

def _problem(name, problem, fix, **values):
    """The InputProblem of a rule: English text now, templates kept for tr() (code "rule")."""
    return InputProblem(name, problem.format(**values), fix.format(**values), code="rule",
                        values=dict(values, problem=problem, fix=fix))


def _plain(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def range_problem(p, value):
    """None, or the problem of a number outside the parameter's range or an enum outside
    its choices, in the words of QGIS's check (algorithms/checks.py
    ``parameter_range_problem``, which applies the same ranges to its definitions)."""
    if p.kind in (NUMBER, INTEGER):
        try:
            v = float(value)
        except (TypeError, ValueError):
            return InputProblem(p.name, f"'{value}' is not a number", f"Give a number "
                                f"({p.label}).")
        lo, hi = p.minimum, p.maximum
        if math.isnan(v) or (lo is not None and v < lo) or (hi is not None and v > hi):
            if lo is not None and hi is not None:
                rng = f"from {_plain(float(lo))} to {_plain(float(hi))}"
            elif lo is not None:
                rng = f"of at least {_plain(float(lo))}"
            else:
                rng = f"of at most {_plain(float(hi))}"
            return InputProblem(p.name, f"{_plain(v)} is out of range",
                                f"Give a value {rng} ({p.label}).")
    elif p.kind == ENUM:
        try:
            i = int(value)
        except (TypeError, ValueError):
            i = -1
        if not 0 <= i < len(p.options):
            choices = "; ".join(f"{k} = {o}" for k, o in enumerate(p.options))
            return InputProblem(p.name, f"'{value}' is not one of the choices",
                                f"Give the index of one: {choices}.")
    return None


def type_problem(p, value, keyword):
    """None, or the problem of the API's ``keyword=value`` for a parameter of a numeric kind
    (QGIS and the command line hand over values of its kind): a string, None or an array
    where a number is wanted, a fraction where a whole number is (an array ALBEDO is a
    reflectance array, checked on the DEM's grid; a GRID keyword may be None)."""
    if p.kind not in (NUMBER, INTEGER, ENUM, BAND) or (value is None and p in GRID) or \
            (p.name == "ALBEDO" and np.ndim(value) and not isinstance(value, (str, bytes))):
        return None
    whole = p.kind != NUMBER
    if not is_number(value) or (whole and not float(value).is_integer()):
        kind = "a whole number" if whole else "a number"
        return InputProblem(p.name, f"{keyword}={short(value)} is not {kind}", f"Give {kind}")
    return None


def arguments(algorithm, values):
    """Refuse, before anything is read, an API keyword of ``values`` of the wrong type for
    its parameter (:func:`type_problem`; a keyword of no parameter of the algorithm or of
    :data:`GRID` is left alone), then a SCALE or OFFSET against its rule (the others' rules
    and ranges: where the settings are made, core/run/jobs.py)."""
    specs = {p.api: p for p in TABLE[algorithm] + GRID if p.api}
    for key, value in values.items():
        problem = type_problem(specs[key], value, key) if key in specs else None
        if problem is not None:
            raise problem
    for p in GRID:
        if values.get(p.api) is not None:
            check(algorithm, p.name, values[p.api])


def z_factor_problem(zf):
    """None, or the problem of an unusable Z_FACTOR (not positive, not finite, too large)."""
    if not math.isfinite(zf) or zf <= 0:
        return _problem("Z_FACTOR", tr_noop("{zf} is not a usable vertical exaggeration"),
                        tr_noop("Give a positive number (1 = heights as they are)."), zf=zf)
    if zf > MAX_Z_FACTOR:
        return _problem("Z_FACTOR", tr_noop(
            "{zf:g} exaggerates heights beyond what can be computed (the slopes' squares "
            "overflow)"), tr_noop("Give at most {MAX_Z_FACTOR:g} (1 = heights as they are; "
                                  "the paper used 5)."), zf=zf, MAX_Z_FACTOR=MAX_Z_FACTOR)
    return None


def _rule(name, value, given, shown=""):
    """None or the InputProblem of the parameter's own rule (``given``: the values read so
    far, for a rule that depends on another; ``shown``: the value as given, quoted)."""
    if name == "Z_FACTOR":
        return z_factor_problem(value)
    if name == "SECTORS" and not 4 <= value <= MAX_SECTORS:
        return _problem(name, tr_noop("{n_sectors} sectors is outside 4..{MAX_SECTORS}"),
                        tr_noop("Use {DEFAULT_SECTORS} for general work, 32 for natural "
                                "terrain."), n_sectors=value, MAX_SECTORS=MAX_SECTORS,
                        DEFAULT_SECTORS=DEFAULT_SECTORS)
    if name == "RADIUS":
        if not math.isfinite(value):
            return _problem(name, tr_noop("{radius} m is not a finite distance"), tr_noop(
                "Give 0 for the automatic radius or a distance in metres (one larger than the "
                "raster searches it all)."), radius=value)
        if value < 0:
            return _problem(name, tr_noop("{radius} m is negative"), tr_noop(
                "Give 0 for the automatic radius or a distance in metres."), radius=value)
    if name == "HORIZON_STEP":
        why = grass_horizons.step_problem(value)
        if why is not None:
            return _problem(name, tr_noop("a step of {step:g} degrees gives no set of "
                                          "r.horizon directions ({why})"), tr_noop(
                "Give a step that divides 360 (15, 10, 7.5, 5) and is at least 1 degree."),
                step=value, why=why)
    if name == "HORIZON_BASENAME":
        if not grass_horizons.BASENAME_PATTERN.match(value):
            return _problem(name, tr_noop("'{basename}' is not a GRASS raster name"), tr_noop(
                "Give a letter, then letters, digits or underscores (at most 100), e.g. "
                "'horangle'."), basename=value[:40])
    if name == "SHADOW_WEIGHT" and not 0.0 <= value <= 1.0:
        return _problem(name, tr_noop("{w} is outside 0..1"), tr_noop(
            "Give 0 (off), 0.2 (the paper's 4:1) or another fraction."), w=value)
    if name == "SHADOW_ALTITUDE" and given.get("SHADOW_WEIGHT", 0.0) > 0 and \
            not 0.0 < value <= 90.0:
        return _problem(name, tr_noop("{alt} deg casts no usable shadow"), tr_noop(
            "Give an altitude above 0 and at most 90 degrees (the paper used 45-50)."),
            alt=value)
    if name == "SHADOW_AZIMUTH" and not 0.0 <= value <= 360.0:
        return _problem(name, tr_noop("{az} is outside 0..360"), tr_noop(
            "Give degrees from north."), az=value)
    if name == "ALBEDO" and not 0 <= value <= 1:
        return _problem(name, tr_noop("{albedo} is outside 0..1"), tr_noop(
            "Give a reflectance from 0 to 1."), albedo=value)
    if name == "AZIMUTH" and not 0.0 <= value <= 360.0:
        return _problem(name, tr_noop("{az} is outside 0..360"), tr_noop(
            "Give degrees clockwise from north."), az=value)
    if name == "ALTITUDE" and not 0.0 < value <= 90.0:
        return _problem(name, tr_noop("{alt} deg is not a light above the horizon"), tr_noop(
            "Give an altitude above 0 and at most 90 degrees (45 is usual)."), alt=value)
    if name in ("SCALE", "OFFSET") and (not math.isfinite(value) or name == "SCALE" and not value):
        return _problem(name, "{key}={value} would make every height {result}", "Give a finite "
                        "{key}{also}", key=name.lower(), value=shown, result="0" if value == 0
                        else "not finite", also=", not 0 (1 for heights as stored)" if
                        name == "SCALE" else "")
    if name == "SHADOW_DARKENING" and not 0.0 <= value <= 1.0:
        return _problem(name, tr_noop("{d} is outside 0..1"), tr_noop(
            "Give the fraction by which shadows are darkened (the paper's 0.2)."), d=value)
    return None


def check(algorithm, name, value, given=None, ranges=True):
    """``value`` of parameter ``name`` converted to its kind and checked by its one rule
    (then, where ``ranges``, by its range: QGIS checks the ranges of its definitions
    itself, after the rules); raises the InputProblem naming it.  SAMPLES is checked where
    it is turned into sources (core/sky/sky_weights.py, :func:`samples`), SKY where it is
    parsed (:func:`sky`)."""
    p, shown = parameter(algorithm, name), short(value)
    if p.kind in (NUMBER, INTEGER, ENUM):
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise range_problem(p, value) from None
        if p.kind == NUMBER:
            value = number
        elif math.isfinite(number):
            value = int(value)
        else:
            raise range_problem(p, value) or InputProblem(
                p.name, f"{value} is not a whole number", f"Give a whole number ({p.label}).")
    elif p.kind == BOOLEAN:
        value = bool(value)
    elif name == "HORIZON_BASENAME":
        value = ("" if value is None else str(value).strip()) or p.default
    problem = _rule(name, value, given or {}, shown)
    if problem is None and ranges:
        problem = range_problem(p, value)
    if problem is not None:
        raise problem
    return value


def samples(n):
    """The :class:`core.sky.sky_weights.SkySamples` of SAMPLES ``n``: its one rule."""
    from ..sky.sky_weights import samples_to_m, sky_samples
    try:
        return sky_samples(samples_to_m(n))
    except ValueError:
        raise _problem("SAMPLES", tr_noop("{n} sources cannot be spread evenly over the sky"),
                       tr_noop("Give (m - 1)^2 sources for an even m >= 4: {COUNTS_TEXT} (the "
                               "paper's Table 1; 121 removes most shadow artifacts, 529 also "
                               "smooths flats), or 9, 169, 289, ... up to {MAX_SAMPLES}."),
                       n=n, COUNTS_TEXT=COUNTS_TEXT, MAX_SAMPLES=MAX_SAMPLES) from None


def sky(spec):
    """The :class:`core.sky.sky_model.Sky` of SKY (empty or None: uniform): its one rule (the
    message quotes at most core.sky.sky_model.QUOTE_CHARS characters of a bad spec)."""
    from ..sky.sky_model import parse_sky, quote
    spec = (spec or "").strip() or "uniform"
    try:
        return parse_sky(spec)
    except ValueError as exc:
        raise _problem("SKY", tr_noop("{spec} is not a sky ({exc})"), tr_noop(
            "Write e.g. 'uniform', 'overcast' or 'spot:315,45,50,1' (see the help of SKY)."),
            spec=quote(spec), exc=exc) from None


#: the fixes of a sky that costs too much (core.sky.sky_model.SkyCostError)
_COSTLY_SKY = tr_noop("Give fewer spots or wider ones (a lower N), or fewer SECTORS.")
_COSTLY_WEIGHTS = tr_noop("Give fewer spots or wider ones (a lower N).")


def sky_cost(sky_, n_sectors=None, samples=None):
    """Refuse, naming SKY with what it would cost, a sky whose sector tables (at
    ``n_sectors``) or multi-hillshade weights (over ``samples`` sources) cost more than a
    run allows (core.sky.sky_tables.check_sky_cost, core.sky.sky_weights.check_weights_cost): before
    any heavy work."""
    from ..sky.sky_model import SkyCostError
    from ..sky.sky_tables import check_sky_cost
    from ..sky.sky_weights import check_weights_cost
    try:
        if n_sectors is not None:
            check_sky_cost(sky_, n_sectors)
        if samples is not None:
            check_weights_cost(sky_, samples)
    except SkyCostError as exc:
        raise _problem("SKY", "{cost}", _COSTLY_SKY if n_sectors is not None
                       else _COSTLY_WEIGHTS, cost=exc.problem) from None


def sky_tables(sky_, n_sectors):
    """The sweep's tables of a sky at ``n_sectors`` (None: uniform); a sky too sharp or too
    costly to tabulate names SKY."""
    from ..sky.sky_model import SkyCostError
    from ..sky.sky_tables import sweep_tables
    try:
        return sweep_tables(sky_, n_sectors)
    except SkyCostError as exc:
        raise _problem("SKY", "{cost}", _COSTLY_SKY, cost=exc.problem) from None
    except ValueError as exc:
        spots = any(c.kind == "spot" for c in sky_.components)
        raise _problem("SKY", "{exc}", tr_noop("Lower the spots' exponents N.") if spots
                       else tr_noop("See the help of SKY."), exc=exc) from None


def point_shadow(algorithm, weight, azimuth, altitude):
    """(azimuth, altitude) in radians and the weight of the point shadow (weight 0: off):
    the rules of SHADOW_WEIGHT, SHADOW_ALTITUDE and SHADOW_AZIMUTH, in QGIS's order."""
    w = check(algorithm, "SHADOW_WEIGHT", weight, ranges=False)
    alt = check(algorithm, "SHADOW_ALTITUDE", altitude, {"SHADOW_WEIGHT": w}, ranges=False)
    az = check(algorithm, "SHADOW_AZIMUTH", azimuth, ranges=False)
    return math.radians(az % 360.0), math.radians(alt), w
