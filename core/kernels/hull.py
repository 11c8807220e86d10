"""The upper convex hull of a line's samples and its tangent queries (method.html section 4.2).

Seen from a point behind them, the highest slope to a set of samples is
reached at a vertex of their upper convex hull (Dozier et al. 1981).  The
hull is a chain of (t, u) vertices: t metres along the line, u the height
(reduced by the curvature drop).  The backward sweeps build it from the far
end (:func:`push_near`), the windowed sweep's forward part from the near end
(:func:`push_far`); both ask it for the tangent from a query point with a
short walk (:func:`walk`) from the previous answer (:func:`tangent`).
"""
import math
from collections import namedtuple

import numpy as np
from numba import njit

from .indexing import at

# Vertex distances and heights; the chain's length is kept by the caller.  The
# functions below take the two arrays themselves: a record's member read
# inside a loop costs a reference count each time, so the sweeps take the
# record apart once per line.
Hull = namedtuple("Hull", ["t", "u"])


@njit(cache=True, nogil=True, inline="always")
def steeper(tq, uq, ta, ua, tb, ub):
    """Whether, seen from (tq, uq), the point a rises more steeply than b
    (both ahead or both behind: the products keep the comparison division-free)."""
    return (ua - uq) * (tb - tq) > (ub - uq) * (ta - tq)


@njit(cache=True, nogil=True, inline="always")
def push_near(hull_t, hull_u, top, t, u):
    """Add (t, u) at the near end of the chain (t below every vertex); returns the new length.

    A vertex that the new point does not see above the one beyond it is no
    longer on the upper hull."""
    while top >= 2 and not steeper(t, u, hull_t[at(top - 1)], hull_u[at(top - 1)],
                                   hull_t[at(top - 2)], hull_u[at(top - 2)]):
        top -= 1
    hull_t[at(top)] = t
    hull_u[at(top)] = u
    return top + 1


@njit(cache=True, nogil=True, inline="always")
def push_far(hull_t, hull_u, top, t, u):
    """Add (t, u) at the far end of the chain (t above every vertex); returns the new length."""
    while top >= 2 and not steeper(hull_t[at(top - 2)], hull_u[at(top - 2)], hull_t[at(top - 1)],
                                   hull_u[at(top - 1)], t, u):
        top -= 1
    hull_t[at(top)] = t
    hull_u[at(top)] = u
    return top + 1


@njit(cache=True, nogil=True, inline="always")
def walk(hull_t, hull_u, top, j, tq, uq):
    """Index of the vertex of steepest slope from (tq, uq), walking from j.

    Seen from a point behind it, slopes to the vertices of an upper convex
    chain rise and then fall, so a walk uphill from any start ends at the
    tangent; started at the tangent of a nearby query it takes a step or two.
    """
    while j >= 1 and steeper(tq, uq, hull_t[at(j - 1)], hull_u[at(j - 1)],
                             hull_t[at(j)], hull_u[at(j)]):
        j -= 1
    while j + 1 < top and steeper(tq, uq, hull_t[at(j + 1)], hull_u[at(j + 1)],
                                  hull_t[at(j)], hull_u[at(j)]):
        j += 1
    return j


@njit(cache=True, nogil=True, inline="always")
def tangent(hull_t, hull_u, top, start, tq, uq, inv_re):
    """Horizon tangent from (tq, uq) over the chain's first ``top`` vertices and the
    vertex it touches, walking from ``start``: NaN when there is no query cell
    (uq NaN), -inf when the chain is empty (nothing in the far field).  Earth
    curvature enters as t_q / R (method §5)."""
    if math.isnan(uq):
        return np.nan, start
    if top == 0:
        return -np.inf, start
    i = walk(hull_t, hull_u, top, min(start, top - 1), tq, uq)
    return (hull_u[at(i)] - uq) / (hull_t[at(i)] - tq) + tq * inv_re, i
