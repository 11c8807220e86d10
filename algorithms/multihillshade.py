"""skyshade:multihillshade, the paper's GIS-based technique (section 3.1)."""
import math
from types import SimpleNamespace

from ..core.run import parameters
from ..core.hillshade.multihillshade import Timing
from ..core.run.planning import InputProblem, lowest_shadowed_inclination
from ..core.hillshade.shadows import PAPER_SHADOW_WEIGHT
from . import qgis_parameters
from .i18n import tr, tr_noop
from .qgis_parameters import (OUTPUT, RADIUS, TILE_SIZE, add_parameters, check_sky_cost,
                              read_point_shadow, read_sky, words)
from .tiled import RasterOutput, TiledRasterAlgorithm, TilePlan, gdal_hillshade_errors

SAMPLES = "SAMPLES"
SHADOWS = "SHADOWS"


def read_samples(n):
    """The :class:`SkySamples` of ``n`` point sources: the one rule of SAMPLES."""
    try:
        return parameters.samples(n)
    except InputProblem as exc:
        raise words(exc) from None


class MultiHillshadeAlgorithm(TiledRasterAlgorithm):
    def name(self):
        return "multihillshade"

    def displayName(self):  # noqa: N802
        return tr("Diffuse sky shade (multi-hillshade)")

    def shortDescription(self):  # noqa: N802
        return (tr("Terrain lit by a uniform sky: GDAL hillshades with cast shadows from N point "
                   "sources, weighted by sky area and summed."))

    def tags(self):
        return self.search_tags(tr_noop(
            "sky view factor,diffuse,illumination,ambient occlusion,hillshade,"
            "multidirectional,shadow,relief,lidar,terrain,shading"))

    def shortHelpString(self):  # noqa: N802
        return (
            tr("Shades terrain as if lit by a uniform, overcast sky, with the GIS-based technique "
               "of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse "
               "illumination' (section 3.1): the sky is sampled by point sources every pi/m in "
               "azimuth and inclination, plus one at the zenith; GDAL's hillshade under each "
               "source, times its cast shadows, is weighted by the area of sky the source stands "
               "for (equation 2) and summed.\n"
               "Output V (float32) = sum w G / sum w sin(inclination): exactly 1 on an open "
               "horizontal plain for every count, (1 + cos slope)/2 on an open plane, comparable "
               "cell by cell with 'Diffuse sky shade (horizon)'.\n"
               "When to use which: use this one to reproduce the paper's figures or to compare "
               "with its recipe. 'Diffuse sky shade (horizon)' computes the same V more "
               "accurately and faster, without banding, and also gives the sky-view factor; "
               "'Hillshade with cast shadows' is a single sun.\n"
               "Sources: (m - 1)^2 for an even m; the paper's Table 1 gives 25, 49, 81, 121 "
               "(15 deg spacing, default), 225 and 529 (7.5 deg). 121 removes most shadow "
               "artifacts; 529 is needed for smooth flats. Run time grows with the count. "
               "Cast shadows off gives the paper's shading without shadowing (every source "
               "lights every cell facing it).\n"
               "Point shadow (optional, the paper's Figures 7(b) and 8(b)): the paper combines "
               "'renderings from diffuse illumination and point shadowing using weights of four "
               "and one'; in the shadows 'the values are reduced by 20%' and 'areas outside of "
               "the shadows are unaffected'. So out = V (1 - w (1 - S)), S = 1 in light and 0 in "
               "the cast shadow of the source at the shadow azimuth and altitude; weight 0 "
               "(default) is off, 0.2 is the paper's 4 : 1.\n"
               "Known limits of the technique: the zenith source is never shadowed, so the floors "
               "of canyons deeper than 90 deg - spacing come out too bright, by up to "
               "2 (1 - cos spacing) cos slope (0.068 at 121 sources, 0.017 at 529); each source's "
               "shadow edge is a step of about pi/(2N) (banding: about 10 grey levels at 25 "
               "sources, 3 at 121, 1 at 529).\n"
               "Sky (SKY): uniform by default; the overcast sky, cos^n spots and coloured "
               "sources weight the sources by the same sky as 'Diffuse sky shade (horizon)', so "
               "the two agree.\n"
               "Edges and nodata: the shadow search reaches exactly as far as terrain could rise "
               "above the lowest source (relief / tan(lowest inclination)), so tiles reproduce "
               "an untiled run; terrain beyond the raster edge is taken as open sky. Nodata cells "
               "stay nodata (transparent on load).\n"
               "Figures and every parameter with its unit, range and default: the Help button "
               "(help/multihillshade.html in the plugin folder).")
        )

    def initAlgorithm(self, config=None):  # noqa: N802
        # the dialogs offer the valid counts as a choice; the value stays the count
        add_parameters(self, parameters.MULTIHILLSHADE, {SAMPLES: {"widget_wrapper": {
            "class": f"{__package__}.samples_widget.SamplesWidgetWrapper"}}})

    def read_settings(self, parameters_, context):
        def read(name):
            return qgis_parameters.read(self, parameters_, context, "multihillshade", name)
        samples = read_samples(self.parameterAsInt(parameters_, SAMPLES, context))
        shadow = read_point_shadow(self, parameters_, context, "multihillshade")
        sky = read_sky(self, parameters_, context)
        check_sky_cost(sky, samples=samples)
        # core/run/jobs.py's settings (jobs.multihillshade_settings' dict)
        return SimpleNamespace(settings=dict(
            shadows=read(SHADOWS), radius=read(RADIUS), tile_size=read(TILE_SIZE),
            samples=samples, count=samples.count, shadow=shadow, sky=sky))

    def plan(self, src, s, scene, feedback):
        c = s.settings
        samples, sky = c["samples"], c["sky"]
        sh_az, sh_alt, sh_w = c["shadow"]
        deg = [f"{math.degrees(t):g}" for t in samples.ring_inclinations]
        feedback.pushInfo(
            tr("{count} point sources: {n_azimuths} azimuths every "
               "{spacing:g} deg x {n_rings} rings at "
               "{inclinations} deg, plus the zenith (weight {zenith_weight:.4f}); "
               "cast shadows {shadows}.").format(
                count=samples.count, n_azimuths=samples.n_azimuths,
                spacing=math.degrees(samples.spacing), n_rings=samples.n_rings,
                inclinations=', '.join(deg), zenith_weight=samples.zenith_weight,
                shadows=tr("on") if c["shadows"] else tr("off")))
        if not sky.is_uniform:
            feedback.pushInfo(tr("Sky: {spec}; the sources weighted by it.").format(
                spec=sky.spec()))
        # the lowest shadowed source sets the shadow search (core.run.planning's rule)
        wanted = lowest_shadowed_inclination(samples, c["shadows"], sh_alt, sh_w)
        if wanted is not None and not scene.relief > 0:
            feedback.pushInfo(tr("The raster is flat: nothing can cast a shadow."))
        job, pyramid = self.plan_job(src, c, scene, feedback)
        if job.settings["shadows_on"]:
            if c["radius"] > 0:
                how = tr("as given")
            else:
                how = (tr("automatic: relief {relief:.1f} m over tan({lowest:g} deg), "
                          "beyond which nothing can cast a shadow").format(
                           relief=scene.relief, lowest=math.degrees(wanted)))
            sweep_radius = job.plan.radius
            feedback.pushInfo(
                tr("Shadow search radius: "
                   "{radius} ({how}).").format(
                    radius=tr("{radius:.0f} m").format(radius=sweep_radius) if sweep_radius else tr("whole raster"),
                    how=how))
        if sh_w > 0:
            feedback.pushInfo(
                (tr("Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight "
                    "{weight:g} (out = V (1 - {weight:g} (1 - S)); the paper's 4:1).")
                 if abs(sh_w - PAPER_SHADOW_WEIGHT) < 1e-12 else
                 tr("Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight "
                    "{weight:g} (out = V (1 - {weight:g} (1 - S))).")
                 ).format(azimuth=math.degrees(sh_az), altitude=math.degrees(sh_alt), weight=sh_w))
        timing = Timing()
        n_tiles = len(job.plan.tiles)

        def summary():
            return (tr("{renderings} source renderings ({count} sources x "
                       "{n_tiles} tile(s)), {sweeps} horizon sweeps, "
                       "{skipped} shadow masks skipped (rings above every horizon "
                       "of their azimuth). Time {times}.").format(
                        renderings=timing.sources, count=samples.count, n_tiles=n_tiles,
                        sweeps=timing.sweeps, skipped=timing.skipped_masks,
                        times=timing.summary()))

        outputs = [RasterOutput(OUTPUT, tr("Diffuse sky shade (multi-hillshade)"),
                                dict(job.outputs)["v"])]
        return TilePlan(job, outputs, pyramid, timing=timing, guard=gdal_hillshade_errors,
                        summary=summary, done=tr(", {count} sources").format(
                            count=samples.count))
