"""Tables, plots, the montage and the HTML page of an experiment grid (matplotlib, Agg)."""
import html
import math
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import grid  # noqa: E402

# The measures shown per strategy: (CSV column, label, lower is better).
METRICS = [
    ("object.band_energy_distance", "texture-statistics distance (band energy) to truth", True),
    ("object.orientation_distance", "orientation-histogram distance to truth", True),
    ("object.patch_distance", "sliced Wasserstein over 7x7 patches to truth", True),
    ("object.tone_error", "tone error to truth (blurred luminance)", True),
    ("object.ssim", "SSIM to truth", False),
    ("band.tone_error", "silhouette band: tone error to truth", True),
    ("gap_share", "issue-10 gap share (lit - method) / (lit - floor)", False),
    ("atlas.band_energy_distance", "truth-free: texture distance to the atlas", True),
    ("atlas.patch_distance", "truth-free: patch distance to the atlas", True),
    ("object.source.seam_contrast", "truth-free: seam contrast (1 = seams do not show)", None),
    ("object.source.mean_run_length", "truth-free: mean copied run length, px", False),
    ("seconds", "seconds per case", True),
]
ORDER = ["floor", "envmap", "targeted", "coherent", "full-flann", "full-exact", "noise-init", "uniform-weights",
         "rgb-feature", "order-random", "order-interval", "window-3", "window-9", "patch-3", "patch-7",
         "silhouette-off"]


def save_png(path, rgb):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    plt.imsave(path, np.ascontiguousarray(rgb))


def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return float("nan")
    return v


def add_gap_share(rows, column="object.band_energy_distance"):
    """gap_share = (lit - method) / (lit - floor) per input with a truth, on `column` (the issue-10
    measure: 1 = as close to the truth as another hand, 0 = no better than the lit-sphere image)."""
    by_input = {}
    for r in rows:
        by_input.setdefault(r["input"], {})[r["strategy"]] = r
    for inp, rs in by_input.items():
        lit, fl = rs.get("envmap"), rs.get(grid.FLOOR)
        for r in rs.values():
            r["gap_share"] = float("nan")
            if lit is None or fl is None or column not in r:
                continue
            den = _num(lit[column]) - _num(fl[column])
            if math.isfinite(den) and abs(den) > 1e-12:
                r["gap_share"] = (_num(lit[column]) - _num(r[column])) / den


def _strategies(rows):
    present = {r["strategy"] for r in rows}
    return [s for s in ORDER if s in present] + sorted(present - set(ORDER))


TRUTH_FREE_SETS = ("bundled", "real")


def input_sets(rows):
    """{set name: inputs}, in the runner's order (main, large, tiny, bundled, real): each row names
    its set. Means are only compared within one set, so that every strategy is averaged over the
    same inputs. (Rows without a set, from older CSVs: main = procedural inputs full-exact did not
    run on, tiny = those it did, bundled = the rest.)"""
    sets = {}
    if all("set" in r for r in rows):
        for r in rows:
            sets.setdefault(r["set"], [])
            if r["input"] not in sets[r["set"]]:
                sets[r["set"]].append(r["input"])
        order = ["main", "large", "tiny", "bundled", "real"]
        return {k: sorted(sets[k]) for k in sorted(sets, key=lambda k: order.index(k) if k in order else 99)}
    exact = sorted({r["input"] for r in rows if r["strategy"] == "full-exact"})
    proc = sorted({r["input"] for r in rows if r["kind"] == "procedural"})
    main = [i for i in proc if i not in exact] or exact
    sets = {"main": main}
    if exact and exact != main:
        sets["tiny"] = exact
    bundled = sorted({r["input"] for r in rows if r["kind"] != "procedural"})
    if bundled:
        sets["bundled"] = bundled
    return sets


def summarise(rows, inputs=None):
    """{strategy: {metric: (mean, std, n)}} over the rows where the metric is finite; gap_share and
    the truth metrics over the inputs with a truth (the same inputs for every strategy that ran on
    them); the bundled inputs contribute only truth-free measures."""
    if inputs is not None:
        rows = [r for r in rows if r["input"] in set(inputs)]
    out = {}
    for s in _strategies(rows):
        rs = [r for r in rows if r["strategy"] == s]
        out[s] = {}
        for col, _, _ in METRICS:
            v = np.array([_num(r.get(col)) for r in rs])
            v = v[np.isfinite(v)]
            out[s][col] = (float(v.mean()) if v.size else float("nan"), float(v.std()) if v.size else float("nan"),
                           int(v.size))
    # The gap share of the means, robust where one input's lit - floor is small.
    col = "object.band_energy_distance"
    lit, fl = out.get("envmap", {}).get(col), out.get(grid.FLOOR, {}).get(col)
    for s in out:
        m = out[s][col]
        ok = lit and fl and m[2] and math.isfinite(lit[0] - fl[0]) and abs(lit[0] - fl[0]) > 1e-12
        out[s]["gap_of_means"] = ((lit[0] - m[0]) / (lit[0] - fl[0]), 0.0, m[2]) if ok else (float("nan"), 0.0, 0)
    return out


def findings_markdown(summary, cols=("object.band_energy_distance", "gap_of_means", "gap_share", "object.tone_error",
                                     "object.ssim", "band.tone_error", "object.source.seam_contrast", "seconds")):
    short = {"object.band_energy_distance": "texture dist", "gap_share": "gap share (mean)",
             "gap_of_means": "gap share of means", "band.tone_error": "band tone err", "object.tone_error": "tone err",
             "object.ssim": "SSIM", "object.source.seam_contrast": "seam contrast", "seconds": "s/case",
             "object.patch_distance": "patch SW", "atlas.band_energy_distance": "tex to atlas"}
    lines = ["| strategy | " + " | ".join(short.get(c, c) for c in cols) + " |",
             "|---|" + "---|" * len(cols)]
    for s, m in summary.items():
        cells = []
        for c in cols:
            mean, _, n = m.get(c, (float("nan"), 0, 0))
            cells.append("-" if not n or not math.isfinite(mean) else (f"{mean:.3f}" if abs(mean) < 100 else f"{mean:.0f}"))
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def plot_time_quality(path, rows, summary, inputs, title, col="object.band_energy_distance"):
    fig, ax = plt.subplots(figsize=(7, 4.8), dpi=100)
    truth_rows = [r for r in rows if r["input"] in set(inputs) and r["strategy"] != grid.FLOOR]
    strategies = [s for s in summary if s != grid.FLOOR]
    cmap = plt.get_cmap("tab10" if len(strategies) <= 10 else "tab20")
    ncolors = 10 if len(strategies) <= 10 else 20
    for i, s in enumerate(strategies):
        rs = [r for r in truth_rows if r["strategy"] == s]
        x = np.array([max(_num(r["seconds"]), 1e-3) for r in rs])
        y = np.array([_num(r.get(col)) for r in rs])
        ok = np.isfinite(y)
        if not ok.any():
            continue
        ax.scatter(x[ok], y[ok], s=8, alpha=0.25, color=cmap(i % ncolors))
        ax.scatter([np.median(x[ok])], [np.mean(y[ok])], s=60, color=cmap(i % ncolors), edgecolor="k", label=s,
                   zorder=3)
    fl = summary.get(grid.FLOOR, {}).get(col)
    if fl and math.isfinite(fl[0]):
        ax.axhline(fl[0], color="k", ls="--", lw=1, label="floor (another seed)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("seconds per case (one thread; median)")
    ax.set_ylabel("texture-statistics distance to truth (mean; log)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, ncol=2, loc="best")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_metrics(path, summary):
    n = len(METRICS)
    ncol = 3
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(13, 3.0 * nrow), dpi=80)
    names = list(summary)
    for ax, (col, label, lower) in zip(axes.flat, METRICS):
        mean = [summary[s][col][0] for s in names]
        std = [summary[s][col][1] for s in names]
        colors = ["#888" if s == grid.FLOOR else ("#c44" if s == "envmap" else "#48c") for s in names]
        ax.bar(range(len(names)), [m if math.isfinite(m) else 0 for m in mean],
               yerr=[e if math.isfinite(e) else 0 for e in std], color=colors, capsize=2)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=60, ha="right", fontsize=7)
        ax.set_title(label + ("" if lower is None else " (lower is better)" if lower else " (higher is better)"),
                     fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def montage(path, out_dir, rows, inputs, columns, cell=2.0):
    by = {(r["input"], r["strategy"]): r for r in rows if r.get("image")}
    inputs = [i for i in inputs if any((i, c) in by for c in columns)]
    columns = [c for c in columns if any((i, c) in by for i in inputs)]
    if not inputs or not columns:
        return False
    fig, axes = plt.subplots(len(inputs), len(columns), figsize=(cell * len(columns), cell * len(inputs) + 0.3),
                             dpi=80, squeeze=False)
    for i, inp in enumerate(inputs):
        for j, c in enumerate(columns):
            ax = axes[i][j]
            ax.set_xticks([])
            ax.set_yticks([])
            r = by.get((inp, c))
            if r is not None:
                ax.imshow(plt.imread(os.path.join(out_dir, r["image"])))
                tex = _num(r.get("object.band_energy_distance"))
                if math.isfinite(tex):
                    ax.set_xlabel(f"tex {tex:.2f}", fontsize=7, labelpad=1)
            else:
                ax.axis("off")
            if i == 0:
                ax.set_title("truth (seed 1)" if c == "truth" else ("floor (seed 2)" if c == grid.FLOOR else c), fontsize=8)
            if j == 0:
                ax.set_ylabel(inp, fontsize=7)
    fig.tight_layout(pad=0.3)
    fig.savefig(path)
    plt.close(fig)
    return True


def write_all(out, rows, summary, grid_seconds, quick=False):
    # A "truth" row per procedural input, so the montage can show it (drawn again here: cheap).
    truths = {}
    for r in rows:
        if r["kind"] == "procedural" and r["input"] not in truths:
            spec = (r["kind"], r["style"], r["target"], int(r["size"]), int(r["atlas_size"]))
            _, _, truth, _ = grid.build_input(spec)
            rel = os.path.join("images", r["input"].replace("/", "_") + "__truth.png")
            save_png(os.path.join(out, rel), truth)
            truths[r["input"]] = {"input": r["input"], "strategy": "truth", "image": rel, "kind": "procedural"}
    atlases = {}
    for r in rows:
        if r.get("atlas_image") and r["input"] not in atlases:
            atlases[r["input"]] = {"input": r["input"], "strategy": "atlas", "image": r["atlas_image"], "kind": r["kind"]}
    shown = rows + list(truths.values()) + list(atlases.values())
    cols = ["truth", grid.FLOOR, "envmap", "targeted", "coherent", "full-flann", "full-exact"]
    size = 64 if quick else 160
    proc = [f"{s}/{t}{size}" for t in (("sphere",) if quick else ("torus", "bunny")) for s in grid.STYLES]
    montage(os.path.join(out, "montage.png"), out, shown, proc, cols)
    large = [f"{s}/{t}320" for t in ("torus", "sphere") for s in grid.STYLES]
    montage(os.path.join(out, "montage_large.png"), out, shown, large, cols, cell=2.6)
    ablation_cols = ["truth", "targeted"] + [s for s in summary if grid.STRATEGIES.get(s, (0, 0, 0, ""))[3] == "ablation"]
    montage(os.path.join(out, "montage_ablations.png"), out, shown, [f"{s}/torus{size}" for s in grid.STYLES],
            ablation_cols, cell=1.6)
    main4 = ["atlas", "envmap", "targeted", "coherent", "full-flann"]
    bundled = sorted({r["input"] for r in rows if r["kind"] == "bundled"})
    montage(os.path.join(out, "montage_bundled.png"), out, shown, bundled, main4)
    real = sorted({r["input"] for r in rows if r["kind"] == "real"})
    real = [i for i in real if "/bunny" in i] or real
    montage(os.path.join(out, "montage_real.png"), out, shown, real, main4)
    sets = input_sets(rows)
    plot_time_quality(os.path.join(out, "time_quality.png"), rows, summary, sets["main"],
                      f"Time against quality ({len(sets['main'])} procedural inputs with ground truth)")
    if "tiny" in sets:
        plot_time_quality(os.path.join(out, "time_quality_tiny.png"), rows, summarise(rows, sets["tiny"]),
                          sets["tiny"], f"Time against quality ({len(sets['tiny'])} tiny inputs, with full-exact)")
    if "large" in sets:
        plot_time_quality(os.path.join(out, "time_quality_large.png"), rows, summarise(rows, sets["large"]),
                          sets["large"], f"Time against quality ({len(sets['large'])} inputs at 320 px from a 128 px atlas)")
    plot_metrics(os.path.join(out, "metrics.png"), summary)
    with open(os.path.join(out, "findings.md"), "w") as f:
        f.write(findings_text(rows))
    _html(out, rows, summary, grid_seconds)


def findings_text(rows):
    sets = input_sets(rows)
    text = []
    for name, inputs in sets.items():
        summ = summarise(rows, inputs)
        text.append(f"**{name}** ({len(inputs)} inputs: {', '.join(inputs[:3])}{', ...' if len(inputs) > 3 else ''})\n")
        if name in TRUTH_FREE_SETS:
            text.append(findings_markdown(summ, cols=("atlas.band_energy_distance", "atlas.patch_distance",
                                                      "object.source.seam_contrast", "seconds")))
            failed = sorted({r["input"].split("/")[0] + ": " + r["error"] for r in rows
                             if r["input"] in set(inputs) and r.get("error")})
            if failed:
                text.append("\nNot calibrated (no output): " + "; ".join(failed))
        else:
            text.append(findings_markdown(summ))
        text.append("")
    return "\n".join(text) + "\n"


def _html(out, rows, summary, grid_seconds):
    tables = []
    for name, inputs in input_sets(rows).items():
        summ = summary if name == "main" else summarise(rows, inputs)
        cols = [c for c, _, _ in METRICS if any(summ[s][c][2] for s in summ)] + (["gap_of_means"] if name not in TRUTH_FREE_SETS else [])
        head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
        body = []
        for s, m in summ.items():
            cells = "".join(
                f"<td>{m[c][0]:.3f}<small> ±{m[c][1]:.3f} (n={m[c][2]})</small></td>" if m[c][2] else "<td>-</td>"
                for c in cols)
            body.append(f"<tr><th>{html.escape(s)}</th>{cells}</tr>")
        tables.append(f"<h2>Set {html.escape(name)}: {len(inputs)} inputs</h2>"
                      f"<table><tr><th>strategy</th>{head}</tr>{''.join(body)}</table>")
    imgs = [(f, t) for f, t in [("montage.png", "Outputs side by side (procedural styles with ground truth)"),
                                ("montage_ablations.png", "Ablations of the paper preset (torus target)"),
                                ("montage_large.png", "Targets twice the atlas's size (320 px from 128 px)"),
                                ("montage_bundled.png", "Bundled style spheres on the bundled meshes (no truth)"),
                                ("montage_real.png", "Real drawn spheres and matcaps on the bunny (no truth)"),
                                ("time_quality.png", "Time against quality"),
                                ("time_quality_large.png", "Time against quality, targets twice the atlas"),
                                ("time_quality_tiny.png", "Time against quality, tiny inputs (full-exact)"),
                                ("metrics.png", "Each metric per strategy (mean ± std over the main inputs)")]
            if os.path.exists(os.path.join(out, f))]
    fig_html = "\n".join(f'<h2>{html.escape(t)}</h2><p><a href="{f}"><img src="{f}" style="max-width:100%"></a></p>'
                         for f, t in imgs)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>stylespheres experiments</title>
<style>body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse;font-size:12px}}
td,th{{border:1px solid #ccc;padding:3px 6px;text-align:right}} small{{color:#888}}</style></head><body>
<h1>Search strategies and ablations</h1>
<p>{len(rows)} cases in {grid_seconds:.0f} s. Per-case rows: <a href="results.csv">results.csv</a>.
Truth metrics over the procedural inputs (truth = the same style and seed drawn on the target; floor =
another seed); truth-free metrics over every input. gap share = (lit - method) / (lit - floor) on the
texture-statistics distance (band energy) in the object.</p>
{''.join(tables)}
{fig_html}
</body></html>"""
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write(page)
