#!/usr/bin/python3
"""results/bench.json and results/BENCH.md from Google Benchmark JSON outputs.

usage: bench_report.py OUT_JSON OUT_MD BENCH.json [BENCH.json ...]
"""
import json
import os
import platform
import re
import subprocess
import sys
from collections import defaultdict

# The tool's writer, as the sweep report uses it: whole files or none.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "eval", "cli"))
from sweep_report import write_atomic  # noqa: E402


def args_of(name):
    """'BM_Extract/N:1000/F:1000/threads:2/real_time' -> ('BM_Extract', {'N': 1000, ...})."""
    parts = name.split("/")
    args = {}
    for p in parts[1:]:
        if ":" in p:
            k, v = p.split(":", 1)
            if v.isdigit():
                args[k] = int(v)
    return parts[0], args


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    out_json, out_md, inputs = sys.argv[1], sys.argv[2], sys.argv[3:]
    merged = {"context": None, "benchmarks": []}
    for path in inputs:
        data = json.load(open(path))
        merged["context"] = merged["context"] or data["context"]
        # With repetitions, the medians stand for each benchmark (named without "_median").
        medians = [b for b in data["benchmarks"] if b.get("aggregate_name") == "median"]
        for b in medians:
            if b["name"].endswith("_median"):
                b["name"] = b["name"][: -len("_median")]
        merged["benchmarks"] += medians or [b for b in data["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    write_atomic(out_json, lambda f: f.write(json.dumps(merged, indent=1).encode()))

    ms = {}  # (bench, frozenset args) -> ms
    rows = defaultdict(list)
    by = {}
    for b in merged["benchmarks"]:
        name, args = args_of(b["name"])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        t = b["real_time"] * scale
        key = (name, tuple(sorted(args.items())))
        ms[key] = t
        by[key] = b
        rows[name].append((args, t, b))

    def get(name, **kw):
        return ms.get((name, tuple(sorted(kw.items()))))

    ctx = merged["context"]
    nproc = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    md = ["# Benchmarks", ""]
    md.append(f"Measured by `./run.sh bench` on {ctx['date']}: {nproc} cores ({cpu_model()}), "
              f"Google Benchmark {ctx.get('library_version', '')}, {ctx.get('library_build_type', '')} "
              "benchmark library, armature built Release. Each figure is the median of the repetitions "
              "within one run: 5 for the stages, interleaved at random through the run, 3 for I/O. "
              "Absolute times drift on these shared machines (the other core is sometimes busy), "
              "ratios less so. Raw numbers: `results/bench.json`.")
    md.append("")

    # Targets.
    md.append("## Targets")
    md.append("")
    md.append("| target | measured | met |")
    md.append("|---|---|---|")
    checks = []
    stream = {th: get("BM_StreamInput", N=1000, F=1000, threads=th) for th in (1, 2)}
    e2 = get("BM_Extract", N=1000, F=1000, threads=2)
    if stream[2] and e2:
        checks.append(("BM_Extract N=1000 F=1000, 2 threads ≤ 10 × BM_StreamInput (2 threads)",
                       f"{e2 / stream[2]:.0f} × ({e2:.1f} ms vs {stream[2]:.3f} ms)", e2 / stream[2] <= 10))
    h1, h2 = get("BM_Hypotheses", P=64, F=1000, threads=1), get("BM_Hypotheses", P=64, F=1000, threads=2)
    if h1 and h2:
        checks.append(("BM_Hypotheses P=64 F=1000: 2 threads ≥ 1.7 × faster than 1", f"{h1 / h2:.2f} × ({h1:.1f} → {h2:.1f} ms)", h1 / h2 >= 1.7))
    for th in (1, 2):
        small = by.get(("BM_Pyramid", tuple(sorted({"T": 2000, "F": 1000, "threads": th}.items()))))
        big = by.get(("BM_Pyramid", tuple(sorted({"T": 32000, "F": 1000, "threads": th}.items()))))
        if small and big:
            per_small = get("BM_Pyramid", T=2000, F=1000, threads=th) / small["T"]
            per_big = get("BM_Pyramid", T=32000, F=1000, threads=th) / big["T"]
            checks.append((f"BM_Pyramid F=1000, {th} thread(s): time per triangle·frame grows ≤ 1.3 × from T=2k to 32k",
                           f"{per_big / per_small:.2f} × ({1e6 * per_small / 1000:.1f} → {1e6 * per_big / 1000:.1f} ns)", per_big / per_small <= 1.3))
    def peak_of(n, f, cut):
        return by.get(("BM_ExtractPeakMemory", tuple(sorted({"N": n, "F": f, "incomplete_pct": cut, "iterations": 3}.items()))))
    peak = peak_of(1000, 1000, 0)
    if peak:
        checks.append(("peak memory of `armature extract`, N=1000 F=1000 ≤ 150 MB", f"{peak['peak_rss_MB']:.0f} MB", peak["peak_rss_MB"] <= 150))
    dense, cut = peak_of(20000, 300, 0), peak_of(20000, 300, 10)
    if cut:
        ratio = cut["peak_per_positions"]
        checks.append(("peak memory of `armature extract`, N=20000 F=300 with a tenth of the tracks incomplete < 3 × the positions",
                       f"{ratio:.2f} × ({cut['peak_rss_MB']:.0f} MB for {cut['positions_MB']:.0f} MB)", ratio < 3))
    if dense and cut:
        per = {k: 1e9 / b["items_per_second"] for k, b in (("complete", dense), ("incomplete", cut))}
        checks.append(("time per point·frame of `armature extract`, N=20000 F=300: a tenth incomplete against complete (measured, no target)",
                       f"{per['incomplete'] / per['complete']:.2f} × ({per['complete']:.0f} → {per['incomplete']:.0f} ns)", None))
    csv = by.get(("BM_ReadCsv", ()))
    if csv:
        rate = csv["items_per_second"] / 1e6
        checks.append(("CSV reading ≥ 5 million rows/s (1 000 000 rows)", f"{rate:.1f} M rows/s", rate >= 5))
    for what, measured, ok in checks:
        md.append(f"| {what} | {measured} | {'–' if ok is None else 'yes' if ok else '**no**'} |")
    md.append("")

    # Where the time goes.
    md.append("## Where the time goes (BM_Extract, N = 1000 points, F = 1000 frames)")
    md.append("")
    md.append("| threads | total ms | triangulate | filter | orientation | pyramid | parts | joints | × stream, same threads |")
    md.append("|---|---|---|---|---|---|---|---|---|")
    for th in (1, 2):
        b = by.get(("BM_Extract", tuple(sorted({"N": 1000, "F": 1000, "threads": th}.items()))))
        if not b:
            continue
        total = get("BM_Extract", N=1000, F=1000, threads=th)
        cells = [f"{b.get('ms_' + k, float('nan')):.1f}" for k in ("triangulate", "filter", "orientation", "pyramid", "parts", "joints")]
        md.append(f"| {th} | {total:.1f} | " + " | ".join(cells) + f" | {total / stream[th]:.0f} |")
    md.append("")

    # Per-stage tables.
    for name in ["BM_StreamInput", "BM_Triangulate", "BM_Filter", "BM_Orientation", "BM_Extract", "BM_Pyramid", "BM_Hypotheses",
                 "BM_ReadCsv", "BM_ExtractPeakMemory"]:
        if name not in rows:
            continue
        md.append(f"## {name}")
        md.append("")
        sizes = sorted({tuple((k, v) for k, v in a.items() if k != "threads") for a, _, _ in rows[name]})
        has_threads = any("threads" in a for a, _, _ in rows[name])
        head = "| " + " | ".join(k for k, _ in sizes[0]) + (" | 1 thread ms | 2 threads ms | speedup" if has_threads else " | ms")
        if name in ("BM_Filter", "BM_Orientation", "BM_Extract", "BM_Triangulate"):
            head += " | 2 threads × stream"
        head += " |"
        md.append(head)
        md.append("|" + "---|" * (head.count("|") - 1))
        for size in sizes:
            d = dict(size)
            cells = [str(v) for _, v in size]
            if has_threads:
                t1, t2 = get(name, **d, threads=1), get(name, **d, threads=2)
                cells += [f"{t1:.3g}" if t1 else "–", f"{t2:.3g}" if t2 else "–", f"{t1 / t2:.2f}" if t1 and t2 else "–"]
            else:
                t = ms.get((name, tuple(sorted(d.items()))))
                cells.append(f"{t:.3g}" if t else "–")
            if name in ("BM_Filter", "BM_Orientation", "BM_Extract", "BM_Triangulate"):
                st = get("BM_StreamInput", N=d["N"], F=d["F"], threads=2)
                t2 = get(name, **d, threads=2)
                cells.append(f"{t2 / st:.1f}" if st and t2 else "–")
            md.append("| " + " | ".join(cells) + " |")
        md.append("")

    md.append(open(sys.argv[0].replace("bench_report.py", "BENCH_NOTES.md")).read())
    write_atomic(out_md, lambda f: f.write(("\n".join(md) + "\n").encode()))
    print(f"wrote {out_json} and {out_md}")


if __name__ == "__main__":
    main()
