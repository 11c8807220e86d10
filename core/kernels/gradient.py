"""Slope and aspect by Horn's 3x3 gradient, and the scene's steepest facet
(method.html sections 1 and 5)."""
import math

import numpy as np
from numba import njit, prange


@njit(cache=True, nogil=True, inline="always")
def known(heights, r, c):
    n_rows, n_cols = heights.shape
    if r < 0 or r >= n_rows or c < 0 or c >= n_cols:
        return np.nan
    return heights[r, c]


@njit(cache=True, nogil=True, inline="always")
def edge_neighbour(heights, r, c, dr, dc, z0):
    """N/S/E/W neighbour; if unknown, extrapolated through the cell from the
    opposite side (planes stay exact at edges), else the centre height."""
    v = known(heights, r + dr, c + dc)
    if math.isnan(v):
        o = known(heights, r - dr, c - dc)
        v = z0 if math.isnan(o) else 2.0 * z0 - o
    return v


@njit(cache=True, nogil=True, inline="always")
def corner_neighbour(heights, r, c, dr, dc, z0, zr, zc):
    """Diagonal neighbour; if unknown, from the opposite corner, else the
    parallelogram of the two edge neighbours zr (dr, 0) and zc (0, dc)."""
    v = known(heights, r + dr, c + dc)
    if math.isnan(v):
        o = known(heights, r - dr, c - dc)
        v = zr + zc - z0 if math.isnan(o) else 2.0 * z0 - o
    return v


@njit(cache=True, nogil=True, parallel=True)
def horn_gradient(heights, dx_rows, dy, P, Q):
    """Horn's 3x3 gradient (GDAL hillshade's default): p = dz/deast, q = dz/dnorth.

    Unknown neighbours (nodata, or beyond the array) are extrapolated from the
    known ones, so a plane stays exact up to the edges and nodata borders,
    and NaN never spreads.  NaN cells get NaN.  A cell whose eight neighbours are
    all known reads them straight; the others go through :func:`neighbours` (one
    compiled copy of the extrapolation, not eight: a first run compiles it fast).
    """
    n_rows, n_cols = heights.shape
    for r in prange(n_rows):
        for c in range(n_cols):
            z0 = heights[r, c]
            if math.isnan(z0):
                P[r, c] = np.nan
                Q[r, c] = np.nan
                continue
            inside = 0 < r < n_rows - 1 and 0 < c < n_cols - 1
            if inside:
                z1, z2, z3 = heights[r - 1, c - 1], heights[r - 1, c], heights[r - 1, c + 1]
                z4, z6 = heights[r, c - 1], heights[r, c + 1]
                z7, z8, z9 = heights[r + 1, c - 1], heights[r + 1, c], heights[r + 1, c + 1]
            if not inside or math.isnan(z1 + z2 + z3 + z4 + z6 + z7 + z8 + z9):
                # (the parallel loop's index is typed both signed and unsigned: one copy)
                z1, z2, z3, z4, z6, z7, z8, z9 = neighbours(heights, np.intp(r), np.intp(c), z0)
            P[r, c] = ((z3 + 2.0 * z6 + z9) - (z1 + 2.0 * z4 + z7)) / (8.0 * dx_rows[r])
            Q[r, c] = ((z1 + 2.0 * z2 + z3) - (z7 + 2.0 * z8 + z9)) / (8.0 * dy)


@njit(cache=True, nogil=True)
def neighbours(heights, r, c, z0):
    """The eight neighbours z1 .. z9 (without z5 = z0) of a known cell, row by row from
    the upper left, the unknown ones extrapolated (:func:`edge_neighbour`,
    :func:`corner_neighbour`)."""
    z2 = edge_neighbour(heights, r, c, -1, 0, z0)
    z8 = edge_neighbour(heights, r, c, 1, 0, z0)
    z4 = edge_neighbour(heights, r, c, 0, -1, z0)
    z6 = edge_neighbour(heights, r, c, 0, 1, z0)
    z1 = corner_neighbour(heights, r, c, -1, -1, z0, z2, z4)
    z3 = corner_neighbour(heights, r, c, -1, 1, z0, z2, z6)
    z7 = corner_neighbour(heights, r, c, 1, -1, z0, z8, z4)
    z9 = corner_neighbour(heights, r, c, 1, 1, z0, z8, z6)
    return z1, z2, z3, z4, z6, z7, z8, z9


@njit(cache=True, nogil=True, parallel=True)
def steepest_facet(heights, dx_rows, dy):
    """Largest slope (tan) between 8-neighbour cells: no line of sight can rise faster."""
    n_rows, n_cols = heights.shape
    best = np.zeros(n_rows)
    for r in prange(n_rows):
        m = 0.0
        for c in range(n_cols):
            z0 = heights[r, c]
            if math.isnan(z0):
                continue
            for dr, dc in ((0, 1), (1, -1), (1, 0), (1, 1)):
                rr = r + dr
                cc = c + dc
                if rr >= n_rows or cc < 0 or cc >= n_cols:
                    continue
                v = heights[rr, cc]
                if math.isnan(v):
                    continue
                ddx = dc * dx_rows[r]
                ddy = dr * dy
                g = abs(v - z0) / math.sqrt(ddx * ddx + ddy * ddy)
                if g > m:
                    m = g
        best[r] = m
    return best.max()
