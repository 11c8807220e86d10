"""The engine: NumPy + Numba (GDAL allowed), no ``qgis`` import; arrays and cell sizes in,
arrays out.  The method it implements is help/method.html.

Per concept: ``geometry`` and ``tiling`` (the grid, the search radius, tiles with a halo),
``horizons`` (the horizon sweep and the radiance of the visible sky), ``radiance`` (albedo,
interreflection), ``shadows`` (cast shadows, the point shadow), ``sky_weights`` (the point
sources of the multi-hillshade technique), ``gdal_hillshade`` and ``multihillshade`` (GDAL's
hillshade of a tile and the multi-hillshade sum), ``exact_horizons`` (the exact per-cell ray
march the settings report scores against), ``settings_eval`` (the settings report's
trials), ``run_time`` (a whole run's time predicted from timings at two sample sizes).  The
QGIS glue that calls it is ``algorithms/``.
"""
