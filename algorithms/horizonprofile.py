"""skyshade:horizonprofile, the horizon profile at points (method.html section 3.1): a table
of the horizon's elevation and distance per point and azimuth, for PV and solar tools
(pvlib, PVGIS) and for site reports; the computing is core/horizon/horizon_profile.py."""
import html
import math
from types import SimpleNamespace

import numpy as np
from qgis.core import (
    QgsCoordinateTransform,
    QgsCsException,
    QgsFeature,
    QgsFields,
    QgsProcessingException,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
)

from ..core.horizon import horizon_profile as hp
from ..core.geometry import DEFAULT_TOLERANCE
from . import compat
from .base import SkyShadeAlgorithm
from .i18n import tr, tr_noop
from .kernels import Stopwatch, require_kernels
from .outputs import write_text_safely
from .plan_messages import cancelled, read_scene_statistics
from .qgis_parameters import INPUT, OUTPUT, RADIUS, add_dem_parameters, fail, read_radius, require

POINTS = "POINTS"
AZIMUTHS = "AZIMUTHS"
OUTPUT_HTML = "OUTPUT_HTML"
FIELDS = ("point_id", "azimuth", "elevation", "distance", "part")
#: how many points a warning names before it says "and N more"
NAMED = 20


class HorizonProfileAlgorithm(SkyShadeAlgorithm):
    def name(self):
        return "horizonprofile"

    def displayName(self):  # noqa: N802
        return tr("Horizon profile at points")

    def shortDescription(self):  # noqa: N802
        return tr("The horizon's elevation and distance in every direction at each point: a "
                  "table for pvlib, PVGIS and site reports.")

    def tags(self):
        return self.search_tags(tr_noop(
            "horizon,horizon profile,skyline,pv,photovoltaic,solar,pvlib,pvgis,far horizon,"
            "shading,site,terrain"))

    def shortHelpString(self):  # noqa: N802
        return tr(
            "The horizon of each point of POINTS in AZIMUTHS directions (k 360 / AZIMUTHS "
            "degrees clockwise from north, north first), from the elevation layer: the "
            "elevation angle of the highest terrain seen along each direction and the distance "
            "to it. The horizon is that of the DEM cell holding the point, seen from the "
            "cell's centre and height, exact over the grid-line surface the raster algorithm "
            "models (each ray marched on its own, to the search radius).\n"
            "Output: a table (no geometry), one row per point and azimuth: point_id (the "
            "input feature's id), azimuth (degrees clockwise from north), elevation (degrees "
            "above the horizontal; negative where the terrain only falls away), distance "
            "(metres to the terrain that sets it), part (the part of a multipoint, 0 for a "
            "point). Elevation and distance are empty where nothing lies ahead (the DEM's "
            "edge). Optional: an HTML page with a polar plot per point.\n"
            "POINTS may be in any CRS (reprojected to the DEM's); multipoints are split. Points "
            "off the DEM or on nodata are named in a warning and give no rows.\n"
            "Search radius 0 (default) is automatic, as in 'Diffuse sky shade (horizon)'; earth "
            "curvature is modelled where it matters over that reach (the log says).\n"
            "pvlib: read the table (e.g. with pandas), keep one point_id, and pass its "
            "elevations by azimuth as the horizon profile (help/horizonprofile.html).")

    def initAlgorithm(self, config=None):  # noqa: N802
        add_dem_parameters(self)
        p = QgsProcessingParameterFeatureSource(POINTS, tr("Points"), [compat.SOURCE_POINT])
        p.setHelp(tr("The sites: a point layer in any CRS (reprojected to the DEM's); "
                     "multipoints are split into their parts."))
        self.addParameter(p)
        p = QgsProcessingParameterNumber(AZIMUTHS, tr("Azimuths"), compat.NUMBER_INTEGER,
                                         hp.DEFAULT_AZIMUTHS, minValue=4,
                                         maxValue=hp.MAX_AZIMUTHS)
        p.setHelp(tr("Directions per point, 4..36000, default 360 (every degree; PVGIS "
                     "serves 48, every 7.5 degrees): azimuths k 360 / AZIMUTHS clockwise from "
                     "north."))
        self.addParameter(p)
        p = QgsProcessingParameterNumber(RADIUS, tr("Search radius (m; 0 = automatic)"),
                                         compat.NUMBER_DOUBLE, 0.0, minValue=0.0)
        p.setHelp(tr("How far to look for the horizon, metres, >= 0, default 0 = automatic "
                     "from the scene's relief, as 'Diffuse sky shade (horizon)' chooses it "
                     "(the whole raster where that spans it). Give a radius to include or "
                     "leave out distant terrain."))
        self.addParameter(compat.set_advanced(p))
        p = QgsProcessingParameterFeatureSink(OUTPUT, tr("Horizon profile"),
                                              compat.SINK_TABLE)
        p.setHelp(tr("A table without geometry: point_id, azimuth (deg clockwise from north), "
                     "elevation (deg above the horizontal), distance (m), part."))
        self.addParameter(p)
        p = QgsProcessingParameterFileDestination(
            OUTPUT_HTML, tr("Horizon plots (HTML)"), tr("HTML files (*.html)"), optional=True,
            createByDefault=False)
        p.setHelp(tr("Optional: an HTML page with one polar plot per point (inline SVG: zenith "
                     "at the centre, the horizontal at the rim, north up); not created unless "
                     "a path is given."))
        self.addParameter(p)

    def read_settings(self, parameters, context):
        n = self.parameterAsInt(parameters, AZIMUTHS, context)
        require(4 <= n <= hp.MAX_AZIMUTHS, AZIMUTHS,
                tr("{n} azimuths is outside 4..{max}").format(n=n, max=hp.MAX_AZIMUTHS),
                tr("Use 360 (every degree) or 48 (PVGIS's 7.5 degrees)."))
        radius = read_radius(self, parameters, context)
        source = self.parameterAsSource(parameters, POINTS, context)
        require(source is not None, POINTS, tr("the point layer could not be opened"),
                tr("Choose a readable point layer."))
        return SimpleNamespace(n_azimuths=n, radius=radius, source=source)

    def process_dem(self, src, parameters, context, feedback):
        clock = Stopwatch()
        require_kernels("kernels.exact_march")
        s = self.read_settings(parameters, context)
        points, warnings = self._points(s.source, src, context)
        for w in warnings:
            feedback.pushWarning(w)
        scene = read_scene_statistics(src, feedback)
        reach = hp.reach((src.rows, src.cols), src.geometry, scene.relief, scene.steepest,
                         s.radius, DEFAULT_TOLERANCE)
        feedback.pushInfo(tr("Search radius: {radius} ({how}); earth curvature {curvature}; "
                             "{n} point(s), {az} azimuths.").format(
            radius=tr("{r:.0f} m").format(r=reach.radius) if reach.radius else tr("whole raster"),
            how=tr("as given") if s.radius > 0 else tr("automatic"),
            curvature=tr("on") if reach.curvature else tr("off"), n=len(points),
            az=s.n_azimuths))
        fields = QgsFields()
        for name, kind in zip(FIELDS, ("long", "double", "double", "double", "int")):
            fields.append(compat.field(name, kind))
        sink, dest = self.parameterAsSink(parameters, OUTPUT, context, fields,
                                          compat.NO_GEOMETRY)
        if sink is None:
            raise fail(OUTPUT, tr("the output table could not be created"),
                       tr("Choose another file or format."))
        whole = None
        profiles, skipped = [], []
        for k, (fid, part, row, col) in enumerate(points):
            if feedback.isCanceled():
                raise cancelled()
            r0, r1, c0, c1 = hp.window((src.rows, src.cols), src.geometry, row, col,
                                       reach.radius)
            if (r0, r1, c0, c1) == (0, src.rows, 0, src.cols):
                if whole is None:
                    whole = src.read(0, src.rows, 0, src.cols)
                z = whole
            else:
                z = src.read(r0, r1, c0, c1)
            if math.isnan(z[row - r0, col - c0]):
                skipped.append(_label(fid, part))
                continue
            p = hp.horizon_profile(z, src.geometry.rows(r0, r1), [row - r0], [col - c0],
                                   s.n_azimuths, reach.radius, reach.curvature)
            elevation, distance = p.elevation[0], p.distance[0]
            if np.isnan(elevation).all():
                skipped.append(_label(fid, part) + tr(" (no terrain around it)"))
                continue
            for a, e, d in zip(p.azimuth, elevation, distance):
                f = QgsFeature(fields)
                f.setAttributes([int(fid), float(a), _value(e), _value(d), int(part)])
                sink.addFeature(f, compat.fast_insert())
            profiles.append((fid, part, p.azimuth, elevation, distance))
            feedback.setProgress(100.0 * (k + 1) / max(1, len(points)))
        if skipped:
            feedback.pushWarning(_named(tr("{POINTS}: {n} point(s) on nodata of {INPUT}, no "
                                           "rows for them").format(
                POINTS=POINTS, n=len(skipped), INPUT=INPUT), skipped))
        if not profiles:
            raise fail(POINTS, tr("none of the {n} point(s) on the DEM lies on valid "
                                  "terrain of {INPUT}").format(n=len(points),
                                                               INPUT=INPUT),
                       tr("Give points over the DEM's valid cells (in any CRS; they "
                          "are reprojected), or choose another band."))
        out = {OUTPUT: dest, OUTPUT_HTML: None}
        html_path = self.parameterAsFileOutput(parameters, OUTPUT_HTML, context)
        if parameters.get(OUTPUT_HTML) and html_path:
            write_text_safely(html_path, profile_html(src.layer.name(), profiles))
            out[OUTPUT_HTML] = html_path
        feedback.pushInfo(tr("{n} profile(s) of {az} azimuths in {clock}.").format(
            n=len(profiles), az=s.n_azimuths, clock=clock))
        return out

    def _points(self, source, src, context):
        """[(feature id, part, row, col)] of every point on the DEM, and the warnings about
        the others; the errors of POINTS (empty, CRS) raised."""
        if source.featureCount() == 0:
            raise fail(POINTS, tr("the point layer has no features"),
                       tr("Give a layer with at least one point."))
        crs = source.sourceCrs()
        transform = None
        if src.crs.isValid() and crs.isValid() and crs != src.crs:
            transform = QgsCoordinateTransform(crs, src.crs, context.transformContext())
            if not transform.isValid():
                raise fail(POINTS, tr("its CRS {crs} cannot be transformed to the "
                                      "DEM's {dem}").format(crs=crs.authid(),
                                                            dem=src.crs.authid()),
                           tr("Reproject the points to the DEM's CRS first."))
        elif src.crs.isValid() != crs.isValid():
            raise fail(POINTS, tr("the {which} has no CRS, so the points cannot be "
                                  "placed on the DEM").format(
                which=tr("point layer") if not crs.isValid() else tr("elevation layer")),
                tr("Set the layer's CRS (Layer Properties > Source)."))
        found, off, failed = [], [], []
        xs, ys, ids = [], [], []
        for feature in source.getFeatures():
            g = feature.geometry()
            if g is None or g.isEmpty():
                continue
            parts = g.asMultiPoint() if g.isMultipart() else [g.asPoint()]
            for part, pt in enumerate(parts):
                if transform is not None:
                    try:
                        pt = transform.transform(pt)
                    except QgsCsException:
                        failed.append(_label(feature.id(), part))
                        continue
                xs.append(pt.x())
                ys.append(pt.y())
                ids.append((feature.id(), part))
        if not ids and not failed:
            raise fail(POINTS, tr("the point layer's features have no points"),
                       tr("Give a layer with at least one point."))
        rows, cols, inside = hp.point_cells(src.geotransform, (src.rows, src.cols), xs, ys)
        for (fid, part), r, c, ok in zip(ids, rows, cols, inside):
            if ok:
                found.append((fid, part, int(r), int(c)))
            else:
                off.append(_label(fid, part))
        warnings = []
        if off:
            warnings.append(_named(tr("{POINTS}: {n} point(s) off the DEM, no rows for "
                                      "them").format(POINTS=POINTS, n=len(off)), off))
        if failed:
            warnings.append(_named(tr("{POINTS}: {n} point(s) could not be transformed to the "
                                      "DEM's CRS, no rows for them").format(
                POINTS=POINTS, n=len(failed)), failed))
        if not found:
            raise fail(POINTS, tr("none of the {n} point(s) lies on {INPUT}").format(
                n=len(off) + len(failed), INPUT=INPUT),
                tr("Give points over the DEM (in any CRS; they are reprojected)."))
        return found, warnings


def _label(fid, part):
    return f"{fid}" if part == 0 else f"{fid} (part {part})"


def _named(message, labels):
    shown = ", ".join(labels[:NAMED])
    more = tr(" and {n} more").format(n=len(labels) - NAMED) if len(labels) > NAMED else ""
    return tr("{message}: feature id {ids}{more}.").format(message=message, ids=shown,
                                                            more=more)


def _value(x):
    return None if not np.isfinite(x) else float(x)


def polar_svg(azimuth, elevation, size=320, floor=-10.0):
    """An inline SVG of one profile: the zenith at the centre, the horizontal on the dashed
    circle, ``floor`` degrees at the rim; azimuth clockwise from north (up); the terrain
    filled from the rim to the horizon."""
    c = size / 2.0
    rim = c - 24.0
    span = 90.0 - floor

    def radius(e):
        return rim * (90.0 - max(floor, min(90.0, e))) / span

    pts = []
    for a, e in zip(azimuth, elevation):
        e = floor if not np.isfinite(e) else e
        t = math.radians(a)
        r = radius(e)
        pts.append(f"{c + r * math.sin(t):.1f},{c - r * math.cos(t):.1f}")
    rings = []
    for e in (0, 30, 60):
        dash = ' stroke-dasharray="4 3"' if e == 0 else ""
        rings.append(f'<circle cx="{c}" cy="{c}" r="{radius(e):.1f}" fill="none" '
                     f'stroke="#999" stroke-width="0.5"{dash}/><text x="{c + 2}" '
                     f'y="{c - radius(e) - 2:.1f}" font-size="9" fill="#666">{e:g}&#176;</text>')
    rings = "".join(rings)
    ticks = "".join(
        f'<text x="{c + (rim + 12) * math.sin(math.radians(a)):.1f}" '
        f'y="{c - (rim + 12) * math.cos(math.radians(a)) + 4:.1f}" font-size="11" '
        f'text-anchor="middle">{n}</text>' for a, n in ((0, "N"), (90, "E"), (180, "S"),
                                                         (270, "W")))
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" '
            f'viewBox="0 0 {size} {size}"><circle cx="{c}" cy="{c}" r="{rim}" fill="#dbe9f6"/>'
            f'<path d="M {c - rim},{c} A {rim},{rim} 0 1 0 {c + rim},{c} A {rim},{rim} 0 1 0 '
            f'{c - rim},{c} Z M {" L ".join(pts)} Z" fill="#8c6d46" fill-rule="evenodd" '
            f'fill-opacity="0.85"/>{rings}{ticks}</svg>')


def profile_html(name, profiles):
    """The OUTPUT_HTML page: one polar plot per point, with its highest horizon."""
    blocks = []
    for fid, part, az, el, dist in profiles:
        k = int(np.argmax(np.where(np.isfinite(el), el, -np.inf)))
        where = "" if part == 0 else f", part {part}"
        away = f", {dist[k]:,.0f} m away" if np.isfinite(dist[k]) else ""
        blocks.append(
            f"<figure>{polar_svg(az, el)}<figcaption>point_id {fid}{where}: highest horizon "
            f"{el[k]:.1f}&#176; at azimuth {az[k]:g}&#176;{away}; mean "
            f"{np.nanmean(el):.1f}&#176;</figcaption></figure>")
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Horizon profiles: "
            f"{html.escape(name)}</title><style>body{{font-family:sans-serif}}figure{{display:"
            "inline-block;margin:8px}}figcaption{max-width:320px;font-size:13px}</style></head>"
            f"<body><h1>Horizon profiles: {html.escape(name)}</h1><p>Zenith at the centre, the "
            "horizontal on the dashed circle, north up, azimuth clockwise; brown: the terrain "
            "above each direction's horizon line (skyshade:horizonprofile).</p>"
            + "\n".join(blocks) + "</body></html>\n")
