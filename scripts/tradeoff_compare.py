"""What `make bench`'s tradeoff concludes from its rows: the Pareto fronts, each peer against
the horizon defaults and against the cheapest horizon setting at equal or lower error, and the
generated sentences."""
import re

from tradeoff_scoring import DEMS


CHARTED = ("V", "SVF")


def mark_pareto(rows):
    for metric in ("mae", "p99"):
        for dem in {r["dem"] for r in rows}:
            for q in CHARTED:
                pts = [r for r in rows if r["dem"] == dem and r["quantity"] == q]
                for r in pts:
                    r[f"pareto_{metric}"] = not any(
                        o is not r and o["time_s"] <= r["time_s"] and o[metric] <= r[metric]
                        and (o["time_s"] < r["time_s"] or o[metric] < r[metric]) for o in pts)


def default_row(rows, dem, quantity="V"):
    for r in rows:
        if r["dem"] == dem and r["family"] == "horizon" and r["default"] and \
                r["quantity"] == quantity:
            return r
    return None


def add_ratios(rows):
    """For every row that is not the horizon algorithm: the fastest horizon setting with both
    errors at most as large (and the time ratio), and the time ratio to the horizon default."""
    for r in rows:
        if r["family"] == "horizon" or r["quantity"] not in CHARTED:
            continue
        ours = [h for h in rows if h["family"] == "horizon" and h["dem"] == r["dem"]
                and h["quantity"] == r["quantity"]]
        ok = [h for h in ours if h["mae"] <= r["mae"] and h["p99"] <= r["p99"]]
        if ok:
            best = min(ok, key=lambda h: h["time_s"])
            r["match"] = best["settings"]
            r["speedup_match"] = r["time_s"] / best["time_s"]
        else:
            r["match"] = "none of the horizon settings run reaches both its errors"
        d = default_row(rows, r["dem"], r["quantity"])
        if d is not None:
            r["speedup_default"] = r["time_s"] / d["time_s"]


def _times(r):
    """'N.Nx faster' / 'N.Nx slower' for a time ratio peer / ours."""
    return f"{r:.1f}x faster" if r >= 1 else f"{1 / r:.1f}x slower"


def peer_comparisons(rows):
    """One dict per peer run (charted quantities): the peer, the horizon default and the
    cheapest horizon setting at equal or lower error (both mean and p99), with time ratios."""
    out = []
    for dem in DEMS:
        for q in CHARTED:
            d = default_row(rows, dem["key"], q)
            if d is None:
                continue
            for r in rows:
                if r["dem"] != dem["key"] or r["quantity"] != q or r["family"] not in (
                        "rvt", "saga", "grass", "gdal"):
                    continue
                c = dict(dem=dem["key"], quantity=q, peer=r, default=d,
                         default_better=d["mae"] <= r["mae"] and d["p99"] <= r["p99"],
                         ratio_default=r["time_s"] / d["time_s"])
                ours = [h for h in rows if h["family"] == "horizon" and h["dem"] == dem["key"]
                        and h["quantity"] == q and h["mae"] <= r["mae"] and h["p99"] <= r["p99"]]
                if ours:
                    m = min(ours, key=lambda h: h["time_s"])
                    c.update(match=m, ratio_match=r["time_s"] / m["time_s"])
                out.append(c)
    return out


def ratio_lines(rows):
    """Sentences: each peer against the horizon default and its cheapest match."""
    out = []
    for c in peer_comparisons(rows):
        r, d = c["peer"], c["default"]
        s = (f"{c['dem']}, {c['quantity']}: {r['method']} ({r['settings']}): {r['time_s']:.3g} s, "
             f"error {r['mae']:.4f} mean / {r['p99']:.4f} p99. Horizon defaults: "
             f"{d['time_s']:.3g} s, {d['mae']:.4f} / {d['p99']:.4f}, "
             + ("more accurate on both" if c["default_better"] else "NOT more accurate on both")
             + f", {_times(c['ratio_default'])}.")
        if "match" in c:
            s += (f" Cheapest horizon setting at equal or lower error ({c['match']['settings']}): "
                  f"{c['match']['time_s']:.3g} s, {_times(c['ratio_match'])}.")
        else:
            s += " No horizon setting run reaches both its errors."
        out.append(s)
    return out


def verdict_lines(rows):
    """What the chart shows about the horizon defaults, per raster and quantity (generated)."""
    out = []
    comps = peer_comparisons(rows)
    for dem in DEMS:
        for q in CHARTED:
            d = default_row(rows, dem["key"], q)
            if d is None:
                continue
            front = [m for m in ("mae", "p99") if d.get(f"pareto_{m}")]
            where = ("on the Pareto front of both errors" if len(front) == 2 else
                     f"on the Pareto front of the {'mean' if front == ['mae'] else 'p99'} error "
                     "only" if front else "not on the Pareto front")
            cs = [c for c in comps if c["dem"] == dem["key"] and c["quantity"] == q]
            beaten = [c for c in cs if c["default_better"] and c["ratio_default"] >= 1]
            worse_fast = [c for c in cs if c["default_better"] and c["ratio_default"] < 1]
            lost = [c for c in cs if not c["default_better"]]
            s = (f"{dem['key']}, {q}: the horizon defaults ({d['time_s']:.3g} s, mean "
                 f"{d['mae']:.4f}, p99 {d['p99']:.4f}) are {where}")
            if beaten:
                s += ("; more accurate (both errors) and faster than "
                      + ", ".join(f"{_peer_name(c)} ({c['ratio_default']:.1f}x)" for c in beaten))
            if worse_fast:
                s += ("; more accurate than, but slower than, "
                      + ", ".join(f"{_peer_name(c)} (which runs {1 / c['ratio_default']:.1f}x "
                                  f"faster at {c['peer']['mae'] / max(d['mae'], 1e-12):.0f}x our "
                                  "mean error)" for c in worse_fast))
            if lost:
                s += ("; NOT more accurate on both errors than "
                      + ", ".join(f"{_peer_name(c)} ({c['peer']['mae']:.4f} / "
                                  f"{c['peer']['p99']:.4f})" for c in lost))
            if not cs:
                s += "; no peer scored on this quantity ran"
            out.append(s + ".")
    return out


def _peer_name(c):
    r = c["peer"]
    return f"{r['method'].split(' ')[0]} {short_label(r)}".strip()


def short_label(r):
    f = r["family"]
    if f == "horizon":
        if r.get("radius") is not None:
            return f"R{r['radius']:g}m"
        return (str(r["sectors"]) if r.get("sector_value") == "centre"
                else f"{r['sectors']}{'mean' if r['sector_value'] == 'mean4' else 'max'}")
    if f.startswith("multihillshade"):
        return str(r["samples"])
    if f == "rvt":
        m = re.search(r"n_dir (\d+), svf_r_max (\d+)", r["settings"])
        return f"{m.group(1)}d r{m.group(2)}" if m else ""
    if f == "saga":
        m = re.search(r"NDIRS (\d+), RADIUS (\S+) m", r["settings"])
        return f"{m.group(1)}d r{m.group(2)}" if m else ""
    if f == "grass":
        m = re.search(r"\((\d+) directions\), maxdistance (.*)", r["settings"])
        return f"{m.group(1)}d {'all' if 'whole' in m.group(2) else m.group(2)}" if m else ""
    return ""
