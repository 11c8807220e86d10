"""skyshade:pointshade: a point-source hillshade with cast shadows (paper Figures 7-8 (c,d))."""
import math
from types import SimpleNamespace

from ..core.run import parameters
from ..core.hillshade.multihillshade import Timing
from . import qgis_parameters
from .i18n import tr, tr_noop
from .qgis_parameters import OUTPUT, RADIUS, TILE_SIZE, add_parameters
from .tiled import RasterOutput, TiledRasterAlgorithm, TilePlan, gdal_hillshade_errors

AZIMUTH = "AZIMUTH"
ALTITUDE = "ALTITUDE"
SHADOW_DARKENING = "SHADOW_DARKENING"


class PointShadeAlgorithm(TiledRasterAlgorithm):
    def name(self):
        return "pointshade"

    def displayName(self):  # noqa: N802
        return tr("Hillshade with cast shadows")

    def shortDescription(self):  # noqa: N802
        return (tr("GDAL's hillshade from one point source, with the cells in its cast shadows "
                   "darkened."))

    def tags(self):
        return self.search_tags(tr_noop(
            "hillshade,shadow,cast shadow,point source,illumination,relief,terrain,shading,lidar"))

    def shortHelpString(self):  # noqa: N802
        return (
            tr("A hillshade from one point source (a sun) with cast shadows: the point-source "
               "illumination of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using "
               "uniform diffuse illumination', Figures 7(c,d) and 8(c,d). GDAL's hillshade "
               "(Horn's normals) gives cos(gamma), the cosine between the surface normal and the "
               "source, 0 where the cell faces away; cells in the source's cast shadow (the "
               "source below the cell's horizon, found by an exact horizon sweep) are darkened "
               "by a fraction.\n"
               "Output (float32, 0..1, 1 = lit head-on): cos(gamma) (1 - d (1 - S)), S = 1 lit, "
               "0 in cast shadow. The paper: 'In those areas [the shadows], the values are "
               "reduced by 20%' (d = 0.2, the default) and 'Areas outside of the shadows are "
               "unaffected'. d = 0: a plain hillshade; d = 1: shadows black. Unlike GDAL's Byte "
               "hillshade the shading is decoded, (B - 1)/254, so it blends directly with the "
               "diffuse sky shade V (see the example model help/relief_composite.model3).\n"
               "When to use which: a sun gives directional relief and long shadows but leaves "
               "the side away from it dark and can invert relief; 'Diffuse sky shade (horizon)' "
               "has no direction and is the accurate default; 'Diffuse sky shade "
               "(multi-hillshade)' sums many of these hillshades over the sky, as in the paper.\n"
               "Edges: the search for shadows reaches as far as terrain could rise above the "
               "source (relief / tan(altitude)); terrain beyond the raster edge is taken as open "
               "sky. Nodata cells stay nodata (transparent on load).\n"
               "Figures and every parameter with its unit, range and default: the Help button "
               "(help/pointshade.html in the plugin folder).")
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        add_parameters(self, parameters.POINTSHADE)

    def read_settings(self, parameters_, context):
        def read(name):
            return qgis_parameters.read(self, parameters_, context, "pointshade", name)
        az, alt, d = read(AZIMUTH), read(ALTITUDE), read(SHADOW_DARKENING)
        # core/run/jobs.py's settings (jobs.pointshade_settings' dict)
        return SimpleNamespace(settings=dict(
            azimuth=math.radians(az % 360.0), altitude=math.radians(alt), darkening=d,
            radius=read(RADIUS), tile_size=read(TILE_SIZE)))

    def plan(self, src, s, scene, feedback):
        c = s.settings
        job, pyramid = self.plan_job(src, c, scene, feedback)
        if job.settings["shadows_on"]:
            sweep_radius = job.plan.radius
            feedback.pushInfo(
                tr("Shadow search radius: "
                   "{radius} "
                   "({how}).").format(
                    radius=tr("{radius:.0f} m").format(radius=sweep_radius) if sweep_radius else tr("whole raster"),
                    how=tr("as given") if c["radius"] > 0 else tr("relief / tan(altitude)")))
        timing = Timing()

        def summary():
            share = 100.0 * timing.shaded / max(1, src.rows * src.cols)
            return (tr("{shaded:,} cells in cast shadow ({share:.1f} %). "
                       "Time {times}.").format(shaded=timing.shaded, share=share,
                                               times=timing.summary()))

        outputs = [RasterOutput(OUTPUT, tr("Hillshade with cast shadows"), dict(job.outputs)["v"])]
        return TilePlan(job, outputs, pyramid, timing=timing, guard=gdal_hillshade_errors,
                        summary=summary)
