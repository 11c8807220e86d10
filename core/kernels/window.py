"""A window's blocks: the backward hull of a block and the forward window of a block
(method.html section 4.6).

With a window of ``width`` columns the far field of column c is the samples at
pos in [c + near, c + width].  The backward hull answers the part inside c's
own block (blocks of width - near columns, block b starting at column
b (width - near) - origin, aligned on global columns so that tiles agree):
:func:`backward_push` restarts it at each block, :func:`backward_top` gives a
column only its own block's vertices.  The rest is a prefix of the next block,
answered by a forward hull built from its near end as the columns go forward
(:func:`forward_window`).  The windowed sweep's stored path
(``sweep._backward_blocks``, ``sweep._forward_windows``) and a far-field level's
sweep (``far_field._backward``, ``far_field._forward``) share them; width <= 0
(no window) keeps one hull for the whole line.
"""
import math

from numba import njit

from ..tolerances import ON_GRID_LINE
from .hull import push_far, push_near


@njit(cache=True, nogil=True, inline="always")
def backward_top(top, block, c, width, near, origin):
    """How many of the backward hull's ``top`` vertices (block ``block``'s) column c may
    use: all without a window, else none unless c's far field starts in that block."""
    return top if width <= 0 or (c + near + origin) // (width - near) == block else 0


@njit(cache=True, nogil=True, inline="always")
def backward_push(hull_t, hull_u, top, block, p, t, u, width, near, origin):
    """Add the sample (t, u), at pos p, at the near end of the backward hull (its first
    ``top`` vertices, of block ``block``), restarted empty where p begins a new block
    with a window.  Samples come in decreasing pos.  Returns (top, block)."""
    if width > 0:
        b = int(math.floor(p + origin)) // (width - near)
        if b != block:
            top = 0
            block = b
    return push_near(hull_t, hull_u, top, t, u), block


@njit(cache=True, nogil=True, inline="always")
def forward_window(pos, ts, us, n, hull_t, hull_u, c, width, near, origin, m, block, j):
    """Bring the forward hull (its first ``m`` vertices in hull_t, hull_u; samples
    pos, ts, us, their first ``n`` kept, ``j`` the next to join) up to column c's
    window: restarted empty at a new block, past the samples before the next
    block's start, then every sample up to c + width joined from the near end.

    Columns come in increasing order.  Returns (m, block, j, restarted); the caller
    resets its tangent walks where ``restarted``."""
    length = width - near
    b = (c + near + origin) // length
    restarted = b != block
    if restarted:
        block = b
        m = 0
        start = (b + 1) * length - origin
        while j < n and pos[j] < start:
            j += 1
    while j < n and pos[j] <= c + width + ON_GRID_LINE:
        m = push_far(hull_t, hull_u, m, ts[j], us[j])
        j += 1
    return m, block, j, restarted
