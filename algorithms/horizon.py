"""skyshade:horizon, the paper's Horizon Technique (section 3.2)."""
import math
import os
from types import SimpleNamespace

from qgis.core import QgsProcessingException

from ..core.horizon import grass_horizons
from ..core.run import jobs, parameters
from ..core.horizon.direction import search_method
from ..core.gdal_errors import raising
from ..core.run.outputs import gdal_file_list, input_collision, output_collision
from ..core.run.rasters import band_scaling, to_albedo
from . import qgis_parameters
from .i18n import tr, tr_noop
from .qgis_parameters import (INPUT, OUTPUT, RADIUS, TILE_SIZE, add_parameters, check_sky_cost,
                              fail, read_point_shadow, read_sky, require)
from .sources import open_layer_source
from .tiled import RasterOutput, TiledRasterAlgorithm, TilePlan, core_name, destination

SECTORS = "SECTORS"
SECTOR_VALUE = "SECTOR_VALUE"
ALBEDO = "ALBEDO"
ALBEDO_RASTER = "ALBEDO_RASTER"
INTERREFLECTION = "INTERREFLECTION"
TOLERANCE = "TOLERANCE"
SKY_VIEW = "SKY_VIEW"
SKY_VIEW_COSINE = "SKY_VIEW_COSINE"
HORIZONS = "HORIZONS"
POSITIVE_OPENNESS = "POSITIVE_OPENNESS"
NEGATIVE_OPENNESS = "NEGATIVE_OPENNESS"
HORIZONS_GRASS = "HORIZONS_GRASS"
HORIZON_STEP = "HORIZON_STEP"
HORIZON_BASENAME = "HORIZON_BASENAME"
# every raster a run can write; OUTPUT may be left out when another is asked for
DESTINATIONS = (OUTPUT, SKY_VIEW, HORIZONS, POSITIVE_OPENNESS, NEGATIVE_OPENNESS,
                SKY_VIEW_COSINE)
# the outputs made from the SECTORS sectors' sweep (HORIZONS_GRASS alone needs none of it)
SECTOR_OUTPUTS = {OUTPUT, SKY_VIEW, HORIZONS, POSITIVE_OPENNESS, SKY_VIEW_COSINE}

SECTOR_VALUES = parameters.SECTOR_VALUES


_ALIGN = tr_noop("Resample it onto the DEM (Raster > Align rasters).")


def albedo_raster_problem(alb, dem):
    """None, or the message for an albedo raster not on the DEM's grid (size, CRS, origin,
    cell size): a per-cell reflectance applies only cell for cell."""
    if alb is None or dem is None:
        return None
    if not alb.isValid():
        return (tr("{ALBEDO_RASTER}: the albedo raster could not be opened. Choose a readable "
                   "raster.").format(ALBEDO_RASTER=ALBEDO_RASTER))
    if alb.crs().isValid() and dem.crs().isValid() and alb.crs() != dem.crs():
        return (tr("{ALBEDO_RASTER}: the albedo raster is in {albedo_crs}"
                   ", the DEM in {dem_crs}; the same numbers in "
                   "another CRS are another place. Reproject it onto the DEM's grid "
                   "(Raster > Align rasters).").format(
                    ALBEDO_RASTER=ALBEDO_RASTER,
                    albedo_crs=alb.crs().authid() or tr("another CRS"),
                    dem_crs=dem.crs().authid() or tr("another CRS")))
    if alb.width() != dem.width() or alb.height() != dem.height():
        return (tr("{ALBEDO_RASTER}: the albedo raster is {alb_width} x {alb_height} cells, "
                   "the DEM {dem_width} x {dem_height}; they must share one grid. {ALIGN}").format(
                    ALBEDO_RASTER=ALBEDO_RASTER, alb_width=alb.width(), alb_height=alb.height(),
                    dem_width=dem.width(), dem_height=dem.height(), ALIGN=tr(_ALIGN)))
    a, d = alb.extent(), dem.extent()
    if a.toRectF() == d.toRectF():
        return None
    cx = dem.rasterUnitsPerPixelX() or 1.0
    cy = dem.rasterUnitsPerPixelY() or 1.0
    ax, ay = alb.rasterUnitsPerPixelX(), alb.rasterUnitsPerPixelY()
    if not (math.isclose(ax, cx, rel_tol=1e-9) and math.isclose(ay, cy, rel_tol=1e-9)):
        return (tr("{ALBEDO_RASTER}: the albedo raster's cells are {ax:g} x {ay:g}, the DEM's "
                   "{cx:g} x {cy:g} (same number of cells, another extent); they must share one "
                   "grid. {ALIGN}").format(
                    ALBEDO_RASTER=ALBEDO_RASTER, ax=ax, ay=ay, cx=cx, cy=cy, ALIGN=tr(_ALIGN)))
    sx = (a.xMinimum() - d.xMinimum()) / cx
    sy = (a.yMaximum() - d.yMaximum()) / cy
    return (tr("{ALBEDO_RASTER}: the albedo raster has the DEM's {dem_width} x {dem_height} "
               "cells but is shifted by {sx:g} cell(s) east and {sy:g} cell(s) north "
               "(the same numbers in another place); a reflectance applies only cell for cell. "
               "{ALIGN}").format(
                ALBEDO_RASTER=ALBEDO_RASTER, dem_width=dem.width(), dem_height=dem.height(), sx=sx,
                sy=sy, ALIGN=tr(_ALIGN)))


class AlbedoRaster:
    """Band 1 of ALBEDO_RASTER, read on the DEM's windows: clipped to 0..1, NaN (so that V
    is nodata there) where the band is nodata or not finite. A -9999 block is missing
    reflectance, never black."""

    @raising()
    def __init__(self, layer):
        source = layer.source().split("|")[0]
        self.ds = open_layer_source(source, ALBEDO_RASTER, tr("Save it as a GeoTIFF and try "
                                                              "again."))
        self.band = self.ds.GetRasterBand(1)
        self.nodata, self.scale, self.offset = band_scaling(self.band)
        self.source = source

    @raising()
    def read(self, r0, r1, c0, c1):
        try:
            raw = self.band.ReadAsArray(c0, r0, c1 - c0, r1 - r0)
        except RuntimeError as exc:
            raise fail(ALBEDO_RASTER, tr("GDAL cannot read '{source}' ({exc}); the "
                       "file is truncated or damaged").format(source=self.source, exc=exc),
                       tr("Restore it or export it again.")) from exc
        return to_albedo(raw, self.nodata, self.scale, self.offset)


def grass_folder_problem(folder, names, dem, others=()):
    """Refuse, naming HORIZONS_GRASS, a folder the GRASS horizons cannot be written to, or
    whose files (``names``) would overwrite a file the run reads as INPUT or another output
    (``others``: (parameter, path) pairs), before anything is computed."""
    why = grass_horizons.folder_problem(folder)
    if why is not None:
        raise fail(HORIZONS_GRASS, tr("cannot write the GRASS horizons: {why}").format(
            why=why), tr("Give a folder you can write to (it is created if missing, in a "
                         "folder that exists)."))
    written = [os.path.join(folder, n) for n in names]
    written += [w + ".aux.xml" for w in written]
    if dem is not None:
        hit = input_collision(written, [(INPUT, f) for f in gdal_file_list(dem.source())])
        if hit:
            raise fail(HORIZONS_GRASS, tr(
                "writing '{file}' would overwrite '{read}', which the run reads as INPUT")
                .format(file=hit[0], read=hit[1]), tr(
                "Choose another folder or basename; SkyShade never modifies its input."))
    hit = output_collision(written, [(name, [path, path + ".aux.xml"])
                                     for name, path in others])
    if hit:
        raise fail(HORIZONS_GRASS, tr("HORIZONS_GRASS and {other} would both write "
                                      "'{file}'").format(other=hit[2], file=hit[1]),
                   tr("Give each output its own file name."))


class HorizonAlgorithm(TiledRasterAlgorithm):
    def name(self):
        return "horizon"

    def displayName(self):  # noqa: N802
        return tr("Diffuse sky shade (horizon)")

    def shortDescription(self):  # noqa: N802
        return tr("Terrain lit by a uniform sky: horizons in N sectors, then the closed-form radiance.")

    def tags(self):
        return self.search_tags(tr_noop(
            "sky view factor,diffuse,illumination,ambient occlusion,horizon,openness,"
            "positive openness,negative openness,hillshade,relief,lidar,terrain,shading"))

    def shortHelpString(self):  # noqa: N802
        return (
            tr("Shades terrain as if lit by a uniform, overcast sky: every cell is as bright as "
               "the part of the sky it sees. Valleys, gullies, ditches and the foot of cliffs "
               "darken, ridges and plains stay bright, and there is no light direction to choose. "
               "This is the Horizon Technique of P. J. Kennelly and A. J. Stewart, 'Terrain "
               "rendering using uniform diffuse illumination' (section 3.2).\n"
               "How: the horizon of every cell is found in SECTORS azimuth sectors by an exact "
               "convex-hull line sweep (time independent of the search radius), then the "
               "radiance of the visible sky is summed in closed form. Output V (float32): 1 on an "
               "open horizontal plain, (1 + cos slope)/2 on an open plane, lower where terrain "
               "hides the sky. Optional outputs: the sky-view factor (visible fraction of the "
               "sky, 0..1), the cosine-weighted sky-view factor of a horizontal surface "
               "(SKY_VIEW_COSINE, UMEP's and SOLWEIG's SVF), the horizon angle of each sector (degrees, one band per sector), "
               "horizons for GRASS r.sun (HORIZONS_GRASS: a folder of r.horizon's maps, radians, "
               "counter-clockwise from east, every HORIZON_STEP degrees), "
               "and positive and negative openness (Yokoyama et al. 2002: the mean over the "
               "sectors of 90 degrees minus the horizon angle, of the surface and of the surface "
               "upside down, within the search radius, which they depend on; negative openness "
               "is a second sweep). V itself may be skipped when another output is asked for "
               "(its radiance terms are then not summed; the horizons, most of the time, "
               "are still needed).\n"
               "When to use which: this algorithm is the accurate and fast default, and the only "
               "one with sky-view factor, horizons and openness. 'Diffuse sky shade (multi-hillshade)' is "
               "the paper's GIS recipe (a weighted sum of many hillshades with shadows): use it "
               "to reproduce the paper or to compare; it is slower and bands at low source "
               "counts. 'Hillshade with cast shadows' is a single sun, to blend with V.\n"
               "Settings: SECTORS 16 is a preview, 32 is within 0.002 of a dense reference on "
               "natural terrain, 48 (default) also on urban lidar. Search "
               "radius 0 (default) is automatic: terrain farther away cannot change V by more "
               "than the tolerance. Albedo 0..1 scales V; interreflection uses Stewart & "
               "Langer's rho V / (1 - rho (1 - V)). A point-shadow weight of 0.2 adds the "
               "paper's 4 : 1 point shadows (its Figures 7(b) and 8(b)).\n"
               "Sky (SKY): uniform by default; also the CIE overcast sky, cos^n spots (soft "
               "shadows) and coloured sources (a 3-band red, green, blue output), e.g. "
               "'overcast:0.3;spot:315,45,50,1'.\n"
               "Edges and nodata: terrain beyond the raster edge is unknown and taken as open "
               "sky, so a band as wide as the search radius along the edges may come out too "
               "bright. Nodata cells stay nodata (transparent on load).\n"
               "Figures and every parameter with its unit, range and default: the Help button "
               "(help/horizon.html in the plugin folder).")
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        add_parameters(self, parameters.HORIZON)

    def read_settings(self, parameters_, context):
        def read(name, given=None):
            return qgis_parameters.read(self, parameters_, context, "horizon", name, given)
        n_sectors = read(SECTORS)
        radius = read(RADIUS)
        shadow = read_point_shadow(self, parameters_, context, "horizon")
        albedo = read(ALBEDO)
        alb = self.parameterAsRasterLayer(parameters_, ALBEDO_RASTER, context)
        problem = albedo_raster_problem(alb, self.parameterAsRasterLayer(parameters_, INPUT,
                                                                          context))
        if problem:
            raise QgsProcessingException(problem)
        wanted = {name for name in DESTINATIONS
                  if self.parameterAsOutputLayer(parameters_, name, context)}
        step, basename = read(HORIZON_STEP), read(HORIZON_BASENAME)
        folder = self.parameterAsFileOutput(parameters_, HORIZONS_GRASS, context)
        if folder:
            grass_folder_problem(
                folder, grass_horizons.file_names(basename, step),
                self.parameterAsRasterLayer(parameters_, INPUT, context),
                [(name, self.parameterAsOutputLayer(parameters_, name, context))
                 for name in wanted])
            wanted.add(HORIZONS_GRASS)
        require(wanted, OUTPUT, tr("no output is asked for"),
                tr("Give a file (or a temporary output) for {OUTPUT}, or for one of {others}.")
                .format(OUTPUT=OUTPUT, others=", ".join(DESTINATIONS[1:] + (HORIZONS_GRASS,))))
        sky = read_sky(self, parameters_, context)
        check_sky_cost(sky, n_sectors=n_sectors)
        # core/run/jobs.py's settings (jobs.horizon_settings' dict), from the values read here
        settings = dict(sectors=n_sectors, radius=radius, albedo=albedo,
                        sector_value=read(SECTOR_VALUE), tolerance=read(TOLERANCE),
                        tile_size=read(TILE_SIZE), interreflection=read(INTERREFLECTION),
                        horizon_step=step, horizon_basename=basename, shadow=shadow, sky=sky,
                        **{name: destination(name) in wanted for name in jobs.HORIZON_OUTPUTS})
        return SimpleNamespace(settings=settings, albedo_layer=alb)

    def plan(self, src, s, scene, feedback):
        c = s.settings
        n_sectors = c["sectors"]
        sh_az, sh_alt, sh_w = c["shadow"]
        if c["radius"] > 0:
            how = tr("as given")
        else:
            how = (tr("automatic: relief {relief:.1f} m, steepest facet "
                      "{steepest:.1f} deg{nodata}, "
                      "tolerance {tolerance:g}").format(
                       relief=scene.relief, steepest=math.degrees(scene.steepest),
                       nodata=tr(" (nodata: taken as 90)") if scene.holes else "",
                       tolerance=c["tolerance"]))
        job, pyramid = self.plan_job(src, c, scene, feedback)
        far, sweep_radius = job.plan.far, job.plan.radius
        feedback.pushInfo(
            (tr("Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}; point "
                "shadow at azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g}.")
             if sh_w > 0 else
             tr("Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}."))
            .format(radius=(tr("{radius:.0f} m, full resolution to {near:.0f} m").format(
                radius=far.levels[-1][2], near=far.near_radius) if far is not None else
                tr("{radius:.0f} m").format(radius=sweep_radius) if sweep_radius
                else tr("whole raster")), how=how, n_sectors=n_sectors,
                    sector_value=tr(SECTOR_VALUES[c["sector_value"]]).lower(),
                    azimuth=math.degrees(sh_az), altitude=math.degrees(sh_alt), weight=sh_w))
        feedback.pushInfo(tr("Horizon search: {method}.").format(
            method=search_method(far.near_radius if far is not None else sweep_radius,
                                 src.geometry)))
        alb_raster = AlbedoRaster(s.albedo_layer) if s.albedo_layer is not None else None
        if not c["sky"].is_uniform:
            feedback.pushInfo(tr("Sky: {spec}; {sweeps} sectors swept ({n_sectors} refined "
                                 "across narrow spots).").format(spec=c["sky"].spec(),
                                                                 sweeps=job.settings["sweeps"],
                                                                 n_sectors=n_sectors))
        # HORIZONS, POSITIVE_OPENNESS and SKY_VIEW_COSINE are the terrain's own SECTORS equal
        # sectors under every sky (method §2.1): those a sky's refinement cut are swept again
        terrain = job.settings["terrain"]
        resweep = 0 if terrain is None else int((terrain < 0).sum())
        if resweep:
            feedback.pushInfo(tr("Horizons and openness from the {n_sectors} equal sectors: "
                                 "{resweep} of them swept again (the sky's refinement cut "
                                 "them).").format(n_sectors=n_sectors, resweep=resweep))
        step, basename = c["horizon_step"], c["horizon_basename"]
        if c["horizons_grass"]:
            names = grass_horizons.file_names(basename, step)
            feedback.pushInfo(tr("Horizons for GRASS r.sun: {n} directions every {step} deg "
                                 "counter-clockwise from east, {first} ... {last}; use r.sun "
                                 "horizon_basename={basename} horizon_step={step}.").format(
                n=len(job.settings["grass_azimuths"]), step=grass_horizons.step_text(step),
                basename=basename, first=names[0], last=names[-1]))
        described = dict(job.outputs)

        def output(name, title):
            files = (grass_horizons.file_names(basename, step) if name == HORIZONS_GRASS
                     else None)
            return RasterOutput(name, title, described.get(core_name(name), []), True,
                                files=files)
        outputs = [
            output(OUTPUT, tr("Diffuse sky shade (horizon)")),
            output(SKY_VIEW, tr("Sky-view factor (horizon)")),
            output(HORIZONS, tr("Horizon angles (horizon)")),
            output(POSITIVE_OPENNESS, tr("Positive openness (horizon)")),
            output(NEGATIVE_OPENNESS, tr("Negative openness (horizon)")),
            output(SKY_VIEW_COSINE, tr("Sky-view factor, cosine-weighted (horizon)")),
            output(HORIZONS_GRASS, tr("Horizons for GRASS r.sun (horizon)"))]
        return TilePlan(job, outputs, pyramid, albedo=alb_raster,
                        done=tr(", {n_sectors} sectors").format(n_sectors=n_sectors))
