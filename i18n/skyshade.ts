<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1">
  <context>
    <name>SkyShade</name>
    <message>
      <location filename="../algorithms/common.py" line="70" />
      <source>Elevation layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="71" />
      <source>A DEM (DTM or lidar DSM), heights in metres, on a north-up grid. Projected rasters use their cell size in metres; geographic (degree) rasters get a metric cell size per row.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="77" />
      <source>Band number</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="78" />
      <source>The band holding the heights, default 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="81" />
      <source>Z factor (vertical exaggeration)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="83" />
      <source>Multiplies heights before anything else; &gt; 0, default 1 (heights as they are). The paper used 5 for a mountain range.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="90" />
      <source>Creation options</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="93" />
      <source>GDAL creation options separated by |, e.g. COMPRESS=DEFLATE|PREDICTOR=3. Default for GeoTIFF: COMPRESS=DEFLATE|PREDICTOR=3|TILED=YES.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="97" />
      <source>Float32 raster on the input's grid; nodata (-9999) where the input is nodata. Written under a temporary name and renamed when the run succeeds, so a failed run leaves the previous file. Loads with a fixed grayscale stretch, the same in every run (V: black 0.5 to white 1; a .qml beside a GeoTIFF keeps it).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="106" />
      <source>Tile size (cells; 0 = whole raster)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="108" />
      <source>Rows and columns of a tile, default 1024; each tile is read with a halo as wide as the search radius, so tiles reproduce an untiled run. Smaller tiles use less memory (sizes below 4 halos, 16 cells, or a 64th of the raster are raised, said in the log); 0 processes the raster in one piece.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="120" />
      <source>Point-shadow weight (0 = off; 0.2 = the paper's 4:1)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="122" />
      <source>Darkens the point source's cast shadows: out = V (1 - w (1 - S)), S = 1 lit, 0 in shadow. 0..1, default 0 (off); 0.2 is the paper's 4 : 1 (Figures 7(b), 8(b)).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="127" />
      <source>Point-shadow azimuth (degrees clockwise from north)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="129" />
      <source>Direction of the point source, degrees clockwise from north, 0..360, default 315 (north-west). Used only when the weight is above 0.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="133" />
      <source>Point-shadow altitude (degrees above the horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="135" />
      <source>Height of the point source above the horizon, degrees, above 0 and at most 90, default 45. Lower sources cast longer shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="151" />
      <source>{w} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="152" />
      <source>Give 0 (off), 0.2 (the paper's 4:1) or another fraction.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="154" />
      <source>{alt} deg casts no usable shadow</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="156" />
      <source>Give an altitude above 0 and at most 90 degrees (the paper used 45-50).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="158" />
      <location filename="../algorithms/pointshade.py" line="94" />
      <source>{az} is outside 0..360</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="159" />
      <source>Give degrees from north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="166" />
      <source>{radius} m is not a finite distance</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="168" />
      <source>Give 0 for the automatic radius or a distance in metres (one larger than the raster searches it all).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="170" />
      <source>{radius} m is negative</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="171" />
      <source>Give 0 for the automatic radius or a distance in metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="178" />
      <source>{Z_FACTOR}: {zf} is not a usable vertical exaggeration. Give a positive number (1 = heights as they are).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="182" />
      <source>{Z_FACTOR}: {zf:g} exaggerates heights beyond what can be computed (the slopes' squares overflow). Give at most {MAX_Z_FACTOR:g} (1 = heights as they are; the paper used 5).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="191" />
      <source>{param}: {problem}. {fix}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="213" />
      <source>{INPUT}: the elevation layer could not be opened. Choose a readable raster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="217" />
      <source>{BAND}: band {band} does not exist; the layer has {band_count} band(s). Choose a band from 1 to {band_count}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="228" />
      <source>{INPUT}: GDAL cannot read '{source}' ({exc}). Save the layer as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="235" />
      <source>{INPUT}: {problem}. {fix}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="243" />
      <source>Warp it to a north-up grid first (Raster &gt; Projections &gt; Warp).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="261" />
      <source>the geotransform holds non-finite numbers</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="261" />
      <location filename="../algorithms/common.py" line="265" />
      <location filename="../algorithms/common.py" line="275" />
      <source>Check the raster's georeferencing.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="263" />
      <source>the raster has a rotated or sheared geotransform</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="265" />
      <source>the raster's cell size is 0</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="267" />
      <source>the raster runs east to west (negative pixel width)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="269" />
      <source>the raster is south-up (positive pixel height)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="274" />
      <source>latitudes beyond +-90 degrees in a geographic raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="278" />
      <source>the raster reaches a pole, where east-west cells shrink to 0 m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="279" />
      <source>Reproject it to a polar projection (e.g. EPSG:3413 or 3031).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="390" />
      <source>{name}: '{out}' is a folder. Give a file name, e.g. {example}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="394" />
      <source>is a file, not a folder</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="394" />
      <source>does not exist</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="395" />
      <source>{name}: the folder '{directory}' {what}. Create the folder or choose another one.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="398" />
      <source>{name}: the folder '{directory}' is not writable. Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="401" />
      <source>{name}: '{out}' exists and cannot be overwritten. Choose another file name.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="406" />
      <source>{name}: SkyShade cannot write '.{ext}' rasters tile by tile. Save as .tif (GeoTIFF) or another of: {extensions}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="415" />
      <source>the output path is the input raster itself</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="416" />
      <source>writing '{file}' would overwrite '{read}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="418" />
      <source>{name}: {what}, which the run reads as {param}. Choose another file name; SkyShade never modifies its input.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="432" />
      <source>the same file</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="433" />
      <source>the same style or statistics file '{file}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="435" />
      <source>{name} and {other} would both write {what}. Give each output its own file name (not differing only in .tif/.tiff).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="456" />
      <source>Cancelled.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="458" />
      <source>the band holds no valid height (all nodata)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="459" />
      <source>Choose another band or fix the raster's nodata value.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="461" />
      <source>heights x {Z_FACTOR} reach {height:.3g} m, beyond what the slope arithmetic can square ({MAX_HEIGHT:g} m)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="464" />
      <source>Give a smaller Z factor, or check the band's scale and nodata value.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="469" />
      <source>search</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="492" />
      <source>{TILE_SIZE} {tile_size} raised to {smallest} cells: with a halo of {halo} cells on each side, {tile_size}-cell tiles would read up to {ratio:.0f} times the cells they compute (from this size on at most {max_ratio:.2f} times), and a run is kept to about {MAX_TILES} tiles (each has a fixed cost per sector or source).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="506" />
      <location filename="../algorithms/horizon.py" line="278" />
      <location filename="../algorithms/multihillshade.py" line="182" />
      <location filename="../algorithms/pointshade.py" line="125" />
      <source>{radius:.0f} m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="507" />
      <source>the whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="508" />
      <source>a {what} radius of {shown} needs tiles of {biggest:,} cells (~{gigabytes:.0f} GB)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="512" />
      <source>Give a smaller radius in metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="513" />
      <source>{n_tiles} tile(s) of at most {biggest:,} cells (halo included); earth curvature {curvature}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="516" />
      <location filename="../algorithms/multihillshade.py" line="160" />
      <source>on</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="516" />
      <location filename="../algorithms/multihillshade.py" line="160" />
      <source>off</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="528" />
      <source>Cancelled: the incomplete output was deleted and nothing was loaded.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="529" />
      <source>Cancelled: the output is incomplete and was not loaded.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="538" />
      <source>no elevation layer</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="538" />
      <source>Choose a raster layer.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="549" />
      <location filename="../algorithms/horizon.py" line="97" />
      <source>GDAL cannot read '{source}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="551" />
      <source>Save the layer as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="553" />
      <source>band {band} does not exist</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="554" />
      <source>Choose a band from 1 to {band_count}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="567" />
      <source>{INPUT}: band {band} holds scaled values: heights = {scale:g} x value + {offset:g}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="582" />
      <source>{INPUT}: the raster has no georeferencing; cells are taken as 1 m squares, row 0 north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="586" />
      <source>{INPUT}: the layer has no CRS; cell sizes are taken as metres.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="599" />
      <source>GDAL cannot read rows {r0}-{last_row} of '{source}' ({exc}); the file is truncated or damaged</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="602" />
      <source>Restore the file or export the layer again (Raster &gt; Conversion &gt; Translate), then run again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="605" />
      <source>GDAL returned no data for rows {r0}-{last_row} of '{source}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="608" />
      <source>Restore the file or export the layer again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="757" />
      <source>SkyShade cannot write '.{ext}' rasters tile by tile</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="759" />
      <source>Save as .tif (GeoTIFF).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="770" />
      <source>cannot write into '{directory}'</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="771" />
      <source>Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="802" />
      <source>cannot create '{path}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="803" />
      <source>Check the path, the free space and the creation options.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="835" />
      <source>the values written do not read back</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="842" />
      <source>GDAL's {driver} driver cannot write a Float32 raster with '{options}' ({problem})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="845" />
      <source>Remove or correct the option (block sizes must be multiples of 16; JPEG holds only 8/12-bit bands: use COMPRESS=DEFLATE or LZW). Nothing was written.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="887" />
      <source>GDAL could not finish '{path}' ({exc})</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="889" />
      <source>Check the free space and the creation options.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="937" />
      <source>Cannot write '{path}' ({exc}). Choose a folder you can write to.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="999" />
      <source>First run in this QGIS session: loading the Numba kernels (compiling them takes up to a minute the very first time; they are cached afterwards).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="1020" />
      <source>Terrain shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/common.py" line="1056" />
      <source>Numba's cache of the compiled SkyShade kernels is damaged ({exc!r}). Delete the folder '{folder}' (or the files in it) and run again: the kernels are then compiled afresh (about a minute, once).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="34" />
      <source>Centre ray (unbiased)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="34" />
      <source>Mean of 4 sub-rays</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="35" />
      <source>Maximum of 4 sub-rays (paper; biased dark)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="42" />
      <source>Resample it onto the DEM (Raster &gt; Align rasters).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="51" />
      <source>{ALBEDO_RASTER}: the albedo raster could not be opened. Choose a readable raster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="54" />
      <source>{ALBEDO_RASTER}: the albedo raster is in {albedo_crs}, the DEM in {dem_crs}; the same numbers in another CRS are another place. Reproject it onto the DEM's grid (Raster &gt; Align rasters).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="59" />
      <location filename="../algorithms/horizon.py" line="60" />
      <source>another CRS</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="62" />
      <source>{ALBEDO_RASTER}: the albedo raster is {alb_width} x {alb_height} cells, the DEM {dem_width} x {dem_height}; they must share one grid. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="73" />
      <source>{ALBEDO_RASTER}: the albedo raster's cells are {ax:g} x {ay:g}, the DEM's {cx:g} x {cy:g} (same number of cells, another extent); they must share one grid. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="79" />
      <source>{ALBEDO_RASTER}: the albedo raster has the DEM's {dem_width} x {dem_height} cells but is shifted by {sx:g} cell(s) east and {sy:g} cell(s) north (the same numbers in another place); a reflectance applies only cell for cell. {ALIGN}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="99" />
      <source>Save it as a GeoTIFF and try again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="110" />
      <source>GDAL cannot read '{source}' ({exc}); the file is truncated or damaged</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="112" />
      <source>Restore it or export it again.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="128" />
      <location filename="../algorithms/horizon.py" line="310" />
      <source>Diffuse sky shade (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="131" />
      <source>Terrain lit by a uniform sky: horizons in N sectors, then the closed-form radiance.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="134" />
      <source>sky view factor,diffuse,illumination,ambient occlusion,horizon,hillshade,relief,lidar,terrain,shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="140" />
      <source>Shades terrain as if lit by a uniform, overcast sky: every cell is as bright as the part of the sky it sees. Valleys, gullies, ditches and the foot of cliffs darken, ridges and plains stay bright, and there is no light direction to choose. This is the Horizon Technique of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination' (section 3.2).
How: the horizon of every cell is found in SECTORS azimuth sectors by an exact convex-hull line sweep (time independent of the search radius), then the radiance of the visible sky is summed in closed form. Output V (float32): 1 on an open horizontal plain, (1 + cos slope)/2 on an open plane, lower where terrain hides the sky. Optional outputs: the sky-view factor (visible fraction of the sky, 0..1) and the horizon angle of each sector (degrees, one band per sector).
When to use which: this algorithm is the accurate and fast default, and the only one with sky-view factor and horizons. 'Diffuse sky shade (multi-hillshade)' is the paper's GIS recipe (a weighted sum of many hillshades with shadows): use it to reproduce the paper or to compare; it is slower and bands at low source counts. 'Hillshade with cast shadows' is a single sun, to blend with V.
Settings: SECTORS 16 is a preview, 32 is within 0.002 of a dense reference on natural terrain, 48 (default) also on urban lidar. Search radius 0 (default) is automatic: terrain farther away cannot change V by more than the tolerance. Albedo 0..1 scales V; interreflection uses Stewart &amp; Langer's rho V / (1 - rho (1 - V)). A point-shadow weight of 0.2 adds the paper's 4 : 1 point shadows (its Figures 7(b) and 8(b)).
Edges and nodata: terrain beyond the raster edge is unknown and taken as open sky, so a band as wide as the search radius along the edges may come out too bright. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/horizon.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="171" />
      <source>Azimuth sectors</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="173" />
      <source>Number of azimuth sectors, 4..1024, default 48 (mean error within 0.002 of a dense reference on mountains and urban lidar alike); 32 is enough for natural terrain, 16 is a preview. Time grows in proportion.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="177" />
      <source>Horizon of a sector</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="180" />
      <source>0 (default): the horizon of the ray at the sector's centre, unbiased. 1: the mean of 4 sub-rays. 2: the maximum of 4 sub-rays, as in the paper (biased dark, by 0.048 at 32 sectors in a canyon as deep as wide). 1 and 2 cost 4 sweeps per sector.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="185" />
      <source>Search radius (m; 0 = automatic)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="187" />
      <source>How far to look for the horizon, metres, &gt;= 0, default 0 = automatic from the scene's relief and the tolerance. A radius larger than the raster searches it all; a smaller one is faster but misses distant terrain.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="192" />
      <source>Albedo (0..1)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="193" />
      <source>Reflectance scaling the output, 0..1, default 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="196" />
      <source>Albedo raster (0..1, same grid; overrides the constant)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="198" />
      <source>Optional reflectance per cell, 0..1 (values outside are clipped; nodata and NaN cells give nodata), on exactly the DEM's grid and CRS (Raster &gt; Align rasters). Overrides the constant albedo.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="203" />
      <source>Interreflection (Stewart and Langer)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="204" />
      <source>Off (default): direct sky light only. On: light reflected by the surrounding terrain too, rho V / (1 - rho (1 - V)); with albedo 1 every cell becomes 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="208" />
      <source>Tolerance of the automatic radius (V units)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="210" />
      <source>How much terrain beyond the automatic radius may still change V, 0.00001..0.1, default 0.002 (half a grey level of 8 bits). Smaller is a larger radius.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="216" />
      <source>Diffuse sky shade</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="218" />
      <source>Sky-view factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="219" />
      <source>Optional: the visible fraction of the sky hemisphere, 0..1 (float32); not created unless a path is given.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="223" />
      <source>Horizon angles (degrees, one band per sector)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="225" />
      <source>Optional: the horizon angle of each sector, degrees above the horizontal (band i: azimuth (i - 1/2) 360 / SECTORS); not created unless a path is given. Large: SECTORS bands.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="233" />
      <source>{n_sectors} sectors is outside 4..{MAX_SECTORS}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="235" />
      <source>Use {DEFAULT_SECTORS} for general work, 32 for natural terrain.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="240" />
      <source>{albedo} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="241" />
      <source>Give a reflectance from 0 to 1.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="259" />
      <location filename="../algorithms/multihillshade.py" line="168" />
      <location filename="../algorithms/pointshade.py" line="126" />
      <source>as given</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="262" />
      <source>automatic: relief {relief:.1f} m, steepest facet {steepest:.1f} deg{nodata}, tolerance {tolerance:g}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="266" />
      <source> (nodata: taken as 90)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="274" />
      <source>Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}; point shadow at azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="277" />
      <source>Search radius: {radius} ({how}); {n_sectors} sectors, {sector_value}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="279" />
      <location filename="../algorithms/multihillshade.py" line="182" />
      <location filename="../algorithms/pointshade.py" line="125" />
      <source>whole raster</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="311" />
      <source>Sky-view factor (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="312" />
      <source>Horizon angles (horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/horizon.py" line="314" />
      <source>, {n_sectors} sectors</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="36" />
      <source>{n} sources cannot be spread evenly over the sky</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="37" />
      <source>Give (m - 1)^2 sources for an even m &gt;= 4: {COUNTS_TEXT} (the paper's Table 1; 121 removes most shadow artifacts, 529 also smooths flats), or 9, 169, 289, ... up to {MAX_SAMPLES}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="58" />
      <location filename="../algorithms/multihillshade.py" line="135" />
      <location filename="../algorithms/multihillshade.py" line="212" />
      <source>Diffuse sky shade (multi-hillshade)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="61" />
      <source>Terrain lit by a uniform sky: GDAL hillshades with cast shadows from N point sources, weighted by sky area and summed.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="65" />
      <source>sky view factor,diffuse,illumination,ambient occlusion,hillshade,multidirectional,shadow,relief,lidar,terrain,shading</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="71" />
      <source>Shades terrain as if lit by a uniform, overcast sky, with the GIS-based technique of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination' (section 3.1): the sky is sampled by point sources every pi/m in azimuth and inclination, plus one at the zenith; GDAL's hillshade under each source, times its cast shadows, is weighted by the area of sky the source stands for (equation 2) and summed.
Output V (float32) = sum w G / sum w sin(inclination): exactly 1 on an open horizontal plain for every count, (1 + cos slope)/2 on an open plane, comparable cell by cell with 'Diffuse sky shade (horizon)'.
When to use which: use this one to reproduce the paper's figures or to compare with its recipe. 'Diffuse sky shade (horizon)' computes the same V more accurately and faster, without banding, and also gives the sky-view factor; 'Hillshade with cast shadows' is a single sun.
Sources: (m - 1)^2 for an even m; the paper's Table 1 gives 25, 49, 81, 121 (15 deg spacing, default), 225 and 529 (7.5 deg). 121 removes most shadow artifacts; 529 is needed for smooth flats. Run time grows with the count. Cast shadows off gives the paper's shading without shadowing (every source lights every cell facing it).
Point shadow (optional, the paper's Figures 7(b) and 8(b)): the paper combines 'renderings from diffuse illumination and point shadowing using weights of four and one'; in the shadows 'the values are reduced by 20%' and 'areas outside of the shadows are unaffected'. So out = V (1 - w (1 - S)), S = 1 in light and 0 in the cast shadow of the source at the shadow azimuth and altitude; weight 0 (default) is off, 0.2 is the paper's 4 : 1.
Known limits of the technique: the zenith source is never shadowed, so the floors of canyons deeper than 90 deg - spacing come out too bright, by up to 2 (1 - cos spacing) cos slope (0.068 at 121 sources, 0.017 at 529); each source's shadow edge is a step of about pi/(2N) (banding: about 10 grey levels at 25 sources, 3 at 121, 1 at 529).
Edges and nodata: the shadow search reaches exactly as far as terrain could rise above the lowest source (relief / tan(lowest inclination)), so tiles reproduce an untiled run; terrain beyond the raster edge is taken as open sky. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/multihillshade.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="110" />
      <source>Number of point sources</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="112" />
      <source>(m - 1)^2 for an even m: {COUNTS_TEXT} (Table 1), up to {MAX_SAMPLES}; default {DEFAULT_SAMPLES}. 121 is the paper's 15 deg spacing; 529 for smooth flats. Time grows with the count.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="121" />
      <source>Cast shadows of every source</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="123" />
      <source>On (default): each source lights only the cells that see it. Off: the shading without shadowing (paper section 2), faster.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="128" />
      <location filename="../algorithms/pointshade.py" line="84" />
      <source>Shadow search radius (m; 0 = automatic, exact)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="130" />
      <source>Metres, &gt;= 0, default 0 = automatic: relief / tan(lowest source), beyond which nothing can cast a shadow. A smaller radius is faster but misses long shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="153" />
      <source>{count} point sources: {n_azimuths} azimuths every {spacing:g} deg x {n_rings} rings at {inclinations} deg, plus the zenith (weight {zenith_weight:.4f}); cast shadows {shadows}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="164" />
      <source>The raster is flat: nothing can cast a shadow.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="166" />
      <source>no shadows to cast</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="171" />
      <source>automatic: relief {relief:.1f} m over tan({lowest:g} deg), beyond which nothing can cast a shadow</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="176" />
      <location filename="../algorithms/pointshade.py" line="118" />
      <source>shadow search</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="180" />
      <location filename="../algorithms/pointshade.py" line="122" />
      <source>Shadow search radius: {radius} ({how}).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="186" />
      <source>Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g} (out = V (1 - {weight:g} (1 - S)); the paper's 4:1).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="189" />
      <source>Point shadow: azimuth {azimuth:g} deg, altitude {altitude:g} deg, weight {weight:g} (out = V (1 - {weight:g} (1 - S))).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="204" />
      <source>{renderings} source renderings ({count} sources x {n_tiles} tile(s)), {sweeps} horizon sweeps, {skipped} shadow masks skipped (rings above every horizon of their azimuth). Time {times}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/multihillshade.py" line="215" />
      <source>, {count} sources</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="27" />
      <location filename="../algorithms/pointshade.py" line="90" />
      <location filename="../algorithms/pointshade.py" line="145" />
      <source>Hillshade with cast shadows</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="30" />
      <source>GDAL's hillshade from one point source, with the cells in its cast shadows darkened.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="34" />
      <source>hillshade,shadow,cast shadow,point source,illumination,relief,terrain,shading,lidar</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="39" />
      <source>A hillshade from one point source (a sun) with cast shadows: the point-source illumination of P. J. Kennelly and A. J. Stewart, 'Terrain rendering using uniform diffuse illumination', Figures 7(c,d) and 8(c,d). GDAL's hillshade (Horn's normals) gives cos(gamma), the cosine between the surface normal and the source, 0 where the cell faces away; cells in the source's cast shadow (the source below the cell's horizon, found by an exact horizon sweep) are darkened by a fraction.
Output (float32, 0..1, 1 = lit head-on): cos(gamma) (1 - d (1 - S)), S = 1 lit, 0 in cast shadow. The paper: 'In those areas [the shadows], the values are reduced by 20%' (d = 0.2, the default) and 'Areas outside of the shadows are unaffected'. d = 0: a plain hillshade; d = 1: shadows black. Unlike GDAL's Byte hillshade the shading is decoded, (B - 1)/254, so it blends directly with the diffuse sky shade V (see the example model help/relief_composite.model3).
When to use which: a sun gives directional relief and long shadows but leaves the side away from it dark and can invert relief; 'Diffuse sky shade (horizon)' has no direction and is the accurate default; 'Diffuse sky shade (multi-hillshade)' sums many of these hillshades over the sky, as in the paper.
Edges: the search for shadows reaches as far as terrain could rise above the source (relief / tan(altitude)); terrain beyond the raster edge is taken as open sky. Nodata cells stay nodata (transparent on load).
Figures and every parameter with its unit, range and default: the Help button (help/pointshade.html in the plugin folder).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="66" />
      <source>Azimuth of the light (degrees clockwise from north)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="68" />
      <source>Direction the light comes from, degrees clockwise from north, 0..360, default 315 (north-west, the cartographic convention).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="72" />
      <source>Altitude of the light (degrees above the horizon)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="74" />
      <source>Height of the light above the horizon, degrees, above 0 and at most 90, default 45. Lower lights cast longer shadows (and take longer).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="78" />
      <source>Shadow darkening (fraction; the paper's 0.2 = 20 %)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="80" />
      <source>Cells in cast shadow are multiplied by 1 - this fraction; 0..1, default 0.2 (the paper's 20 %). 0: no shadows (a plain hillshade), 1: black shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="86" />
      <source>Metres, &gt;= 0, default 0 = automatic: relief / tan(altitude), beyond which nothing can cast a shadow. A smaller radius is faster but cuts long shadows.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="95" />
      <source>Give degrees clockwise from north.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="97" />
      <source>{alt} deg is not a light above the horizon</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="99" />
      <source>Give an altitude above 0 and at most 90 degrees (45 is usual).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="101" />
      <source>{d} is outside 0..1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="102" />
      <source>Give the fraction by which shadows are darkened (the paper's 0.2).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="126" />
      <source>relief / tan(altitude)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/pointshade.py" line="142" />
      <source>{shaded:,} cells in cast shadow ({share:.1f} %). Time {times}.</source>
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
      <location filename="../algorithms/settingsreport.py" line="81" />
      <source>No tried setting meets a mean error of {target:g}; use the horizon algorithm with 128 sectors or more, or relax the target.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="85" />
      <source>Use &lt;b&gt;Diffuse sky shade (horizon)&lt;/b&gt; with &lt;b&gt;SECTORS = {best_setting}&lt;/b&gt;: mean error {best_mean_error:.4f}, 99th percentile {best_p99_error:.4f}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="90" />
      <source>Use &lt;b&gt;Diffuse sky shade (multi-hillshade)&lt;/b&gt; with &lt;b&gt;SAMPLES = {best_setting}&lt;/b&gt;: mean error {best_mean_error:.4f}, 99th percentile {best_p99_error:.4f}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="135" />
      <source>Sky shade settings report</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="138" />
      <source>Times both methods at several settings on a sample of your DEM and recommends one.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="141" />
      <source>benchmark,accuracy,sectors,samples,report,sky view factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="146" />
      <source>Model no more than the scene needs: runs the horizon algorithm (8 to 128 sectors) and the multi-hillshade algorithm (25 to 529 sources) on a representative sample window of the DEM, scores each against the exact V of a few hundred of its cells (an exact ray march per cell), and writes an HTML report with the time-against-error chart, the automatic search radius and the fastest setting that meets the error target.

Error target: mean |V error| (V is 1 on an open plain; 0.002 = half a grey level); the 99th percentile may be at most 5 times it.
Extent (optional): where to take the sample from.
Sample size: cells on a side of the sample window (50..1000; bigger is more representative and slower).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="161" />
      <source>Sample from this extent</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="162" />
      <source>Optional: the part of the DEM to take the sample window from (at least 8 x 8 cells of it); empty = the whole DEM. Choose terrain typical of what you will shade: the recommendation holds for terrain like the sample's.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="167" />
      <source>Error target (mean |V error|)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="169" />
      <source>The largest mean |V error| against the reference that a recommended setting may have, 0.0001..0.1, default 0.002 (half a grey level of 8 bits; V is 1 on an open plain); its 99th percentile may be at most 5 times it.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="174" />
      <source>Sample size (cells on a side)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="176" />
      <source>Cells on a side of the sample window, 50..1000, default 200. Bigger is more representative and slower (the reference run takes the longest).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="180" />
      <source>Settings report</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="180" />
      <source>HTML files (*.html)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="181" />
      <source>The HTML report: the time-against-error chart of every setting tried, the automatic search radius and the recommended method and setting.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="184" />
      <source>Recommended setting</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="185" />
      <source>Recommended method</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="186" />
      <source>Automatic search radius (m)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="201" />
      <source>the extent covers fewer than 8 x 8 cells of the DEM</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="202" />
      <source>Draw a larger extent over the DEM, or leave it empty.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="205" />
      <source>no valid height in the chosen area</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="206" />
      <source>Choose another extent or band.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="207" />
      <source>Timing {n_settings} settings on a sample of up to {size} x {size} cells, scored against an exact ray march on up to {SCORED_CELLS} of them.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="219" />
      <source>Choose an extent with more valid cells.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="222" />
      <source>  {label:28s} {seconds:7.3f} s  mean {mean_error:.4f}  p99 {p99_error:.4f}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="231" />
      <source>Recommended: {recommended}; automatic radius {auto_radius:.0f} m. Done in {clock}.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/settingsreport.py" line="233" />
      <source>none meets the target</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="71" />
      <source>GDAL's hillshade failed: {exc}</source>
      <translation type="unfinished" />
    </message>
    <message>
      <location filename="../algorithms/tiled.py" line="146" />
      <source>Done in {clock}: {cols} x {rows} cells{done}.</source>
      <translation type="unfinished" />
    </message>
  </context>
</TS>
