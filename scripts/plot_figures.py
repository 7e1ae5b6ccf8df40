#!/usr/bin/env python3
"""Draws the figures of docs/ from the benchmarks' JSON.

    plot_figures.py [all] [--docs DIR] [--out DIR]   every figure of DIR (default docs/)
    plot_figures.py quality QUALITY.json OUT.png     bench_quality's error against time (a sweep
                                                     with --materials draws both tracer models)
    plot_figures.py pem-build PEM_BUILD.json OUT.png bench_pem --bench's build times
"""
import argparse
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # headless: no display on the machines that run this
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

# Figures are 8 in wide at 200 dpi (1600 px): at the width a Markdown page shows them,
# the 8 pt text stays readable.
WIDTH_IN = 8.0
DPI = 200

CASE_TITLES = {
    "boxtextured_spiaggia_exr": "textured box, spiaggia",
    "helmet_venice": "helmet, venice",
    "mirror_sphere_venice": "mirror sphere, venice",
    "sphere_plane_spiaggia": "sphere on plane, spiaggia",
    "spheres_studio": "1 M-triangle spheres, studio",
    "suzanne_apartment": "Suzanne, apartment",
}
FILTER_STYLE = {"fast": dict(color="#1f77b4", marker="o"), "exact": dict(color="#ff7f0e", marker="^")}
PRESET_COLOR = "#2ca02c"
TRACER_COLOR = "#d62728"
PEM_LOBES_COLOR = "#9467bd"
FRONT_COLOR = "black"


def style():
    plt.rcParams.update({
        "font.size": 8, "axes.titlesize": 8.5, "axes.labelsize": 8, "xtick.labelsize": 7,
        "ytick.labelsize": 7, "legend.fontsize": 7.5, "axes.grid": True, "grid.alpha": 0.3,
        "grid.linewidth": 0.5, "savefig.dpi": DPI,
    })


def plain_number(v, _pos=None):
    """Tick labels as 0.1, 1, 10 rather than 10^-1 on log axes."""
    if v <= 0:
        return ""
    return f"{v:g}" if v >= 0.01 else f"{v:.0e}"


def set_scale(ax, axis, values):
    """A log axis where the values span about a decade or more, else linear."""
    values = [v for v in values if v is not None and v > 0 and math.isfinite(v)]
    if not values or max(values) / min(values) < 5:
        return
    getattr(ax, f"set_{axis}scale")("log")
    target = ax.xaxis if axis == "x" else ax.yaxis
    target.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    target.set_major_formatter(FuncFormatter(plain_number))
    target.set_minor_formatter(NullFormatter())


def pareto_front(points):
    """The (time, error) points no other point beats on both, by increasing time."""
    front, best = [], math.inf
    for t, e in sorted(p for p in points if p[0] > 0 and p[1] > 0):
        if e < best:
            front.append((t, e))
            best = e
    return front


def label_apart(ax, items, offset, ha, color):
    """Labels (x, y, text) at an offset, leaving out those that would sit on the one before."""
    placed = []
    for x, y, text in items:
        px, py = ax.transData.transform((x, y))
        if any(abs(px - qx) < 22 and abs(py - qy) < 12 for qx, qy in placed):
            continue
        placed.append((px, py))
        ax.annotate(text, (x, y), textcoords="offset points", xytext=offset, ha=ha, fontsize=6, color=color,
                    bbox=dict(boxstyle="square,pad=0.05", facecolor="white", edgecolor="none", alpha=0.7))


def measured(point):
    return not point.get("failed") and point.get("warm_s") and point.get("rel_rmse")


def plot_case(ax, case):
    points = [p for p in case["points"] if measured(p)]
    pem = [p for p in points if p["renderer"] == "pem" and "preset" not in p]
    presets = [p for p in points if "preset" in p]
    tracer = sorted((p for p in points if p["renderer"] == "reference" and p.get("reference_model", "gltf") == "gltf"),
                    key=lambda p: p["samples"])
    lobes = sorted((p for p in points if p["renderer"] == "reference" and p.get("reference_model") == "pem"),
                   key=lambda p: p["samples"])
    for name, st in FILTER_STYLE.items():
        sel = [p for p in pem if p.get("pem_filter") == name]
        ax.scatter([p["warm_s"] for p in sel], [100 * p["rel_rmse"] for p in sel], s=9, alpha=0.55,
                   linewidths=0, zorder=2, **st)
    ax.plot([p["warm_s"] for p in tracer], [100 * p["rel_rmse"] for p in tracer], color=TRACER_COLOR,
            marker="s", markersize=3.5, linewidth=1.2, zorder=3)
    if lobes:
        ax.plot([p["warm_s"] for p in lobes], [100 * p["rel_rmse"] for p in lobes], color=PEM_LOBES_COLOR,
                marker="v", markersize=3.5, linewidth=1.0, linestyle="--", zorder=3)
    ax.scatter([p["warm_s"] for p in presets], [100 * p["rel_rmse"] for p in presets], marker="D", s=22,
               color=PRESET_COLOR, edgecolors="black", linewidths=0.5, zorder=5)
    front = pareto_front([(p["warm_s"], p["rel_rmse"]) for p in points])
    ax.step([t for t, _ in front], [100 * e for _, e in front], where="post", color=FRONT_COLOR,
            linewidth=0.9, linestyle="--", zorder=4)
    set_scale(ax, "x", [p["warm_s"] for p in points])
    set_scale(ax, "y", [100 * p["rel_rmse"] for p in points])
    ax.autoscale_view()
    label_apart(ax, [(p["warm_s"], 100 * p["rel_rmse"], str(p["samples"])) for p in tracer], (3, 3), "left",
                TRACER_COLOR)
    label_apart(ax, [(p["warm_s"], 100 * p["rel_rmse"], p["preset"]) for p in presets], (-4, -9), "right",
                "#1a6e1a")
    ax.set_title(CASE_TITLES.get(case["name"], case["name"]))


def own_materials(data):
    return any(p.get("reference_model") == "pem" for c in data["cases"] for p in c["points"])


def quality_legend(both_models):
    tracer = "tracer, glTF BRDF (samples)" if both_models else "reference tracer (samples)"
    lobes = [Line2D([], [], color=PEM_LOBES_COLOR, marker="v", markersize=3.5, linestyle="--",
                    label="tracer, PEM lobes")] if both_models else []
    return [
        Line2D([], [], linestyle="", label="PEM, fast filter", markersize=4, **FILTER_STYLE["fast"]),
        Line2D([], [], linestyle="", label="PEM, exact filter", markersize=4, **FILTER_STYLE["exact"]),
        Line2D([], [], linestyle="", marker="D", color=PRESET_COLOR, markeredgecolor="black", markersize=4.5,
               label="presets"),
        Line2D([], [], color=TRACER_COLOR, marker="s", markersize=3.5, label=tracer),
        *lobes,
        Line2D([], [], color=FRONT_COLOR, linestyle="--", label="Pareto front (PEM and tracer)"),
    ]


def plot_quality(data, out):
    cases = data["cases"]
    columns = min(3, max(1, len(cases)))
    rows = max(1, math.ceil(len(cases) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(WIDTH_IN, 0.5 + 2.45 * rows), squeeze=False)
    for ax, case in zip(axes.flat, cases):
        plot_case(ax, case)
    for ax in axes.flat[len(cases):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("relative RMSE (%)")
    for ax in axes[-1, :]:
        ax.set_xlabel("warm frame time (s)")
    both = own_materials(data)
    against = "own materials against the glTF tracer, " if both else ""
    fig.suptitle(f"Error against time per case ({against}{data.get('sweep', '?')} sweep, {data['device']['name']})",
                 fontsize=9)
    handles = quality_legend(both)
    # Five entries fit the figure's width on one line; more take two.
    lines = 1 if len(handles) <= 5 else 2
    fig.legend(handles=handles, loc="lower center", ncol=math.ceil(len(handles) / lines), frameon=False)
    fig.tight_layout(rect=(0, 0.025 + 0.025 * lines, 1, 0.97))
    fig.savefig(out)
    plt.close(fig)


WIDTH_COLORS = ["#1f77b4", "#9467bd", "#8c564b", "#17becf", "#bcbd22"]
FILTER_LINES = {"fast": dict(linestyle="-", marker="o"), "exact": dict(linestyle="--", marker="^")}


def lights_axis(ax, lights):
    ax.set_xscale("log", base=2)
    ax.set_xticks(lights)
    ax.set_xticklabels([str(n) for n in lights])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("lights N (stacks built)")


def plot_pem_build(data, out):
    points = data["points"]
    widths = sorted({p["probe_width"] for p in points})
    lights = sorted({p["lights"] for p in points})
    fig, (time_ax, ratio_ax) = plt.subplots(1, 2, figsize=(WIDTH_IN, 3.4))
    for color, width in zip(WIDTH_COLORS, widths):
        for name, st in FILTER_LINES.items():
            sel = sorted((p for p in points if p["probe_width"] == width and p["filter"] == name),
                         key=lambda p: p["lights"])
            if not sel:
                continue
            label = f"{width} × {width // 2}, {name}"
            time_ax.plot([p["lights"] for p in sel], [p["build_s"] for p in sel], color=color, markersize=3.5,
                         linewidth=1.1, label=label, **st)
            ratio_ax.plot([p["lights"] for p in sel], [p["ratio_to_one_light"] for p in sel], color=color,
                          markersize=3.5, linewidth=1.1, label=label, **st)
    lights_axis(time_ax, lights)
    set_scale(time_ax, "y", [p["build_s"] for p in points])
    time_ax.set_ylabel("build time (s)")
    time_ax.set_title("All N stacks: build time")
    lights_axis(ratio_ax, lights)
    ratio_ax.axhline(2.0, color="black", linewidth=0.8, linestyle=":")
    ratio_ax.annotate("goal: ≤ 2 ×", (lights[0], 2.0), textcoords="offset points", xytext=(2, 3), fontsize=6.5)
    ratio_ax.set_ylim(0, max(2.2, max(p["ratio_to_one_light"] for p in points) * 1.1))
    ratio_ax.set_ylabel("time / time of one full-probe stack")
    ratio_ax.set_title("All N stacks against one stack (N = 1)")
    handles, labels = time_ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(widths), frameon=False, title="probe, filter",
               title_fontsize=7.5)
    fig.suptitle(f"PEM stack build on {data['device']}", fontsize=9)
    fig.tight_layout(rect=(0, 0.17, 1, 0.97))
    fig.savefig(out)
    plt.close(fig)


# Each figure of docs/: the JSON it is drawn from, and how.
FIGURES = {
    "quality.png": ("quality-sweep.json", plot_quality),
    "quality-materials.png": ("quality-materials.json", plot_quality),
    "pem-build.png": ("pem-build.json", plot_pem_build),
}
KINDS = {"quality": plot_quality, "pem-build": plot_pem_build}


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def main(argv):
    style()
    if argv and argv[0] in KINDS:
        parser = argparse.ArgumentParser(prog=f"plot_figures.py {argv[0]}")
        parser.add_argument("json", type=pathlib.Path)
        parser.add_argument("png", type=pathlib.Path)
        args = parser.parse_args(argv[1:])
        KINDS[argv[0]](load(args.json), args.png)
        return 0
    docs = pathlib.Path(__file__).resolve().parent.parent / "docs"
    parser = argparse.ArgumentParser(prog="plot_figures.py", description="Draws every figure of docs/ from its JSON.")
    parser.add_argument("all", nargs="?", choices=["all"])
    parser.add_argument("--docs", type=pathlib.Path, default=docs, help="folder of the JSON (default: docs/)")
    parser.add_argument("--out", type=pathlib.Path, help="folder of the PNGs (default: --docs)")
    args = parser.parse_args(argv)
    out = args.out or args.docs
    out.mkdir(parents=True, exist_ok=True)
    for png, (source, plot) in FIGURES.items():
        plot(load(args.docs / source), out / png)
        print(f"wrote {out / png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
