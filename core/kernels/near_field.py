"""The near field: each cell's own ray over its first columns (method.html section 4.4)."""
from numba import njit, prange

from .lines import grid_line_height


@njit(cache=True, nogil=True, parallel=True, error_model="numpy")
def near_field(heights, pattern, ray_step, inv_re, has_nan, H, box):
    """Raise every cell's horizon tangent H to that of its near field: its own ray.

    The ray from a cell centre crosses the grid lines at the same offsets
    from every cell of the tile, so its samples are a pattern made once per
    direction (``core.horizon.direction.NearPattern``, offsets in the tile's own
    frame); one column step of the sweep is ``ray_step[r]`` metres.  These
    are the grid-line crossings a sweep line samples (method §3), so this is
    the exact near horizon of that surface.  Each sample is one pass over a
    row of cells, which vectorises (a plain loop where there is no nodata and
    no earth curvature).  Only the cells of box = (r0, r1, c0, c1) are raised
    (a tile's core); samples off the tile are skipped; NaN cells stay NaN.  Run after the sweep, in place, so that the sweep never reads it back.
    """
    n_rows, n_cols = heights.shape
    plain = not has_nan and inv_re == 0.0
    # a parallel loop's body takes arrays and scalars only
    row_a, col_a, row_b, col_b, weight, dist2, inv_dist = pattern
    r0, r1, c0, c1 = box
    for r in prange(r0, r1):
        drop_per_step2 = 0.5 * inv_re * ray_step[r] * ray_step[r]
        for j in range(weight.shape[0]):
            ra = r + row_a[j]
            rb = r + row_b[j]
            if ra < 0 or rb < 0 or ra > n_rows - 1 or rb > n_rows - 1:
                continue
            ca = col_a[j]
            cb = col_b[j]
            start = max(c0, -ca, -cb)
            count = min(c1, n_cols - ca, n_cols - cb) - start
            if count <= 0:
                continue
            za = heights[ra, start + ca:start + ca + count]
            zb = heights[rb, start + cb:start + cb + count]
            own = heights[r, start:start + count]
            out = H[r, start:start + count]
            w = weight[j]
            inv_len = inv_dist[j] / ray_step[r]
            if plain:
                _raise_plain(za, zb, own, out, w, inv_len)
            else:
                _raise_bridged(za, zb, own, out, w, inv_len, dist2[j] * drop_per_step2)


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _raise_plain(za, zb, own, out, w, inv_len):
    """No nodata, no curvature: a straight loop that vectorises."""
    for c in range(out.shape[0]):
        g = (za[c] + w * (zb[c] - za[c]) - own[c]) * inv_len
        out[c] = max(out[c], g)


@njit(cache=True, nogil=True, inline="always", error_model="numpy")
def _raise_bridged(za, zb, own, out, w, inv_len, drop):
    """NaN-bridged samples (method §3), reduced by the curvature drop (method §5)."""
    for c in range(out.shape[0]):
        g = (grid_line_height(za[c], zb[c], w) - own[c] - drop) * inv_len
        if g > out[c]:
            out[c] = g
