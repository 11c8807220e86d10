"""SkyShade's own runs for `make bench`'s tradeoff: skyshade:horizon through its core and
skyshade:multihillshade through its tile function, in-process, after the Numba compile."""
# tradeoff_scoring first: it puts the checkout on sys.path as the package 'skyshade'
from tradeoff_scoring import MH_COUNTS, MH_DEFAULT, plan_radius, timed_rounds  # isort: skip
from skyshade.core.geometry import DEFAULT_TOLERANCE, automatic_radius
from skyshade.core.horizon.horizons import (DEFAULT_SECTORS, SECTOR_CENTRE, SECTOR_MAX,
                                            SECTOR_MEAN, scene_statistics, sky_radiance)
from skyshade.core.hillshade.multihillshade import multihillshade_tile
from skyshade.core.hillshade.shadows import shadow_radius
from skyshade.core.sky.sky_weights import sky_samples_for_count


SECTOR_NAMES = {SECTOR_CENTRE: "centre", SECTOR_MEAN: "mean4", SECTOR_MAX: "max4"}


def horizon_rows(dem, z, g, R, log):
    lo, hi, steep = scene_statistics(z, g)
    auto = automatic_radius(hi - lo, steep, DEFAULT_TOLERANCE)
    for sv in (SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX):  # compile / load the cache
        sky_radiance(z[:48, :48], g.rows(0, 48), 4, sv, 100.0 * g.min_cell)
        sky_radiance(z[:48, :48], g.rows(0, 48), 4, sv, 0.0, True)
    configs = [(ns, SECTOR_CENTRE, None) for ns in dem["sectors"]]
    configs += [(ns, sv, None) for sv in (SECTOR_MEAN, SECTOR_MAX) for ns in dem["subray_sectors"]]
    configs += [(DEFAULT_SECTORS, SECTOR_CENTRE, r) for r in dem["radii"]]
    plans = [plan_radius(auto if radius is None else radius, z, g) for _, _, radius in configs]
    timings = timed_rounds([lambda ns=ns, sv=sv, rad=rad, curv=curv:
                            sky_radiance(z, g, ns, sv, rad, curv)
                            for (ns, sv, _), (rad, curv) in zip(configs, plans)])
    rows = []
    for (ns, sv, radius), (rad, curv), ((V, SVF), t, n) in zip(configs, plans, timings):
        is_default = ns == DEFAULT_SECTORS and sv == SECTOR_CENTRE and radius is None
        rtxt = (f"RADIUS auto ({'whole raster' if rad == 0 else f'{rad:.0f} m'})"
                if radius is None else f"RADIUS {radius:g} m")
        settings = f"SECTORS {ns}, {SECTOR_NAMES[sv]}, {rtxt}"
        for q, arr in (("V", V), ("SVF", SVF)):
            rows.append(dict(dem=dem["key"], family="horizon", method="skyshade:horizon",
                             settings=settings, quantity=q, default=is_default, time_s=t,
                             time_raw_s=t, timing="core in-process", repeats=n,
                             sectors=ns, sector_value=SECTOR_NAMES[sv], radius=radius,
                             **R.score(arr, q)))
        log(f"  horizon {settings}: {t:.3f} s, V mae {rows[-2]['mae']:.4f} "
            f"p99 {rows[-2]['p99']:.4f}")
    return rows


def multihillshade_rows(dem, z, g, R, log):
    lo, hi, _ = scene_statistics(z, g)
    multihillshade_tile(z[:40, :40], g.rows(0, 40), sky_samples_for_count(25))
    multihillshade_tile(z[:40, :40], g.rows(0, 40), sky_samples_for_count(25), shadows=False)
    configs = []
    for shadows in (True, False):
        for n in MH_COUNTS:
            s = sky_samples_for_count(n)
            rad, curv = 0.0, False
            if shadows and hi > lo:
                rad, curv = plan_radius(shadow_radius(hi - lo, s.ring_inclinations[0]), z, g)
            configs.append((shadows, n, s, rad, curv))
    timings = timed_rounds([lambda s=s, shadows=shadows, rad=rad, curv=curv:
                            multihillshade_tile(z, g, s, shadows, radius=rad, curvature=curv)
                            for shadows, _, s, rad, curv in configs])
    rows = []
    for (shadows, n, _, _, _), (V, t, k) in zip(configs, timings):
        settings = f"SAMPLES {n}, shadows {'on' if shadows else 'off'}"
        rows.append(dict(dem=dem["key"], family="multihillshade" if shadows else
                         "multihillshade-noshadow", method="skyshade:multihillshade",
                         settings=settings, quantity="V",
                         default=(n == MH_DEFAULT and shadows), time_s=t, time_raw_s=t,
                         timing="tile loop in-process", repeats=k, samples=n,
                         **R.score(V, "V")))
        log(f"  multihillshade {settings}: {t:.3f} s, mae {rows[-1]['mae']:.4f} "
            f"p99 {rows[-1]['p99']:.4f}")
    return rows
