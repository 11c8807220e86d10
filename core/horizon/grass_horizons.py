"""Horizons as GRASS's r.horizon writes them, for r.sun (``horizon_basename``,
``horizon_step``; help/horizon.html, "Horizons for GRASS r.sun").

r.horizon's convention: one raster per direction; direction k at ``k x step`` degrees
counter-clockwise from east (0 = east, 90 = north), the raster named as GRASS's
``G_generate_basename(basename, angle, 3, decimals of step)`` names it
(``horangle_000``, ``horangle_015``; a step of 7.5: ``horangle_007_5``), where r.sun looks for
it (:func:`map_names`: r.sun's names where r.horizon's differ); heights in radians, never below 0: r.sun keeps the heights in unsigned bytes of 1/150
rad and takes a negative one for a near-vertical horizon (GRASS 8.2's r.horizon writes
negative heights where the terrain falls away, and r.sun fed with them shades those cells
in full; help/horizon.html has the measurement).  SkyShade's own HORIZONS is one raster of SECTORS bands, degrees, clockwise from
north at the sectors' centres: a different set of directions, so these are swept at exactly
r.horizon's azimuths (``90 - k x step`` clockwise from north), each by the sweep's exact
ray (method §4), with the run's radius, far field and curvature.

:class:`FolderOutput` is the folder of one run: one single-band writer per direction (each
written under a temporary name and renamed when the run succeeds, core/run/outputs.py), written
band by band like any multi-band output.

No ``qgis`` import.
"""
import contextlib
import math
import os
import re

import numpy as np

DEFAULT_BASENAME = "horangle"
DEFAULT_STEP = 15.0
#: the most directions (step 1 degree) and decimals of a step (a name r.sun can find)
MAX_DIRECTIONS = 360
MAX_DECIMALS = 4
#: a GRASS raster name SkyShade writes: a letter, then letters, digits and underscores
BASENAME_PATTERN = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,99}\Z")


def step_text(step):
    """The step as r.sun's ``horizon_step`` should be given (the names' decimals are its
    decimals): 15, 7.5, 2.8125."""
    return f"{float(step):.10g}"


def decimals(step):
    """The decimals of the step's text (GRASS's G_get_num_decimals of ``horizon_step``)."""
    text = step_text(step)
    return len(text.split(".")[1]) if "." in text else 0


def step_problem(step):
    """None, or why ``step`` (degrees) gives no r.horizon set of directions: not a finite
    positive number, not dividing 360 into at most MAX_DIRECTIONS directions, or with more
    than MAX_DECIMALS decimals (r.sun would not find the names)."""
    if not math.isfinite(step) or step <= 0:
        return "not a positive angle"
    n = 360.0 / step
    if abs(n - round(n)) > 1e-9 * n or round(n) < 1:
        return f"360 / {step_text(step)} = {n:.6g} is not a whole number of directions"
    if round(n) > MAX_DIRECTIONS:
        return f"{round(n)} directions are more than {MAX_DIRECTIONS}"
    if "e" in step_text(step) or decimals(step) > MAX_DECIMALS:
        return f"{step_text(step)} has more than {MAX_DECIMALS} decimals"
    return None


def direction_count(step):
    return int(round(360.0 / float(step)))


def angles(step):
    """r.horizon's directions, degrees counter-clockwise from east."""
    return [k * float(step) for k in range(direction_count(step))]


def azimuths(step):
    """The same directions as azimuths in radians clockwise from north (SkyShade's)."""
    return [math.radians((90.0 - a) % 360.0) for a in angles(step)]


def map_name(basename, angle, n_decimals):
    """GRASS's name of the horizon map of ``angle`` degrees: G_generate_basename(basename,
    angle, 3, decimals), three integer digits, the step's decimals truncated."""
    number = angle
    whole = math.floor(number)
    text = f"{int(whole):03d}"
    if n_decimals:
        text += f"_{int((number - whole) * 10.0 ** n_decimals):0{n_decimals}d}"
    return f"{basename}_{text}"


def map_names(basename, step):
    """The maps' names, in r.horizon's order (direction 0 = east first), as r.sun looks for
    them: its angle starts at 0 and adds the step once per map (GRASS 8.2's r.sun), with
    no 0.0001 added as r.horizon adds before naming.  The two agree on steps with at most
    3 decimals that binary fractions hold exactly (15, 7.5, 11.25, 5.625); on others r.horizon
    8.2 writes names r.sun does not find (step 2.8125: r.horizon's horangle_002_8126, r.sun's
    horangle_002_8125; step 1.8: r.sun looks for horangle_037_7), and these follow r.sun,
    which reads them."""
    n = decimals(step)
    names, angle = [], 0.0
    for _ in range(direction_count(step)):
        names.append(map_name(basename, angle, n))
        angle += float(step)
    return names


def file_names(basename, step):
    """The GeoTIFFs' names in the folder: ``<map name>.tif``."""
    return [name + ".tif" for name in map_names(basename, step)]


def descriptions(step):
    return [f"horizon height, radians, direction {a:g} deg counter-clockwise from east"
            for a in angles(step)]


def grass_radians(H):
    """Horizon heights in radians from the sweep's tangents, as r.sun reads them: at least
    0 (nothing ahead, -inf, is 0 too); NaN (nodata) stays NaN."""
    H = np.asarray(H, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.where(np.isnan(H), np.nan, np.arctan(np.maximum(H, 0.0)))


def folder_problem(folder):
    """None, or why ``folder`` cannot take the maps: a file, or missing with no writable
    folder above it to create it in, or not writable."""
    folder = os.path.abspath(folder)
    if os.path.exists(folder) and not os.path.isdir(folder):
        return f"'{folder}' is a file, not a folder"
    if not os.path.isdir(folder):
        parent = os.path.dirname(folder)
        if not os.path.isdir(parent):
            return f"'{parent}' does not exist"
        if not os.access(parent, os.W_OK):
            return f"cannot create '{folder}' in '{parent}'"
        return None
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"cannot write into '{folder}'"
    return None


def make_folder(folder):
    """Create the folder (its parent exists: :func:`folder_problem`); whether it was made."""
    if os.path.isdir(folder):
        return False
    os.makedirs(folder, exist_ok=True)
    return True


class FolderOutput:
    """Several single-band outputs written as the bands of one (band k: ``writers[k - 1]``):
    the interface of core.run.rasters.RasterWriter and of the QGIS OutputRaster (``write``,
    ``finish``, ``commit``, ``close``, ``discard``), each call passed to every writer."""

    def __init__(self, folder, writers, created=False):
        self.path = folder
        self.writers = list(writers)
        self.owner = self.writers[0].owner if self.writers else None
        self.created = created   # made by this run: removed again (if empty) on discard

    def write(self, band, array, r0, c0):
        self.writers[band - 1].write(1, array, r0, c0)

    def _each(self, method):
        for w in self.writers:
            getattr(w, method)()

    def finish(self):
        self._each("finish")

    def commit(self):
        self._each("commit")

    def close(self):
        self._each("close")

    def discard(self):
        for w in self.writers:
            with contextlib.suppress(Exception):
                w.discard()
        if self.created:
            with contextlib.suppress(OSError):
                os.rmdir(self.path)

    def temporary_files(self):
        return [f for w in self.writers for f in w.temporary_files()]


def open_folder(folder, names, make_writer):
    """A :class:`FolderOutput` in ``folder`` (created if missing) of one writer per name,
    ``make_writer(path, k)`` making the k-th; the ones made are discarded if one fails."""
    output = FolderOutput(folder, [], make_folder(folder))
    try:
        for k, name in enumerate(names):
            output.writers.append(make_writer(os.path.join(folder, name), k))
    except BaseException:
        output.discard()
        raise
    output.owner = output.writers[0].owner if output.writers else None
    return output
