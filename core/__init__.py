"""The engine: NumPy + Numba (GDAL allowed), no ``qgis`` import; arrays and cell sizes in,
arrays out.  The method it implements is help/method.html.

By subsystem:

- ``horizon/``: the sweep directions (``direction``), the convex-hull line sweep of a tile
  (``horizons``), its far field and coarse pyramid (``far_field``, ``pyramid``), the walls'
  refinement (``refine``), the exact ray march (``exact_horizons``), horizon profiles at
  points (``horizon_profile``) and GRASS r.horizon's maps (``grass_horizons``);
- ``sky/``: the sky model and its text form (``sky_model``), its sector tables
  (``sky_tables``), albedo and interreflection (``radiance``), the sky-view factors
  (``sky_view``), openness (``openness``) and the multi-hillshade's point sources and their
  weights (``sky_weights``);
- ``hillshade/``: GDAL's hillshade of a tile (``gdal_hillshade``), the multi-hillshade sum
  (``multihillshade``), cast shadows and the point shadow (``shadows``);
- ``run/``: one run on every face: the parameter table (``parameters``), planning
  (``planning``), tiles (``tiling``), jobs and the one tile pipeline (``jobs``), rasters in
  and out (``rasters``), safe outputs (``outputs``), the Python API and DataArrays (``api``,
  ``dataarrays``), the settings report's trials and time model (``settings_eval``,
  ``run_time``);
- ``kernels/``: every Numba kernel, one concept a module, loaded lazily through
  ``numba_runtime.kernels`` (``horizon_entry``: the sweep's entry points; ``exact_march``);
- shared: ``geometry`` (cell sizes, search radius, curvature), ``tolerances``, ``errors``,
  ``gdal_errors`` (GDAL's error mode per call), ``numba_runtime`` (lazy kernels, compile
  clock, threads, the keyed cache) and ``numba_install``.

The QGIS glue that calls it is ``algorithms/``; the command line ``cli.py``, Dask
``cluster.py``.
"""
