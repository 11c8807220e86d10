"""Horizons: the sweep directions, the convex-hull line sweep of a tile and its far field
(coarse pyramid levels), the walls' refinement, the exact ray march, horizon profiles at
points and GRASS r.horizon's maps (method.html sections 3 to 5)."""
