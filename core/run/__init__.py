"""Running an algorithm on every face: the one parameter table, scene statistics and
planning, tiles, jobs, rasters in and out, safe outputs, the Python API and DataArrays,
and the settings report's trials and time model (method.html sections 1, 4.6, 5.1, 6)."""
