#!/usr/bin/env python3
"""Figures of docs/models.md from the JSON report of synergos-learn.

usage: python3 tools/plot_models.py REPORT.json [OUT_DIR]   (OUT_DIR defaults to docs/figures)

Writes, for every group of models that share a planning group, the accumulated variance against the
number of synergies (like thesis Fig 4.2) and, for each likeness set, the 2-D embedding of the task
proximities D = 1 - L (like Fig 4.4). Also prints the Markdown tables used in docs/models.md
(variance tables like Table 4.1, likeness matrices like Table 4.3). Needs numpy and matplotlib.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIGURE_GROUPS = [
    ("variance_arms_generated", "Bimanual arm models (generated, group arms)",
     lambda m: m["group"] == "arms" and m["origin"] == "generated"),
    ("variance_arms_recorded", "Bimanual arm models (LEGO recordings, group arms)",
     lambda m: m["group"] == "arms" and m["origin"] == "recorded"),
    ("variance_single_arm", "Single-arm models (Vicon recordings)",
     lambda m: m["group"] in ("left_arm", "right_arm")),
    ("variance_hand", "Hand models (generated grasps, group right_hand)",
     lambda m: m["group"] == "right_hand"),
    ("variance_upper_body", "Approach (generated, group upper_body)",
     lambda m: m["group"] == "upper_body"),
]


def accumulated(variances):
    v = np.asarray(variances, dtype=float)
    total = v.sum()
    return np.cumsum(v) / total * 100.0 if total > 0 else np.zeros_like(v)


def plot_variance(models, title, path):
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    styles = ["-o", "-s", "-^", "-v", "-D", "-x", "-+", "-*", "-p", "-h"]
    for i, m in enumerate(models):
        acc = accumulated(m["variances"])
        ax.plot(np.arange(1, len(acc) + 1), acc, styles[i % len(styles)], ms=3.5, lw=1.2,
                label="%s (k = %d)" % (m["name"], m["k"]))
    ax.axhline(95.0, color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("number of synergies")
    ax.set_ylabel("accumulated sample variance [%]")
    ax.set_title(title, fontsize=10)
    ax.set_ylim(0, 101)
    n = max(len(m["variances"]) for m in models)
    ax.set_xticks(range(1, n + 1))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def plot_embedding(entry, path):
    pts = np.asarray(entry["embedding"], dtype=float)
    fig, ax = plt.subplots(figsize=(5.2, 4.4), dpi=110)
    ax.scatter(pts[:, 0], pts[:, 1], s=30, color="tab:blue")
    for name, (x, y) in zip(entry["models"], pts):
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("Embedding of D = 1 - L, group %s (residual %.3f)" % (entry["group"], entry["embedding_residual"]),
                 fontsize=9)
    ax.grid(alpha=0.3)
    span = np.ptp(pts, axis=0).max() if len(pts) > 1 else 1.0
    ax.margins(0.25 if span > 0 else 1.0)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def variance_table(models):
    lines = ["| j | " + " | ".join("%s var. | acc." % m["name"] for m in models) + " |",
             "| --- |" + " --- | --- |" * len(models)]
    n = max(len(m["variances"]) for m in models)
    accs = [accumulated(m["variances"]) for m in models]
    for j in range(n):
        row = ["%d" % (j + 1)]
        for m, acc in zip(models, accs):
            if j < len(m["variances"]):
                total = sum(m["variances"])
                var = 100.0 * m["variances"][j] / total if total > 0 else 0.0
                a = "%.1f%%" % acc[j]
                if j + 1 == m["k"]:
                    a = "**" + a + "**"
                row += ["%.1f%%" % var, a]
            else:
                row += ["", ""]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("| total | " + " | ".join("%.4g rad² | " % m["total_variance"] for m in models) + "")
    return "\n".join(lines)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    report = json.load(open(sys.argv[1]))
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "docs", "figures")
    os.makedirs(out, exist_ok=True)
    models = report["models"]
    for stem, title, pick in FIGURE_GROUPS:
        chosen = [m for m in models if pick(m)]
        if not chosen:
            continue
        plot_variance(chosen, title, os.path.join(out, stem + ".png"))
        print("## %s\n\n%s\n" % (title, variance_table(chosen)))
    for entry in report.get("likeness", []):
        names = entry["models"]
        print("## likeness, group %s\n" % entry["group"])
        print("| L | " + " | ".join(names) + " |")
        print("| --- |" + " --- |" * len(names))
        for name, row, lrow in zip(names, entry["likeness"], entry["log_likeness"]):
            cells = []
            for v, lv in zip(row, lrow):
                cells.append("%.4f" % v if v >= 1e-4 else "e^%.0f" % lv)
            print("| %s | %s |" % (name, " | ".join(cells)))
        if "embedding" in entry:
            plot_embedding(entry, os.path.join(out, "likeness_embedding_%s.png" % entry["group"]))
            print("\nembedding residual %.4f (classical MDS start %.4f)\n" %
                  (entry["embedding_residual"], entry["embedding_initial_residual"]))
    print("## per model\n")
    print("| model | origin | group | recordings | frames used / mapped | failed | E mean | E max | A mean | A max |"
          " wrist pos. err. mean / max | k (95 %) | λ | tree leaves | bytes |")
    print("|" + " --- |" * 15)
    for m in models:
        e = lambda v: "%.2g" % v if v is not None else "–"  # noqa: E731
        print("| %s | %s | %s | %d | %d / %d | %d | %s | %s | %.4f | %.4f | %.2g / %.2g m | %d | %.3f | %s | %d |" % (
            m["name"], m["origin"], m["group"], m["recordings"], m["frames_used"], m["frames_total"], m["failed"],
            e(m["E_mean"]), e(m["E_max"]), m["A_mean"], m["A_max"], m["position_error_mean_m"],
            m["position_error_max_m"], m["k"], m["lambda"],
            str(m["tree_leaves"]) if m["tree_leaves"] else (("%d sectors" % m["sector_leaves"]) if m["sector_leaves"] else "–"),
            m["bytes"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
