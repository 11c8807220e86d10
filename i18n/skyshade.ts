<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1">
  <context>
    <name>SkyShade</name>
    <message>
      <location filename="../algorithms/base.py" line="42" />
      <source>Terrain shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/base.py" line="78" />
      <source>Numba's cache of the compiled SkyShade kernels is damaged ({exc!r}). Delete the folder '{folder}' (or the files in it) and run again: the kernels are then compiled afresh (once).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/base.py" line="84" />
      <source>Numba kernels: compiling, first run only, took {seconds:.1f} s (they are cached: later runs do not compile).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="30" />
      <source>{INPUT}: the elevation layer could not be opened. Choose a readable raster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="34" />
      <source>{BAND}: band {band} does not exist; the layer has {band_count} band(s). Choose a band from 1 to {band_count}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="45" />
      <source>{INPUT}: GDAL cannot read '{source}' ({exc}). Save the layer as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="52" />
      <source>{INPUT}: {problem}. {fix}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="57" />
      <source>Warp it to a north-up grid first (Raster &gt; Projections &gt; Warp).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="69" />
      <source>the geotransform holds non-finite numbers</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="69" />
      <location filename="../algorithms/checks.py" line="73" />
      <location filename="../algorithms/checks.py" line="83" />
      <source>Check the raster's georeferencing.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="71" />
      <source>the raster has a rotated or sheared geotransform</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="73" />
      <source>the raster's cell size is 0</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="75" />
      <source>the raster runs east to west (negative pixel width)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="77" />
      <source>the raster is south-up (positive pixel height)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="82" />
      <source>latitudes beyond +-90 degrees in a geographic raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="86" />
      <source>the raster reaches a pole, where east-west cells shrink to 0 m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/checks.py" line="87" />
      <source>Reproject it to a polar projection (e.g. EPSG:3413 or 3031).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="44" />
      <source>Resample it onto the DEM (Raster &gt; Align rasters).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="53" />
      <source>{ALBEDO_RASTER}: the albedo raster could not be opened. Choose a readable raster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="56" />
      <source>{ALBEDO_RASTER}: the albedo raster is in {albedo_crs}, the DEM in {dem_crs}; the same numbers in another CRS are another place. Reproject it onto the DEM's grid (Raster &gt; Align rasters).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="61" />
      <location filename="../algorithms/horizon.py" line="62" />
      <source>another CRS</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="64" />
      <source>{ALBEDO_RASTER}: the albedo raster is {alb_width} x {alb_height} cells, the DEM {dem_width} x {dem_height}; they must share one grid. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="75" />
      <source>{ALBEDO_RASTER}: the albedo raster's cells are {ax:g} x {ay:g}, the DEM's {cx:g} x {cy:g} (same number of cells, another extent); they must share one grid. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="81" />
      <source>{ALBEDO_RASTER}: the albedo raster has the DEM's {dem_width} x {dem_height} cells but is shifted by {sx:g} cell(s) east and {sy:g} cell(s) north (the same numbers in another place); a reflectance applies only cell for cell. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="97" />
      <source>Save it as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="108" />
      <source>GDAL cannot read '{source}' ({exc}); the file is truncated or damaged</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="110" />
      <source>Restore it or export it again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="120" />
      <source>cannot write the GRASS horizons: {why}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="121" />
      <source>Give a folder you can write to (it is created if missing, in a folder that exists).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="128" />
      <source>writing '{file}' would overwrite '{read}', which the run reads as INPUT</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="130" />
      <source>Choose another folder or basename; SkyShade never modifies its input.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="135" />
      <source>HORIZONS_GRASS and {other} would both write '{file}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="137" />
      <source>Give each output its own file name.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="145" />
      <location filename="../algorithms/horizon.py" line="296" />
      <location filename="../algorithms/settingsreport.py" line="157" />
      <source>Diffuse sky shade (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="148" />
      <source>Terrain lit by a uniform sky: horizons in N sectors, then the closed-form radiance.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="151" />
      <source>sky view factor,diffuse,illumination,ambient occlusion,horizon,openness,positive openness,negative openness,hillshade,relief,lidar,terrain,shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="157" />
      <source>Shades terrain as if lit by a uniform, overcast sky: every cell is as bright as the part of the sky it sees. Valleys, gullies, ditches and the foot of cliffs darken, ridges and plains stay bright, and there is no light direction to choose. This is the Horizon Technique of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination' (section 3.2).
How: the horizon of every cell is found in SECTORS azimuth sectors by an exact convex-hull line sweep (time independent of the search radius), then the radiance of the visible sky is summed in closed form. Output V (float32): 1 on an open horizontal plain, (1 + cos slope)/2 on an open plane, lower where terrain hides the sky. Optional outputs: the sky-view factor (visible fraction of the sky, 0..1), the cosine-weighted sky-view factor of a horizontal surface (SKY_VIEW_COSINE, UMEP's and SOLWEIG's SVF), the horizon angle of each sector (degrees, one band per sector), horizons for GRASS r.sun (HORIZONS_GRASS: a folder of r.horizon's maps, radians, counter-clockwise from east, every HORIZON_STEP degrees), and positive and negative openness (Yokoyama et al. 2002: the mean over the sectors of 90 degrees minus the horizon angle, of the surface and of the surface upside down, within the search radius, which they depend on; negative openness is a second sweep). V itself may be skipped when another output is asked for (its radiance terms are then not summed; the horizons, most of the time, are still needed).
When to use which: this algorithm is the accurate and fast default, and the only one with sky-view factor, horizons and openness. 'Diffuse sky shade (multi-hillshade)' is the paper's GIS recipe (a weighted sum of many hillshades with shadows): use it to reproduce the paper or to compare; it is slower and bands at low source counts. 'Hillshade with cast shadows' is a single sun, to blend with V.
Settings: SECTORS 16 is a preview, 32 is within 0.002 of a dense reference on natural terrain, 48 (default) also on urban lidar. Search radius 0 (default) is automatic: terrain farther away cannot change V by more than the tolerance. Albedo 0..1 scales V; interreflection uses Stewart &amp; Langer's rho V / (1 - rho (1 - V)). A point-shadow weight of 0.2 adds the paper's 4 : 1 point shadows (its Figures 7(b) and 8(b)).
Sky (SKY): uniform by default; also the CIE overcast sky, cos^n spots (soft shadows) and coloured sources (a 3-band red, green, blue output), e.g. 'overcast:0.3;spot:315,45,50,1'.
Edges and nodata: terrain beyond the raster edge is unknown and taken as open sky, so a band as wide as the search radius along the edges may come out too bright. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/horizon.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="224" />
      <source>no output is asked for</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="225" />
      <source>Give a file (or a temporary output) for {OUTPUT}, or for one of {others}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="242" />
      <location filename="../algorithms/horizonprofile.py" line="133" />
      <location filename="../algorithms/multihillshade.py" line="126" />
      <location filename="../algorithms/pointshade.py" line="80" />
      <source>as given</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="244" />
      <source>automatic: relief {relief:.1f} m, steepest facet {steepest:.1f} deg{nodata}, tolerance {tolerance:g}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="248" />
      <source> (nodata: taken as 90)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="253" />
      <source>Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}; point shadow at azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="256" />
      <source>Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="257" />
      <source>{radius:.0f} m, full resolution to {near:.0f} m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="259" />
      <location filename="../algorithms/multihillshade.py" line="135" />
      <location filename="../algorithms/plan_messages.py" line="72" />
      <location filename="../algorithms/pointshade.py" line="79" />
      <source>{radius:.0f} m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="260" />
      <location filename="../algorithms/horizonprofile.py" line="132" />
      <location filename="../algorithms/multihillshade.py" line="135" />
      <location filename="../algorithms/pointshade.py" line="79" />
      <source>whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="263" />
      <source>Horizon search: {method}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="268" />
      <source>Sky: {spec}; {sweeps} sectors swept ({n_sectors} refined across narrow spots).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="277" />
      <source>Horizons and openness from the {n_sectors} equal sectors: {resweep} of them swept again (the sky's refinement cut them).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="283" />
      <source>Horizons for GRASS r.sun: {n} directions every {step} deg counter-clockwise from east, {first} ... {last}; use r.sun horizon_basename={basename} horizon_step={step}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="297" />
      <source>Sky-view factor (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="298" />
      <source>Horizon angles (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="299" />
      <source>Positive openness (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="300" />
      <source>Negative openness (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="301" />
      <source>Sky-view factor, cosine-weighted (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="302" />
      <source>Horizons for GRASS r.sun (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="304" />
      <source>, {n_sectors} sectors</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="44" />
      <source>Horizon profile at points</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="47" />
      <source>The horizon's elevation and distance in every direction at each point: a table for pvlib, PVGIS and site reports.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="51" />
      <source>horizon,horizon profile,skyline,pv,photovoltaic,solar,pvlib,pvgis,far horizon,shading,site,terrain</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="56" />
      <source>The horizon of each point of POINTS in AZIMUTHS directions (k 360 / AZIMUTHS degrees clockwise from north, north first), from the elevation layer: the elevation angle of the highest terrain seen along each direction and the distance to it. The horizon is that of the DEM cell holding the point, seen from the cell's centre and height, exact over the grid-line surface the raster algorithm models (each ray marched on its own, to the search radius).
Output: a table (no geometry), one row per point and azimuth: point_id (the input feature's id), azimuth (degrees clockwise from north), elevation (degrees above the horizontal; negative where the terrain only falls away), distance (metres to the terrain that sets it), part (the part of a multipoint, 0 for a point). Elevation and distance are empty where nothing lies ahead (the DEM's edge). Optional: an HTML page with a polar plot per point.
POINTS may be in any CRS (reprojected to the DEM's); multipoints are split. Points off the DEM or on nodata are named in a warning and give no rows.
Search radius 0 (default) is automatic, as in 'Diffuse sky shade (horizon)'; earth curvature is modelled where it matters over that reach (the log says).
pvlib: read the table (e.g. with pandas), keep one point_id, and pass its elevations by azimuth as the horizon profile (help/horizonprofile.html).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="78" />
      <source>Points</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="79" />
      <source>The sites: a point layer in any CRS (reprojected to the DEM's); multipoints are split into their parts.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="82" />
      <source>Azimuths</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="85" />
      <source>Directions per point, 4..36000, default 360 (every degree; PVGIS serves 48, every 7.5 degrees): azimuths k 360 / AZIMUTHS clockwise from north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="89" />
      <location filename="../core/run/parameters.py" line="121" />
      <source>Search radius (m; 0 = automatic)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="91" />
      <source>How far to look for the horizon, metres, &gt;= 0, default 0 = automatic from the scene's relief, as 'Diffuse sky shade (horizon)' chooses it (the whole raster where that spans it). Give a radius to include or leave out distant terrain.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="96" />
      <source>Horizon profile</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="98" />
      <source>A table without geometry: point_id, azimuth (deg clockwise from north), elevation (deg above the horizontal), distance (m), part.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="102" />
      <source>Horizon plots (HTML)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="102" />
      <location filename="../algorithms/settingsreport.py" line="266" />
      <source>HTML files (*.html)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="104" />
      <source>Optional: an HTML page with one polar plot per point (inline SVG: zenith at the centre, the horizontal at the rim, north up); not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="112" />
      <source>{n} azimuths is outside 4..{max}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="113" />
      <source>Use 360 (every degree) or 48 (PVGIS's 7.5 degrees).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="116" />
      <source>the point layer could not be opened</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="117" />
      <source>Choose a readable point layer.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="130" />
      <source>Search radius: {radius} ({how}); earth curvature {curvature}; {n} point(s), {az} azimuths.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="132" />
      <source>{r:.0f} m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="133" />
      <source>automatic</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="134" />
      <location filename="../algorithms/multihillshade.py" line="115" />
      <location filename="../algorithms/tiled.py" line="211" />
      <source>on</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="134" />
      <location filename="../algorithms/multihillshade.py" line="115" />
      <location filename="../algorithms/tiled.py" line="211" />
      <source>off</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="142" />
      <source>the output table could not be created</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="143" />
      <source>Choose another file or format.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="164" />
      <source> (no terrain around it)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="173" />
      <source>{POINTS}: {n} point(s) on nodata of {INPUT}, no rows for them</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="177" />
      <source>none of the {n} point(s) on the DEM lies on valid terrain of {INPUT}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="180" />
      <source>Give points over the DEM's valid cells (in any CRS; they are reprojected), or choose another band.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="187" />
      <source>{n} profile(s) of {az} azimuths in {clock}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="195" />
      <source>the point layer has no features</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="196" />
      <location filename="../algorithms/horizonprofile.py" line="230" />
      <source>Give a layer with at least one point.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="202" />
      <source>its CRS {crs} cannot be transformed to the DEM's {dem}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="205" />
      <source>Reproject the points to the DEM's CRS first.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="207" />
      <source>the {which} has no CRS, so the points cannot be placed on the DEM</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="209" />
      <source>point layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="209" />
      <source>elevation layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="210" />
      <source>Set the layer's CRS (Layer Properties &gt; Source).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="229" />
      <source>the point layer's features have no points</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="239" />
      <source>{POINTS}: {n} point(s) off the DEM, no rows for them</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="242" />
      <source>{POINTS}: {n} point(s) could not be transformed to the DEM's CRS, no rows for them</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="246" />
      <source>none of the {n} point(s) lies on {INPUT}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="248" />
      <source>Give points over the DEM (in any CRS; they are reprojected).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="258" />
      <source> and {n} more</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizonprofile.py" line="259" />
      <source>{message}: feature id {ids}{more}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="30" />
      <source>run Processing &gt; Toolbox &gt; SkyShade &gt; Install Numba for SkyShade (or qgis_process run {id}; or processing.run("{id}", {{}}))</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="33" />
      <source>{apt} and restart QGIS; or {run}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="54" />
      <source>Install Numba for SkyShade</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="57" />
      <source>Setup</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="64" />
      <source>numba,install,setup,dependencies,pip</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="68" />
      <source>Installs Numba, which SkyShade's algorithms need, into a folder of the QGIS profile, leaving QGIS's NumPy as it is.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="72" />
      <source>SkyShade's algorithms run on Numba. Where the Python that runs QGIS has none, this installs Numba and llvmlite (nothing else) with pip into a folder of its own in the QGIS profile, python/skyshade-deps, which SkyShade puts on Python's path when it loads: QGIS's NumPy is never replaced, and the Numba release is the newest built for the NumPy QGIS runs. It needs pip in QGIS's Python and a connection to PyPI. &lt;p&gt;On Debian and Ubuntu, prefer the distribution's package: sudo apt install python3-numba. Where Numba already imports, nothing is installed.&lt;/p&gt;&lt;p&gt;From the command line: qgis_process run skyshade:installnumba&lt;/p&gt;</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="94" />
      <source>Folder Numba is in</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="95" />
      <source>Numba version</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="100" />
      <source>Numba {version} already imports (from {path}); nothing to install.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="108" />
      <source>This system packages Numba for its NumPy ({apt}); installing with pip into {folder} instead.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="114" />
      <source>Numba could not be installed into {folder}: {exc}. Install it by hand (README, Installing into QGIS desktop){apt}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="118" />
      <source>; here: {apt}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="121" />
      <source>Numba {version} was installed into {folder} but does not import; remove the folder and install it by hand (README, Installing into QGIS desktop).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/installnumba.py" line="125" />
      <source>Numba {version} (llvmlite {llvmlite}) installed into {folder}; SkyShade's algorithms can run now.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/kernels.py" line="25" />
      <source>SkyShade needs Numba, which does not import here ({cause}): {hint}. How to install it elsewhere: above.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/kernels.py" line="50" />
      <source>First run in this QGIS session: loading the Numba kernels (from Numba's cache; compiled where it has none, on the first run only).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/kernels.py" line="58" />
      <source>Numba kernels: compiling, first run only…</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="32" />
      <location filename="../algorithms/multihillshade.py" line="157" />
      <location filename="../algorithms/settingsreport.py" line="159" />
      <location filename="../core/run/parameters.py" line="290" />
      <source>Diffuse sky shade (multi-hillshade)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="35" />
      <source>Terrain lit by a uniform sky: GDAL hillshades with cast shadows from N point sources, weighted by sky area and summed.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="39" />
      <source>sky view factor,diffuse,illumination,ambient occlusion,hillshade,multidirectional,shadow,relief,lidar,terrain,shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="45" />
      <source>Shades terrain as if lit by a uniform, overcast sky, with the GIS-based technique of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination' (section 3.1): the sky is sampled by point sources every pi/m in azimuth and inclination, plus one at the zenith; GDAL's hillshade under each source, times its cast shadows, is weighted by the area of sky the source stands for (equation 2) and summed.
Output V (float32) = sum w G / sum w sin(inclination): exactly 1 on an open horizontal plain for every count, (1 + cos slope)/2 on an open plane, comparable cell by cell with 'Diffuse sky shade (horizon)'.
When to use which: use this one to reproduce the paper's figures or to compare with its recipe. 'Diffuse sky shade (horizon)' computes the same V more accurately and faster, without banding, and also gives the sky-view factor; 'Hillshade with cast shadows' is a single sun.
Sources: (m - 1)^2 for an even m; the paper's Table 1 gives 25, 49, 81, 121 (15 deg spacing, default), 225 and 529 (7.5 deg). 121 removes most shadow artifacts; 529 is needed for smooth flats. Run time grows with the count. Cast shadows off gives the paper's shading without shadowing (every source lights every cell facing it).
Point shadow (optional, the paper's Figures 7(b) and 8(b)): the paper combines 'renderings from diffuse illumination and point shadowing using weights of four and one'; in the shadows 'the values are reduced by 20%' and 'areas outside of the shadows are unaffected'. So out = V (1 - w (1 - S)), S = 1 in light and 0 in the cast shadow of the source at the shadow azimuth and altitude; weight 0 (default) is off, 0.2 is the paper's 4 : 1.
Known limits of the technique: the zenith source is never shadowed, so the floors of canyons deeper than 90 deg - spacing come out too bright, by up to 2 (1 - cos spacing) cos slope (0.068 at 121 sources, 0.017 at 529); each source's shadow edge is a step of about pi/(2N) (banding: about 10 grey levels at 25 sources, 3 at 121, 1 at 529).
Sky (SKY): uniform by default; the overcast sky, cos^n spots and coloured sources weight the sources by the same sky as 'Diffuse sky shade (horizon)', so the two agree.
Edges and nodata: the shadow search reaches exactly as far as terrain could rise above the lowest source (relief / tan(lowest inclination)), so tiles reproduce an untiled run; terrain beyond the raster edge is taken as open sky. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/multihillshade.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="108" />
      <source>{count} point sources: {n_azimuths} azimuths every {spacing:g} deg x {n_rings} rings at {inclinations} deg, plus the zenith (weight {zenith_weight:.4f}); cast shadows {shadows}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="117" />
      <source>Sky: {spec}; the sources weighted by it.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="122" />
      <source>The raster is flat: nothing can cast a shadow.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="128" />
      <source>automatic: relief {relief:.1f} m over tan({lowest:g} deg), beyond which nothing can cast a shadow</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="133" />
      <location filename="../algorithms/pointshade.py" line="76" />
      <source>Shadow search radius: {radius} ({how}).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="139" />
      <source>Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g} (out = V (1 - {weight:g} (1 - S)); the paper's 4:1).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="142" />
      <source>Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g} (out = V (1 - {weight:g} (1 - S))).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="149" />
      <source>{renderings} source renderings ({count} sources x {n_tiles} tile(s)), {sweeps} horizon sweeps, {skipped} shadow masks skipped (rings above every horizon of their azimuth). Time {times}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="160" />
      <source>, {count} sources</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="71" />
      <source>{name}: '{out}' is a folder. Give a file name, e.g. {example}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="75" />
      <source>is a file, not a folder</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="75" />
      <source>does not exist</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="76" />
      <source>{name}: the folder '{directory}' {what}. Create the folder or choose another one.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="79" />
      <source>{name}: the folder '{directory}' is not writable. Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="82" />
      <source>{name}: '{out}' exists and cannot be overwritten. Choose another file name.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="87" />
      <source>{name}: SkyShade cannot write '.{ext}' rasters tile by tile. Save as .tif (GeoTIFF) or another of: {extensions}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="96" />
      <source>the output path is the input raster itself</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="97" />
      <source>writing '{file}' would overwrite '{read}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="99" />
      <source>{name}: {what}, which the run reads as {param}. Choose another file name; SkyShade never modifies its input.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="114" />
      <source>the same file</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="115" />
      <source>the same style or statistics file '{file}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="117" />
      <source>{name} and {other} would both write {what}. Give each output its own file name (not differing only in .tif/.tiff).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="137" />
      <source>SkyShade cannot write '.{ext}' rasters tile by tile</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="139" />
      <source>Save as .tif (GeoTIFF).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="150" />
      <source>cannot write into '{directory}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="151" />
      <source>Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="182" />
      <source>cannot create '{path}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="183" />
      <source>Check the path, the free space and the creation options.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="193" />
      <source>GDAL's {driver} driver cannot write a Float32 raster with '{options}' ({problem})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="196" />
      <source>Remove or correct the option (block sizes must be multiples of 16; JPEG holds only 8/12-bit bands: use COMPRESS=DEFLATE or LZW). Nothing was written.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="234" />
      <source>GDAL could not finish '{path}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="236" />
      <source>Check the free space and the creation options.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/outputs.py" line="284" />
      <source>Cannot write '{path}' ({exc}). Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="21" />
      <source>Cancelled.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="30" />
      <source>{TILE_SIZE} {tile_size} raised to {smallest} cells: with the far field's halo of {halo} cells on each side, {tile_size}-cell tiles would read up to {ratio:.0f} times the cells they compute (from this size on at most {max_ratio:.2f} times).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="36" />
      <source>{TILE_SIZE} {tile_size} raised to {smallest} cells: with a halo of {halo} cells on each side, {tile_size}-cell tiles would read up to {ratio:.0f} times the cells they compute (from this size on at most {max_ratio:.2f} times), and a run is kept to about {MAX_TILES} tiles (each has a fixed cost per sector or source).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="49" />
      <source>One tile: the whole raster is searched, not only the automatic radius of {radius:,.0f} m (on a tile without halo the unlimited sweep costs less than a search of that reach, and it is exact).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="56" />
      <source>search</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="56" />
      <source>shadow search</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="64" />
      <source>the band holds no valid height (all nodata)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="65" />
      <source>Choose another band or fix the raster's nodata value.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="67" />
      <source>heights x {Z_FACTOR} reach {height:.3g} m, beyond what the slope arithmetic can square ({MAX_HEIGHT:g} m)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="70" />
      <source>Give a smaller Z factor, or check the band's scale and nodata value.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="73" />
      <source>the whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="74" />
      <source>a {what} radius of {shown} needs tiles of {biggest:,} cells (~{gigabytes:.0f} GB)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="78" />
      <source>Give a smaller radius in metres, or a TILE_SIZE above 0.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="79" />
      <source>Give a smaller radius in metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="91" />
      <source>Cancelled: the incomplete output was deleted and nothing was loaded.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/plan_messages.py" line="92" />
      <source>Cancelled: the output is incomplete and was not loaded.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="22" />
      <location filename="../algorithms/pointshade.py" line="89" />
      <location filename="../core/run/parameters.py" line="316" />
      <source>Hillshade with cast shadows</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="25" />
      <source>GDAL's hillshade from one point source, with the cells in its cast shadows darkened.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="29" />
      <source>hillshade,shadow,cast shadow,point source,illumination,relief,terrain,shading,lidar</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="34" />
      <source>A hillshade from one point source (a sun) with cast shadows: the point-source illumination of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination', Figures 7(c,d) and 8(c,d). GDAL's hillshade (Horn's normals) gives cos(gamma), the cosine between the surface normal and the source, 0 where the cell faces away; cells in the source's cast shadow (the source below the cell's horizon, found by an exact horizon sweep) are darkened by a fraction.
Output (float32, 0..1, 1 = lit head-on): cos(gamma) (1 - d (1 - S)), S = 1 lit, 0 in cast shadow. The paper: 'In those areas [the shadows], the values are reduced by 20%' (d = 0.2, the default) and 'Areas outside of the shadows are unaffected'. d = 0: a plain hillshade; d = 1: shadows black. Unlike GDAL's Byte hillshade the shading is decoded, (B - 1)/254, so it blends directly with the diffuse sky shade V (see the example model help/relief_composite.model3).
When to use which: a sun gives directional relief and long shadows but leaves the side away from it dark and can invert relief; 'Diffuse sky shade (horizon)' has no direction and is the accurate default; 'Diffuse sky shade (multi-hillshade)' sums many of these hillshades over the sky, as in the paper.
Edges: the search for shadows reaches as far as terrain could rise above the source (relief / tan(altitude)); terrain beyond the raster edge is taken as open sky. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/pointshade.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="80" />
      <source>relief / tan(altitude)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="85" />
      <source>{shaded:,} cells in cast shadow ({share:.1f} %). Time {times}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/qgis_parameters.py" line="92" />
      <source>{param}: {problem}. {fix}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/samples_widget.py" line="32" />
      <source>Table 1, {spacing:g} deg spacing, the paper's choice (default)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/samples_widget.py" line="35" />
      <source>Table 1, {spacing} deg spacing</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/samples_widget.py" line="41" />
      <source>{count} ({note})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="153" />
      <source>No tried setting meets a mean error of {target:g}; use the horizon algorithm with 128 sectors or more, or relax the target.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="160" />
      <source>Use &lt;b&gt;{algorithm}&lt;/b&gt; with &lt;b&gt;{parameter} = {best_setting}&lt;/b&gt;: mean error {best_mean_error:.4f}, 99th percentile {best_p99_error:.4f}; predicted time for the whole raster on this machine {best_seconds:.2f} s.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="170" />
      <source>the whole raster (the automatic radius, {radius:,.0f} m, reaches beyond the raster's diagonal, {diagonal:,.0f} m)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="174" />
      <source>{radius:,.0f} m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="218" />
      <source>Sky shade settings report</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="221" />
      <source>Times both methods at several settings on a sample of your DEM and recommends one.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="224" />
      <source>benchmark,accuracy,sectors,samples,report,sky view factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="229" />
      <source>Model no more than the scene needs: runs the horizon algorithm (8 to 128 sectors) and the multi-hillshade algorithm (25 to 529 sources) on a representative sample window of the DEM, scores each against the exact V of a few hundred of its cells (an exact ray march per cell), and writes an HTML report with the time-against-error chart, the automatic search radius and the fastest setting that meets the error target.

Error target: mean |V error| (V is 1 on an open plain; 0.002 = half a grey level); the 99th percentile may be at most 5 times it.
Extent (optional): where to take the sample from.
Sample size: cells on a side of the sample window (50..1000; bigger is more representative and slower).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="244" />
      <source>Sample from this extent</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="245" />
      <source>Optional: the part of the DEM to take the sample window from (at least 8 x 8 cells of it); empty = the whole DEM. Choose terrain typical of what you will shade: the recommendation holds for terrain like the sample's.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="250" />
      <source>Error target (mean |V error|)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="252" />
      <source>The largest mean |V error| against the reference that a recommended setting may have, 0.0001..0.1, default 0.002 (half a grey level of 8 bits; V is 1 on an open plain); its 99th percentile may be at most 5 times it.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="257" />
      <source>Sample size (cells on a side)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="259" />
      <source>Cells on a side of the sample window, 50..1000, default 200. Bigger is more representative and slower: every setting runs on the whole window (time grows with its area; 128 sectors and 529 sources take the longest), the exact ray march that scores them on 500 of its cells only with its side.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="266" />
      <source>Settings report</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="267" />
      <source>The HTML report: the time-against-error chart of every setting tried, the automatic search radius and the recommended method and setting.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="270" />
      <source>Recommended setting</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="271" />
      <source>Recommended method</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="272" />
      <source>Automatic search radius (m)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="274" />
      <source>Predicted seconds of the recommended setting on the whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="290" />
      <source>the extent covers fewer than 8 x 8 cells of the DEM</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="291" />
      <source>Draw a larger extent over the DEM, or leave it empty.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="296" />
      <source>no valid height in the chosen area</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="297" />
      <source>Choose another extent or band.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="298" />
      <source>Timing {n_settings} settings on a sample of up to {size} x {size} cells, scored against an exact ray march on up to {SCORED_CELLS} of them.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="315" />
      <source>Choose an extent with more valid cells.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="318" />
      <source>  {label:28s} {seconds:7.3f} s  mean {mean_error:.4f}  p99 {p99_error:.4f}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="336" />
      <source>Recommended: {recommended}; automatic radius {auto_radius:.0f} m. Done in {clock}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="338" />
      <source>{label}, predicted {seconds:.2f} s on the whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="340" />
      <source>none meets the target</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="29" />
      <source>GDAL cannot read '{source}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="40" />
      <source>no elevation layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="40" />
      <source>Choose a raster layer.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="48" />
      <source>Save the layer as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="51" />
      <source>band {band} does not exist</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="52" />
      <source>Choose a band from 1 to {band_count}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="60" />
      <source>{INPUT}: band {band} holds scaled values: heights = {scale:g} x value + {offset:g}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="75" />
      <source>{INPUT}: the raster has no georeferencing; cells are taken as 1 m squares, row 0 north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="79" />
      <source>{INPUT}: the layer has no CRS; cell sizes are taken as metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="93" />
      <source>GDAL cannot read rows {r0}-{last_row} of '{source}' ({exc}); the file is truncated or damaged</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="96" />
      <source>Restore the file or export the layer again (Raster &gt; Conversion &gt; Translate), then run again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="99" />
      <source>GDAL returned no data for rows {r0}-{last_row} of '{source}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/sources.py" line="102" />
      <source>Restore the file or export the layer again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="103" />
      <source>GDAL's hillshade failed: {exc}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="208" />
      <source>{n_tiles} tile(s) of at most {biggest:,} cells (halo included); earth curvature {curvature}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="216" />
      <source>Far-field pyramid: {levels} level(s), {mib:,.1f} MiB, read in {clock}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="220" />
      <source>Its first level ({mib:,.1f} MiB whole) is not held: each tile makes its window of it from its own read.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="236" />
      <source>Done in {clock}: {cols} x {rows} cells{done}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="92" />
      <source>Elevation layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="92" />
      <source>A DEM (DTM or lidar DSM), heights in metres, on a north-up grid. Projected rasters use their cell size in metres; geographic (degree) rasters get a metric cell size per row.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="98" />
      <source>Band number</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="98" />
      <source>The band holding the heights, default 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="100" />
      <source>Z factor (vertical exaggeration)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="100" />
      <source>Multiplies heights before anything else; &gt; 0, default 1 (heights as they are). The paper used 5 for a mountain range.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="104" />
      <source>Tile size (cells; 0 = whole raster)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="104" />
      <source>Rows and columns of a tile, default 1024; each tile is read with a halo as wide as the search radius, so tiles reproduce an untiled run. Smaller tiles use less memory (sizes below 4 halos, 16 cells, or a 64th of the raster are raised and evened out, said in the log); 0 processes the raster in one piece.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="111" />
      <source>Creation options</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="111" />
      <source>GDAL creation options separated by |, e.g. COMPRESS=DEFLATE|PREDICTOR=3. Default for GeoTIFF: COMPRESS=DEFLATE|PREDICTOR=3|TILED=YES.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="115" />
      <source>Diffuse sky shade</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="115" />
      <source>Float32 raster on the input's grid; nodata (-9999) where the input is nodata. Written under a temporary name and renamed when the run succeeds, so a failed run leaves the previous file. Loads with a fixed grayscale stretch, the same in every run (V: black 0.5 to white 1; a .qml beside a GeoTIFF keeps it).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="121" />
      <source>How far to look for the horizon, metres, &gt;= 0, default 0 = automatic from the scene's relief and the tolerance. A radius larger than the raster searches it all; a smaller one is faster but misses distant terrain.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="126" />
      <source>Shadow search radius (m; 0 = automatic, exact)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="127" />
      <source>Point-shadow weight (0 = off; 0.2 = the paper's 4:1)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="128" />
      <source>Darkens the point source's cast shadows: out = V (1 - w (1 - S)), S = 1 lit, 0 in shadow. 0..1, default 0 (off); 0.2 is the paper's 4 : 1 (Figures 7(b), 8(b)).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="133" />
      <source>Point-shadow azimuth (degrees clockwise from north)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="134" />
      <source>Direction of the point source, degrees clockwise from north, 0..360, default 315 (north-west). Used only when the weight is above 0.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="139" />
      <source>Point-shadow altitude (degrees above the horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="140" />
      <source>Height of the point source above the horizon, degrees, above 0 and at most 90, default 45. Lower sources cast longer shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="147" />
      <source>The sky that lights the terrain (the paper's section 2.1), one line of text; default 'uniform' (the paper's uniform sky, unchanged numbers). Components joined by ';': 'uniform[:WEIGHT]'; 'overcast[:WEIGHT]', the CIE standard overcast sky (radiance (1 + 2 sin(elevation))/3 of the zenith's: brighter overhead); 'spot:AZIMUTH,ALTITUDE,N[,WEIGHT]', a cos^N spot (azimuth 0..360 deg clockwise from north, altitude 0..90 deg, N 1..10000: 10 is a broad glow, 400 a sun about 3 deg wide; soft shadows); any component may end with ',rgb=R/G/B' (numbers &gt;= 0) and then the output has 3 bands, red, green and blue. WEIGHT (&gt;= 0, default 1) is the share of an open plain's light, so an open horizontal plain is 1 under every sky, per band. Examples: 'overcast', 'spot:315,45,50', 'overcast:0.3;spot:315,45,50,1', 'overcast:0.2;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1'. Sectors across a narrow spot are subdivided (SECTORS is the base count).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="161" />
      <source>Sky (uniform, overcast, spots, colours)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="166" />
      <source>Centre ray (unbiased)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="166" />
      <source>Mean of 4 sub-rays</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="167" />
      <source>Maximum of 4 sub-rays (paper; biased dark)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="171" />
      <source>Azimuth sectors</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="171" />
      <source>Number of azimuth sectors, 4..1024, default 48 (mean error within 0.002 of a dense reference on mountains and urban lidar alike); 32 is enough for natural terrain, 16 is a preview. Time grows in proportion.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="177" />
      <source>Horizon of a sector</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="177" />
      <source>0 (default): the horizon of the ray at the sector's centre, unbiased. 1: the mean of 4 sub-rays. 2: the maximum of 4 sub-rays, as in the paper (biased dark: by 0.025 at 48 sectors, 0.038 at 32, on the floor of a canyon as deep as wide). 1 and 2 cost 4 sweeps per sector.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="185" />
      <source>Albedo (0..1)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="185" />
      <source>Reflectance scaling the output, 0..1, default 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="188" />
      <source>Albedo raster (0..1, same grid; overrides the constant)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="189" />
      <source>Optional reflectance per cell, 0..1 (values outside are clipped; nodata and NaN cells give nodata), on exactly the DEM's grid and CRS (Raster &gt; Align rasters). Overrides the constant albedo.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="194" />
      <source>Interreflection (Stewart and Langer)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="194" />
      <source>Off (default): direct sky light only. On: light reflected by the surrounding terrain too, rho V / (1 - rho (1 - V)); with albedo 1 every cell becomes 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="198" />
      <source>Tolerance of the automatic radius (V units)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="198" />
      <source>How much terrain beyond the automatic radius may still change V, 0.00001..0.1, default 0.002 (half a grey level of 8 bits). Smaller is a larger radius.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="204" />
      <source>Optional when another output (SKY_VIEW, HORIZONS, POSITIVE_OPENNESS, NEGATIVE_OPENNESS, SKY_VIEW_COSINE, HORIZONS_GRASS) is given: skipped, V and its radiance terms are not computed (the horizons, most of the run's time, still are; help/benchmarks.md has the saving).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="209" />
      <source>Sky-view factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="209" />
      <source>Optional: the visible fraction of the sky hemisphere, 0..1 (float32); not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="213" />
      <source>Sky-view factor, cosine-weighted (horizontal surface)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="214" />
      <source>Optional: the cosine-weighted sky-view factor of a horizontal surface, 0..1 (float32): the share of a uniform sky's diffuse light that a level receiver gets, (1/2 pi) int cos^2(max(horizon, 0)) dphi (the SVF of urban climate models: UMEP, SOLWEIG; Oke's canyon formula). 1 on an open plain, 0.447 on the floor of a long street canyon as deep as wide. Not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="222" />
      <source>Horizon angles (degrees, one band per sector)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="222" />
      <source>Optional: the horizon angle of each sector, degrees above the horizontal (band i: azimuth (i - 1/2) 360 / SECTORS); not created unless a path is given. Large: SECTORS bands.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="227" />
      <source>Positive openness (degrees)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="227" />
      <source>Optional: Yokoyama's positive openness, degrees (float32): the mean over the SECTORS directions of 90 minus the horizon angle within the search radius (Yokoyama's L; it depends on RADIUS). 90 on any open plane, less in valleys and pits, more than 90 on ridges and peaks (0..180). Loads black at 60 to white at 95 (RVT's stretch); not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="234" />
      <source>Negative openness (degrees)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="234" />
      <source>Optional: Yokoyama's negative openness, degrees (float32): the positive openness of the surface upside down (-z), i.e. 90 plus the mean lowest elevation angle within the search radius. 90 on any open plane, less on ridges and peaks, more in valleys and pits (0..180). A second sweep (about doubles the run time); not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="241" />
      <source>Horizons for GRASS r.sun (folder, one GeoTIFF per direction)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="242" />
      <source>Optional: a folder (created if missing) of the horizon heights as GRASS's r.horizon writes them, for r.sun's horizon_basename and horizon_step: one float32 GeoTIFF per direction, named BASENAME_ANGLE.tif as r.horizon names its maps (horangle_000.tif, horangle_015.tif; a step of 7.5: horangle_007_5.tif), ANGLE degrees counter-clockwise from east (0 = east, 90 = north), heights in radians above the horizontal, 0..pi/2 (never below 0: r.sun keeps heights in unsigned bytes and takes a negative one for a near-vertical horizon). Each direction is one more exact sweep. Link them into GRASS under the same names (r.external) and run r.sun horizon_basename=BASENAME horizon_step=STEP. Not created unless a folder is given; files of the same names there are replaced.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="254" />
      <source>Direction step of the GRASS horizons (degrees)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="255" />
      <source>r.horizon's and r.sun's step between directions, degrees, 1..90, default 15 (24 maps); 360 / step must be a whole number and the step have at most 4 decimals (7.5, 2.8125). Give r.sun the same horizon_step, written the same way (15, not 15.0: r.sun reads the names' decimals from it). Used only with HORIZONS_GRASS.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="263" />
      <source>Basename of the GRASS horizons</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="263" />
      <source>The maps' basename, r.sun's horizon_basename: a letter, then letters, digits or underscores, default 'horangle'. Used only with HORIZONS_GRASS.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="274" />
      <source>Number of point sources</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="274" />
      <source>(m - 1)^2 for an even m: {COUNTS_TEXT} (Table 1), up to {MAX_SAMPLES}; default {DEFAULT_SAMPLES}. 121 is the paper's 15 deg spacing; 529 for smooth flats. Time grows with the count.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="280" />
      <source>Cast shadows of every source</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="280" />
      <source>On (default): each source lights only the cells that see it. Off: the shading without shadowing (paper section 2), faster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="285" />
      <source>Metres, &gt;= 0, default 0 = automatic: relief / tan(lowest source), beyond which nothing can cast a shadow. A smaller radius is faster but misses long shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="297" />
      <source>Azimuth of the light (degrees clockwise from north)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="298" />
      <source>Direction the light comes from, degrees clockwise from north, 0..360, default 315 (north-west, the cartographic convention).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="301" />
      <source>Altitude of the light (degrees above the horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="302" />
      <source>Height of the light above the horizon, degrees, above 0 and at most 90, default 45. Lower lights cast longer shadows (and take longer).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="306" />
      <source>Shadow darkening (fraction; the paper's 0.2 = 20 %)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="307" />
      <source>Cells in cast shadow are multiplied by 1 - this fraction; 0..1, default 0.2 (the paper's 20 %). 0: no shadows (a plain hillshade), 1: black shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="312" />
      <source>Metres, &gt;= 0, default 0 = automatic: relief / tan(altitude), beyond which nothing can cast a shadow. A smaller radius is faster but cuts long shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="428" />
      <source>{zf} is not a usable vertical exaggeration</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="429" />
      <source>Give a positive number (1 = heights as they are).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="431" />
      <source>{zf:g} exaggerates heights beyond what can be computed (the slopes' squares overflow)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="433" />
      <source>Give at most {MAX_Z_FACTOR:g} (1 = heights as they are; the paper used 5).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="444" />
      <source>{n_sectors} sectors is outside 4..{MAX_SECTORS}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="445" />
      <source>Use {DEFAULT_SECTORS} for general work, 32 for natural terrain.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="450" />
      <source>{radius} m is not a finite distance</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="450" />
      <source>Give 0 for the automatic radius or a distance in metres (one larger than the raster searches it all).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="454" />
      <source>{radius} m is negative</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="454" />
      <source>Give 0 for the automatic radius or a distance in metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="459" />
      <source>a step of {step:g} degrees gives no set of r.horizon directions ({why})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="460" />
      <source>Give a step that divides 360 (15, 10, 7.5, 5) and is at least 1 degree.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="465" />
      <source>'{basename}' is not a GRASS raster name</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="465" />
      <source>Give a letter, then letters, digits or underscores (at most 100), e.g. 'horangle'.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="469" />
      <source>{w} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="469" />
      <source>Give 0 (off), 0.2 (the paper's 4:1) or another fraction.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="473" />
      <source>{alt} deg casts no usable shadow</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="473" />
      <source>Give an altitude above 0 and at most 90 degrees (the paper used 45-50).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="477" />
      <location filename="../core/run/parameters.py" line="483" />
      <source>{az} is outside 0..360</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="477" />
      <source>Give degrees from north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="480" />
      <source>{albedo} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="480" />
      <source>Give a reflectance from 0 to 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="483" />
      <source>Give degrees clockwise from north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="486" />
      <source>{alt} deg is not a light above the horizon</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="486" />
      <source>Give an altitude above 0 and at most 90 degrees (45 is usual).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="494" />
      <source>{d} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="494" />
      <source>Give the fraction by which shadows are darkened (the paper's 0.2).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="536" />
      <source>{n} sources cannot be spread evenly over the sky</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="537" />
      <source>Give (m - 1)^2 sources for an even m &gt;= 4: {COUNTS_TEXT} (the paper's Table 1; 121 removes most shadow artifacts, 529 also smooths flats), or 9, 169, 289, ... up to {MAX_SAMPLES}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="551" />
      <source>{spec} is not a sky ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="551" />
      <source>Write e.g. 'uniform', 'overcast' or 'spot:315,45,50,1' (see the help of SKY).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="557" />
      <source>Give fewer spots or wider ones (a lower N), or fewer SECTORS.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="558" />
      <source>Give fewer spots or wider ones (a lower N).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="590" />
      <source>Lower the spots' exponents N.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../core/run/parameters.py" line="591" />
      <source>See the help of SKY.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../skyshade_plugin.py" line="71" />
      <source>needs Numba, which the Python running QGIS lacks: {hint}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../skyshade_plugin.py" line="73" />
      <source>Install Numba</source>
      <translation type="unfinished" />
    </message>
  </context>
</TS>
