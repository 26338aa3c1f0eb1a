#!/usr/bin/python3
"""Summary (Markdown) and plots (PNG) of an armature sweep CSV.

usage: sweep_report.py SWEEP.csv COLUMNS.json OUTDIR NAME
Writes OUTDIR/NAME.md and OUTDIR/NAME-<axis>.png for every axis that varies: the data's axes
and the method settings that vary within a method (COLUMNS.json lists both). The metrics
summarised, their labels, units and directions are the ones `armature sweep` describes in
COLUMNS.json (from the tool's metric table), not a list of this script's. Uses only the standard
library and Debian's python3-matplotlib.
"""
import csv
import json
import math
import os
import statistics
import sys
import tempfile
from collections import defaultdict, Counter

import matplotlib

matplotlib.use("Agg")
# SVG text stays text (a tenth of the size of glyphs drawn as paths), and is editable.
matplotlib.rcParams["svg.fonttype"] = "none"
import matplotlib.pyplot as plt  # noqa: E402

UNITS = {"sigma": "px", "elastic": "px", "spacing": "px", "density": "per 1000 px²"}


def write_atomic(path, write):
    """Replaces `path` whole or not at all, as the tool's own writer does (json.h): write(file)
    fills a temporary created exclusively beside it, which is synced and renamed over it, or
    removed on any error."""
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path) or ".", prefix=f".{os.path.basename(path)}.partial-")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # mkstemp's 0600 widened as a new file's would be
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def varying_axes(columns, rows):
    """The data axes and method settings that take more than one value within some method."""
    out = []
    for key in columns["axes"] + columns["settings"]:
        per_method = defaultdict(set)
        for r in rows:
            per_method[r["method"]].add(r[key])
        if any(len(v) > 1 for v in per_method.values()):
            out.append(key)
    return out


def number(text):
    try:
        return float(text)
    except ValueError:
        return text


def summary_metrics(columns):
    """(column, label, format, better, unit) of each metric the tool marks for the summary."""
    out = []
    for m in columns["metrics"]:
        if not m["summary"]:
            continue
        label = m["label"] + (f" ({m['unit']})" if m["unit"] not in ("", "fraction", "count") else "")
        out.append((m["name"], label, "{:.1%}" if m["unit"] == "fraction" else "{:.2f}", m["better"], m["unit"]))
    return out


# Each method its own line style and marker, so that a line that coincides with another's
# still shows; noise axes, which start at 0 and span decades, on a symmetric-log scale.
STYLES = ["-", "--", ":", "-."]
MARKERS = ["o", "s", "^", "D", "v", "x", "P", "*"]
LOG_AXES = ("density", "frames", "life")
SYMLOG_AXES = ("sigma", "elastic", "outliers", "dropout")
# Axes whose 0 is the limit at the far end (life 0: one track per point, as long as the
# sequence): drawn to the right of the largest value, labelled so.
ZERO_IS_WHOLE = {"life": "0 (whole)"}


def set_y_range(ax, key, unit, highest):
    """Rates (recall, precision) on [0, 1]; fractions (misclassification) from 0, never on a
    range narrower than 5 points, so that a constant does not fill the axis with noise."""
    if key.endswith(".recall") or key.endswith(".precision"):
        ax.set_ylim(-0.03, 1.03)
    elif unit == "fraction":
        ax.set_ylim(-0.002, max(0.05, 1.1 * highest))


def value(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else math.nan


def mean_sd(values):
    vals = [v for v in values if not math.isnan(v)]
    if not vals:
        return math.nan, math.nan, 0
    return statistics.fmean(vals), (statistics.stdev(vals) if len(vals) > 1 else 0.0), len(vals)


def fmt(fmt_, m, sd):
    if math.isnan(m):
        return "–"
    return fmt_.format(m) + " ± " + fmt_.format(sd).rstrip("%") + ("%" if fmt_.endswith("%}") else "")


def main():
    path, columns_path, outdir, name = sys.argv[1:5]
    with open(columns_path) as f:
        columns = json.load(f)
    metrics = summary_metrics(columns)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    AXES = varying_axes(columns, rows) or ["sigma"]
    methods = list(dict.fromkeys(r["method"] for r in rows))
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    seeds = sorted({r["seed"] for r in rows}, key=int)
    noise_key = lambda r: tuple(r[a] for a in AXES)  # noqa: E731
    points = sorted({noise_key(r) for r in rows}, key=lambda p: [(isinstance(number(v), str), number(v)) for v in p])
    failed = [r for r in rows if r["error"]]

    groups = defaultdict(list)  # (scene, noise, method) -> rows
    for r in rows:
        groups[(r["scene"], noise_key(r), r["method"])].append(r)

    md = [f"# Sweep `{name}`", ""]
    frames = sorted({int(r["frames"]) for r in rows})
    md.append(f"{len(rows)} extractions: {len(scenes)} scene(s) × {len(points)} point(s) of the axes "
              f"({', '.join(AXES)}) × {len(seeds)} seed(s) × {len(methods)} method(s) ({', '.join(methods)}); "
              f"{'/'.join(map(str, frames))} frames. Cells are mean ± standard deviation over seeds; "
              "misclassification counts unassigned points; joint error is the mean over frames of "
              "the distance to Box2D's joint, over matched joints. "
              f"{len(failed)} extraction(s) failed" + (":" if failed else "."))
    for r in failed[:10]:
        md.append(f"- run {r['run']} {r['method']}: {r['error']}")
    md.append("")
    md.append("## Overall (mean over every run)")
    md.append("")
    md.append("| method | " + " | ".join(m[1] for m in metrics) + " |")
    md.append("|---|" + "---|" * len(metrics))
    for meth in methods:
        cells = []
        for key, _, f_, _, _ in metrics:
            m, sd, _ = mean_sd([value(r, key) for r in rows if r["method"] == meth])
            cells.append(fmt(f_, m, sd))
        md.append(f"| {meth} | " + " | ".join(cells) + " |")
    md.append("")
    for scene in scenes:
        md.append(f"## {scene}")
        md.append("")
        md.append("| " + " | ".join(AXES) + " | method | " + " | ".join(m[1] for m in metrics) + " |")
        md.append("|" + "---|" * (len(AXES) + 1 + len(metrics)))
        for p in points:
            for meth in methods:
                g = groups.get((scene, p, meth))
                if not g:
                    continue
                cells = [fmt(f_, *mean_sd([value(r, key) for r in g])[:2]) for key, _, f_, _, _ in metrics]
                md.append("| " + " | ".join(p) + f" | {meth} | " + " | ".join(cells) + " |")
        md.append("")

    # Plots: one figure per varying axis, the other axes at their most common value.
    for ai, axis in enumerate(AXES):
        values = {p[ai] for p in points}
        if len(values) < 2:
            continue
        # The other axes stay at their most common values.
        others = [Counter(p[k] for p in points).most_common(1)[0][0] for k in range(len(AXES))]
        line_points = [p for p in points if all(k == ai or p[k] == others[k] for k in range(len(AXES)))]
        if len(line_points) < 2:
            continue
        if any(isinstance(number(v), str) for v in values):
            continue  # a choice setting: the tables show it
        fixed = ", ".join(f"{AXES[k]} = {others[k]}" for k in range(len(AXES)) if k != ai)
        positive = sorted(float(v) for v in values if float(v) > 0)
        whole_at = 2 * positive[-1] if axis in ZERO_IS_WHOLE and positive else None

        def at(v):
            return whole_at if whole_at is not None and float(v) == 0 else float(v)

        fig, axes_ = plt.subplots(len(scenes), len(metrics), figsize=(3.2 * len(metrics), 2.6 * len(scenes)),
                                  squeeze=False)
        runs = set()  # runs per point
        for si, scene in enumerate(scenes):
            for mi, (key, label, _, better, unit) in enumerate(metrics):
                ax = axes_[si][mi]
                highest = 0.0
                for mk, meth in enumerate(methods):
                    xs, ms, lo, hi = [], [], [], []
                    for p in line_points:
                        rows_here = groups.get((scene, p, meth), [])
                        if rows_here:
                            runs.add(len(rows_here))
                        vals = [value(r, key) for r in rows_here]
                        vals = [v for v in vals if not math.isnan(v)]
                        if not vals:
                            continue
                        xs.append(at(p[ai]))
                        ms.append(statistics.fmean(vals))
                        lo.append(min(vals))
                        hi.append(max(vals))
                    if xs:
                        xs, ms, lo, hi = map(list, zip(*sorted(zip(xs, ms, lo, hi))))
                        line, = ax.plot(xs, ms, linestyle=STYLES[mk % len(STYLES)],
                                        marker=MARKERS[mk % len(MARKERS)], ms=4, mfc="none", lw=1.2, label=meth)
                        ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.12)
                        highest = max(highest, max(hi))
                set_y_range(ax, key, unit, highest)
                ax.set_title(f"{scene}: {label}" if mi == 0 else label, fontsize=8)
                ax.tick_params(labelsize=7)
                ax.grid(alpha=0.3)
                if axis in LOG_AXES:
                    ax.set_xscale("log")
                    if whole_at is not None:
                        ax.set_xticks(positive + [whole_at], [f"{v:g}" for v in positive] + [ZERO_IS_WHOLE[axis]])
                        ax.minorticks_off()
                elif axis in SYMLOG_AXES:
                    if positive:
                        ax.set_xscale("symlog", linthresh=positive[0])
                        ax.set_xlim(min(0.0, positive[0]), positive[-1] * 1.15)
                if si == len(scenes) - 1:
                    ax.set_xlabel(f"{axis} ({UNITS[axis]})" if axis in UNITS else axis, fontsize=8)
        axes_[0][0].legend(fontsize=7)
        n = (f"{min(runs)}" if len(runs) == 1 else f"{min(runs)}–{max(runs)}") if runs else "0"
        fig.suptitle(f"{name}: metrics vs {axis} ({fixed}); line = mean over {n} runs per point, "
                     "band = min–max", fontsize=9)
        fig.tight_layout(rect=(0, 0, 1, 0.97))
        png = f"{outdir}/{name}-{axis}.png"
        write_atomic(png, lambda f: fig.savefig(f, dpi=90, format="png"))
        write_atomic(f"{outdir}/{name}-{axis}.svg", lambda f: fig.savefig(f, format="svg"))
        plt.close(fig)
        md.append(f"![{axis}]({name}-{axis}.png)")
        md.append("")

    write_atomic(f"{outdir}/{name}.md", lambda f: f.write(("\n".join(md) + "\n").encode()))
    print(f"wrote {outdir}/{name}.md")


if __name__ == "__main__":
    main()
