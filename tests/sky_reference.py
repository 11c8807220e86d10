"""The NumPy reference of the sky table kernel (core/kernels/sky_tables.py, method.html section 2).

:func:`sector_term` is the kernel's arithmetic per cell and sector (core/sky/sky_tables.py's
docstring), vectorised; :func:`sky_radiance_from_horizons` sums it over sectors, the loop the
kernel must reproduce.  :func:`uniform_closed_form` is the uniform sky's exact tables.  Only
tests and scripts use these.  No QGIS.
"""
import math

import numpy as np

import _pkg  # noqa: F401  (registers the checkout as package 'skyshade')
from skyshade.core.sky.sky_model import HALF_PI
from skyshade.core.sky.sky_tables import SectorTables, sector_tables


def uniform_closed_form(T, n_sectors):
    """The uniform sky's exact tables at angles T: (A, Bs/sin phi_i, Bc/cos phi_i) factors.

    ``A = cos^2 T``; ``Bs_i = s sin(phi_i) B``, ``Bc_i = s cos(phi_i) B`` with
    ``B = pi/2 - T - sin T cos T`` and ``s = sinc(D/2)`` (the sector's mean of
    ``cos(phi - phi_i)``).  Returns ``(A, s * B)``.
    """
    T = np.asarray(T, dtype=np.float64)
    half = math.pi / n_sectors
    s = math.sin(half) / half
    return np.cos(T) ** 2, s * (HALF_PI - T - np.sin(T) * np.cos(T))


def sector_term(h, P, Q, tables, i):
    """One sector's term ``cos d (A - p Bs - q Bc)`` per band, shape ``(bands,) + h.shape``.

    ``h``: horizon tangents of sector i (-inf: nothing ahead, NaN: nodata ->
    NaN).  Exactly the kernel's arithmetic (module docstring), vectorised.
    """
    h = np.asarray(h, dtype=np.float64)
    P = np.asarray(P, dtype=np.float64)
    Q = np.asarray(Q, dtype=np.float64)
    phi = tables.azimuths[i]
    nan = np.isnan(h) | np.isnan(P) | np.isnan(Q)
    hp = np.where(h > 0.0, h, 0.0)
    Pz = np.where(nan, 0.0, P)
    Qz = np.where(nan, 0.0, Q)
    g = Pz * math.sin(phi) + Qz * math.cos(phi)
    t = np.maximum(hp, g)
    x = (1.0 - 1.0 / (1.0 + t)) * tables.n_angles
    k = np.minimum(x.astype(np.int64), tables.n_angles - 1)
    f = (x - k)[None, ..., None]
    tab = tables.values[i]                                     # (bands, n + 1, 3)
    v = tab[:, k] * (1.0 - f) + tab[:, k + 1] * f              # (bands, ..., 3)
    cosd = 1.0 / np.sqrt(1.0 + Pz * Pz + Qz * Qz)
    term = cosd * (v[..., 0] - Pz * v[..., 1] - Qz * v[..., 2])
    return np.where(nan, np.nan, term)


def sky_radiance_from_horizons(H, P, Q, sectors, tables):
    """V per band, ``(bands, rows, cols)``, from sector horizon tangents (NumPy reference).

    ``H``: ``(len(sectors), rows, cols)`` horizon tangents, ``H[k]`` that of
    sector ``sectors[k]`` (None: ``range(Ns)``); -inf = nothing ahead, NaN =
    nodata (V NaN).  ``P, Q``: Horn's dz/deast, dz/dnorth.  Sectors left out
    simply add nothing (each adds ``weights[i]`` of its term, 1/Ns for equal
    sectors), as in the kernel's accumulation.  ``tables``: :class:`SectorTables` (or, with ``sectors`` None,
    a Sky or spec, tabulated here at Ns = len(H)).
    """
    H = np.asarray(H, dtype=np.float64)
    if not isinstance(tables, SectorTables):
        if sectors is not None:
            raise ValueError("with a subset of sectors, pass the SectorTables of all of them")
        tables = sector_tables(tables, H.shape[0])
    if sectors is None:
        sectors = range(tables.n_sectors)
    sectors = list(sectors)
    if len(sectors) != H.shape[0]:
        raise ValueError(f"H holds {H.shape[0]} sectors but {len(sectors)} sector indices given")
    V = np.zeros((tables.bands,) + H.shape[1:])
    for k, i in enumerate(sectors):
        V += tables.weights[int(i)] * sector_term(H[k], P, Q, tables, int(i))
    return V
