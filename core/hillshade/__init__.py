"""Hillshades: GDAL's hillshade of a tile, the multi-hillshade sum, cast shadows and the
paper's point shadow (method.html sections 7 and 8)."""
