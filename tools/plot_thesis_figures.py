#!/usr/bin/env python3
"""Figures of the thesis experiments (docs/experiments.md) from what `synergos-bench thesis` writes.

usage: /usr/bin/python3 tools/plot_thesis_figures.py RESULTS_DIR [OUT_DIR]   (OUT_DIR: RESULTS_DIR)

Reads RESULTS_DIR/<experiment>.fig.json (the harness writes one beside each .log that has a figure)
and writes PNGs into OUT_DIR:
  fig4_8_planar_arm.png      Fig 4.8: the planar 2-link arm, its demonstrations and solution paths
  fig4_13_vector_fields.png  Fig 4.13: the four unit-square fields (stream lines, |f| as background)
                             and the paths of least U of the modified and the original VF-RRT
  fig4_15_four_regions.png   Fig 4.15: the four regions, the trees and paths of FOS-BKPIECE,
                             VF-RRT and RRT* (first run)
  table5_3_hand_arm.png      Table 5.3: ours beside the thesis's, per configuration
  fig4_5_likeness_time.png   Fig 4.5: normalised time t̂ against the likeness L and k, with the fitted
                             plane, ours and from the thesis's Tables 4.2 and 4.3
  fig5_9_bookshelf_snapshots.png  Fig 5.9: snapshots of the bookshelf grasp paths of (a) RRTConnect
                             and (b) the hand-arm planner with the proper grasp synergies (one run)
A figure whose data is missing is skipped. Needs numpy and matplotlib (Debian python3-matplotlib);
exits with status 3 and a message when they are missing.
"""
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the harness reports this and carries on
    print("figures not drawn: %s (install python3-matplotlib, python3-numpy)" % e)
    sys.exit(3)


def load(results, name):
    path = os.path.join(results, name + ".fig.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)
    written.append(path)


# ---- Fig 4.8 ---------------------------------------------------------------------------------


def arm_points(q, l1, l2):
    e = (l1 * math.cos(q[0]), l1 * math.sin(q[0]))
    t = (e[0] + l2 * math.cos(q[0] + q[1]), e[1] + l2 * math.sin(q[0] + q[1]))
    return [(0.0, 0.0), e, t]


def densify(path, step=0.05):
    out = []
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(math.ceil(max(abs(b[0] - a[0]), abs(b[1] - a[1])) / step)))
        for k in range(n):
            s = k / n
            out.append((a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])))
    out.append(tuple(path[-1]))
    return out


def segment_distance(p, a, b):
    d = (b[0] - a[0], b[1] - a[1])
    t = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - a[0] - t * d[0], p[1] - a[1] - t * d[1])


def draw_workspace(ax, data, path, colour, title, snapshots=7):
    l1, l2 = data["l1"], data["l2"]
    for cx, cy, r in data["discs"]:
        ax.add_patch(plt.Circle((cx, cy), r, color="0.35"))
    for q, c in ((data["start"], "tab:green"), (data["goal"], "tab:red")):
        pts = arm_points(q, l1, l2)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o", color=c, lw=2.5, ms=4, zorder=3)
    if path:
        dense = densify(path)
        idx = np.linspace(0, len(dense) - 1, snapshots).astype(int)
        for i in idx[1:-1]:
            pts = arm_points(dense[i], l1, l2)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colour, lw=1.0, alpha=0.5)
        tips = [arm_points(q, l1, l2)[2] for q in dense]
        ax.plot([p[0] for p in tips], [p[1] for p in tips], "-", color=colour, lw=1.5)
    ax.set_aspect("equal")
    lim = l1 + l2 + 0.1
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.2)


def fig4_8(results, out, written):
    data = load(results, "table4_5")
    if data is None:
        return
    fig, axes = plt.subplots(1, 3, figsize=(13.5, 4.6), dpi=100)
    ax = axes[0]
    colours = ["tab:blue", "tab:orange", "tab:purple"]
    for d, c in zip(data["demonstrations"], colours):
        draw_workspace(ax, data, d, c, "demonstrations (workspace; green start, red goal)", snapshots=5)
    hd = data["paths"].get("HD-RRT*", [])
    draw_workspace(axes[1], data, hd, "tab:red",
                   "HD-RRT* solution (cost %.3g)" % (data["costs"].get("HD-RRT*") or float("nan")))
    # C-space: the C-obstacles, the demonstrations and both planners' paths.
    ax = axes[2]
    n = 181
    grid = np.linspace(-math.pi, math.pi, n)
    blocked = np.zeros((n, n))
    l1, l2 = data["l1"], data["l2"]
    for i, q1 in enumerate(grid):
        for j, q0 in enumerate(grid):
            pts = arm_points((q0, q1), l1, l2)
            for cx, cy, r in data["discs"]:
                if min(segment_distance((cx, cy), pts[0], pts[1]), segment_distance((cx, cy), pts[1], pts[2])) <= r:
                    blocked[i, j] = 1
                    break
    ax.imshow(blocked, origin="lower", extent=[-math.pi, math.pi, -math.pi, math.pi], cmap="Greys", vmin=0,
              vmax=2.5, aspect="equal")
    for d, c in zip(data["demonstrations"], colours):
        ax.plot([q[0] for q in d], [q[1] for q in d], "--", color=c, lw=1.0)
    for label, c in (("HD-RRT*", "tab:red"), ("RRT* (length)", "black")):
        p = data["paths"].get(label, [])
        if p:
            ax.plot([q[0] for q in p], [q[1] for q in p], "-", color=c, lw=1.6, label=label)
    ax.plot(*data["start"], "o", color="tab:green")
    ax.plot(*data["goal"], "o", color="tab:red")
    ax.set_xlabel("q1 [rad]")
    ax.set_ylabel("q2 [rad]")
    ax.set_title("C-space: C-obstacles (grey), demonstrations (dashed), paths", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    fig.suptitle("Fig 4.8 (ours): 2-link planar arm, three demonstrations, HD-RRT* solution", fontsize=10)
    fig.tight_layout()
    save(fig, out, "fig4_8_planar_arm.png", written)


# ---- Fig 4.13 --------------------------------------------------------------------------------


def draw_field(ax, grid):
    n = len(grid["x"])
    x = (np.arange(n) + 0.5) / n  # the harness's cell centres, exactly equally spaced
    u = np.asarray(grid["u"])
    v = np.asarray(grid["v"])
    speed = np.hypot(u, v)
    ax.imshow(speed, origin="lower", extent=[0, 1, 0, 1], cmap="winter", alpha=0.55, aspect="equal")
    ax.streamplot(x, x, u, v, color="tab:red", density=1.0, linewidth=0.7, arrowsize=0.7)


def fig4_13(results, out, written):
    cases = [(c, load(results, "table4_8_" + c)) for c in "abcd"]
    cases = [(c, d) for c, d in cases if d is not None]
    if not cases:
        return
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 4.6), dpi=100, squeeze=False)
    for ax, (c, data) in zip(axes[0], cases):
        draw_field(ax, data["grid"])
        styles = [("black", "-"), ("tab:orange", "--")]
        for p, (colour, ls) in zip(data["paths"][:2], styles):
            if p["path"]:
                ax.plot([q[0] for q in p["path"]], [q[1] for q in p["path"]], ls, color=colour, lw=1.8,
                        label="%s, U %.2f" % (p["label"], p["U"]))
        ax.plot(*data["start"], "o", color="white", mec="black")
        ax.plot(*data["goal"], "s", color="white", mec="black")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_title("%s) %s" % (c, data["field"].split("_", 1)[1]), fontsize=9)
        ax.legend(fontsize=6.5, loc="lower right")
    fig.suptitle("Fig 4.13 (ours): the four unit-square fields (stream lines red, |f| blue to green) and "
                 "the paths of least U", fontsize=10)
    fig.tight_layout()
    save(fig, out, "fig4_13_vector_fields.png", written)


# ---- Fig 4.15 --------------------------------------------------------------------------------


def fig4_15(results, out, written):
    data = load(results, "table4_9")
    if data is None:
        return
    shown = [p for p in data["planners"] if "KPIECE" not in p["label"] or "BKPIECE" in p["label"]]
    fig, axes = plt.subplots(1, 1 + len(shown), figsize=(4.2 * (1 + len(shown)), 4.6), dpi=100)

    def regions(ax):
        ax.axvline(1 / 3, color="0.4", lw=0.8)
        ax.axvline(2 / 3, color="0.4", lw=0.8)
        ax.plot([1 / 3, 2 / 3], [0.5, 0.5], color="0.4", lw=0.8)
        ax.plot(*data["start"], "o", color="tab:green", ms=7, zorder=4)
        ax.plot(*data["goal"], "s", color="tab:red", ms=7, zorder=4)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")

    ax = axes[0]
    g = data["grid"]
    x = np.asarray(g["x"])
    u, v = np.asarray(g["u"]), np.asarray(g["v"])
    X, Y = np.meshgrid(x, x)
    ax.quiver(X, Y, u, v, color="tab:blue", scale=25, width=0.004)
    regions(ax)
    ax.set_title("a) the four regions and the synergy-tree field", fontsize=9)
    for ax, p, letter in zip(axes[1:], shown, "bcd"):
        for x0, y0, x1, y1 in p["edges"]:
            ax.plot([x0, x1], [y0, y1], "-", color="tab:purple", lw=0.4, alpha=0.6)
        if p["path"]:
            ax.plot([q[0] for q in p["path"]], [q[1] for q in p["path"]], "-", color="tab:red", lw=2.0)
        regions(ax)
        ax.set_title("%s) %s: %d tree edges" % (letter, p["label"].split(") ", 1)[-1], len(p["edges"])),
                     fontsize=9)
    fig.suptitle("Fig 4.15 (ours): four-region example, trees (purple) and solution paths (red) of the first run",
                 fontsize=10)
    fig.tight_layout()
    save(fig, out, "fig4_15_four_regions.png", written)


# ---- Table 5.3 -------------------------------------------------------------------------------


def table5_3(results, out, written):
    data = load(results, "table5_3")
    if data is None:
        return
    planners = data["planners"]
    labels = [p["label"].split(" ")[0] for p in planners]
    panels = [("time", "planning time [s] (ours: median; thesis: mean)", True),
              ("collision_checks", "collision checks (mean)", True),
              ("valid_motion_rate", "valid motion rate", False),
              ("human_likeness", "human-likeness H", False)]
    fig, axes = plt.subplots(1, len(panels), figsize=(15, 4.0), dpi=100)
    xs = np.arange(len(planners))
    for ax, (key, title, log) in zip(axes, panels):
        ours = [p["ours"].get(key) for p in planners]
        thesis = [p["thesis"].get(key) for p in planners]
        ours = [np.nan if o is None else o for o in ours]
        thesis = [np.nan if t is None else t for t in thesis]
        ax.bar(xs - 0.2, ours, 0.4, label="ours", color="tab:blue")
        ax.bar(xs + 0.2, thesis, 0.4, label="thesis", color="0.6")
        ax.set_xticks(xs)
        ax.set_xticklabels(labels)
        if log:
            ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=8)
    fig.suptitle("Table 5.3: (a) RRTConnect, (b) proper, (c) mismatched grasp synergies, (a') hand-arm planner "
                 "without boxes", fontsize=10)
    fig.tight_layout()
    save(fig, out, "table5_3_hand_arm.png", written)


# ---- Fig 4.5 ---------------------------------------------------------------------------------

SHORT = {"assembly": "Ass.", "pouring": "Pour.", "box": "Box", "free_movement": "Free"}


def draw_plane(ax, side, title):
    points = [p for p in side["points"] if p.get("t_hat") is not None and p.get("likeness") is not None]
    colours = {"assembly": "tab:blue", "pouring": "tab:orange", "box": "tab:green"}
    markers = {"assembly": "o", "pouring": "s", "box": "^", "free_movement": "D"}
    for p in points:
        ax.scatter([p["likeness"]], [p["k"]], [p["t_hat"]], color=colours.get(p["task"], "k"),
                   marker=markers.get(p["synergies"], "o"), s=36, depthshade=False)
        ax.text(p["likeness"], p["k"], p["t_hat"] + 0.04, "%s/%s" % (SHORT.get(p["task"], p["task"]),
                SHORT.get(p["synergies"], p["synergies"])), fontsize=6)
    plane = side["plane"]
    ks = [p["k"] for p in points] or [0, 10]
    zs = [0.0, 1.0] + [p["t_hat"] for p in points]
    if plane.get("determined"):
        L, K = np.meshgrid(np.linspace(0, 1, 11), np.linspace(min(ks), max(ks), 11))
        Z = plane["k0"] + plane["k_likeness"] * L + plane["k_dimension"] * K
        ax.plot_surface(L, K, Z, alpha=0.25, color="tab:purple")
        zs += [float(Z.min()), float(Z.max())]
        title += "\nplane: %.3g %+.3g L %+.3g k" % (plane["k0"], plane["k_likeness"], plane["k_dimension"])
    else:
        title += "\nplane not determined (%d points)" % plane.get("points", 0)
    ax.set_xlabel("L")
    ax.set_ylabel("k")
    ax.set_zlabel("t̂")
    ax.set_xlim(0, 1)
    ax.set_zlim(min(zs) - 0.05, max(zs) + 0.05)
    ax.set_title(title, fontsize=9)


def fig4_5(results, out, written):
    data = load(results, "fig4_5")
    if data is None:
        return
    fig = plt.figure(figsize=(11, 4.8), dpi=100)
    draw_plane(fig.add_subplot(1, 2, 1, projection="3d"), data["ours"], "ours (Table 4.2 runs, shipped models)")
    draw_plane(fig.add_subplot(1, 2, 2, projection="3d"), data["thesis"], "thesis (Tables 4.2, 4.3)")
    fig.suptitle("Fig 4.5: normalised time t̂ against the likeness L and k (task/synergies; 0 % cells left out)",
                 fontsize=10)
    fig.tight_layout()
    save(fig, out, "fig4_5_likeness_time.png", written)


# ---- Fig 5.9 ---------------------------------------------------------------------------------


def box_edges(shape):
    """The 12 edges of a scene box (world frame) as pairs of 3-D points."""
    r = np.array(shape["rotation"])
    c = np.array(shape["position"])
    h = np.array(shape["size"]) / 2.0
    corners = {}
    for i in (-1, 1):
        for j in (-1, 1):
            for k in (-1, 1):
                corners[(i, j, k)] = c + r.dot(h * np.array([i, j, k]))
    edges = []
    for a in corners:
        for axis in range(3):
            if a[axis] < 0:
                b = list(a)
                b[axis] = 1
                edges.append((corners[a], corners[tuple(b)]))
    return edges


def draw_cylinder(ax, shape, colour):
    r = np.array(shape["rotation"])
    c = np.array(shape["position"])
    t = np.linspace(0, 2 * math.pi, 24)
    z = np.array([-shape["length"] / 2.0, shape["length"] / 2.0])
    tt, zz = np.meshgrid(t, z)
    local = np.stack([shape["radius"] * np.cos(tt), shape["radius"] * np.sin(tt), zz])
    world = np.einsum("ij,jkl->ikl", r, local) + c[:, None, None]
    ax.plot_surface(world[0], world[1], world[2], color=colour, alpha=0.8, linewidth=0)


def link_colour(name):
    if name.startswith("right_") and any(f in name for f in ("index", "middle", "ring", "thumb", "palm")):
        return "tab:red"
    if name.startswith("right_"):
        return "tab:blue"
    if name.startswith("left_"):
        return "0.55"
    return "0.25"


def fig5_9(results, out, written):
    data = load(results, "table5_3")
    if data is None or "fig5_9" not in data:
        return
    fig_data = data["fig5_9"]
    links = fig_data["links"]
    rows = fig_data["planners"]
    cols = max(len(p["snapshots"]) for p in rows)
    fig = plt.figure(figsize=(2.9 * cols, 3.4 * len(rows)), dpi=100)
    for r, p in enumerate(rows):
        for c, points in enumerate(p["snapshots"]):
            ax = fig.add_subplot(len(rows), cols, r * cols + c + 1, projection="3d")
            for shape in fig_data["scene"]:
                if shape["type"] == "box":
                    for a, b in box_edges(shape):
                        ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color="tan", lw=0.6)
                elif shape["type"] == "cylinder":
                    draw_cylinder(ax, shape, "tab:green")
            pts = np.array(points)
            names = [link["name"] for link in links]
            # the torso's frame is at the floor: draw the body as a column up to the shoulders' midpoint
            mounts = [i for i, link in enumerate(links)
                      if link["parent"] >= 0 and names[int(link["parent"])] == "torso_link"]
            neck = pts[mounts].mean(axis=0) if mounts else None
            if neck is not None:
                torso = pts[names.index("torso_link")]
                ax.plot([torso[0], neck[0]], [torso[1], neck[1]], [torso[2], neck[2]], color="0.25", lw=3.0)
            for i, link in enumerate(links):
                parent = int(link["parent"])
                if parent < 0:
                    continue
                a, b = (neck if i in mounts else pts[parent]), pts[i]
                ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=link_colour(link["name"]),
                        lw=1.0 if "_link" in link["name"] and any(
                            f in link["name"] for f in ("index", "middle", "ring", "thumb")) else 2.0)
            # the view: the robot (facing +x) and the shelf from the robot's right side, metres to scale
            ax.set_xlim(-0.35, 1.15)
            ax.set_ylim(-0.75, 0.75)
            ax.set_zlim(0.0, 1.9)
            ax.set_box_aspect((1.5, 1.5, 1.9))
            ax.view_init(elev=12, azim=-70)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_zticks([])
            ax.set_title("t = %d/%d" % (c, cols - 1), fontsize=8)
        h = p.get("human_likeness")
        hs = "H = %.2f" % h if h is not None else "H = n/a"
        fig.text(0.005, 1.0 - (r + 0.5) / len(rows), "%s\n%s, length %.1f rad" % (p["label"], hs, p["length"]),
                 rotation=90, va="center", ha="left", fontsize=8)
    fig.suptitle("Fig 5.9: chronologically ordered snapshots of the bookshelf grasp paths (run %d; snapshots "
                 "evenly spaced by joint motion; right arm blue, right hand red)" % int(fig_data["run"]),
                 fontsize=10)
    fig.subplots_adjust(left=0.03, right=0.995, top=0.9, bottom=0.01, wspace=0.0, hspace=0.08)
    save(fig, out, "fig5_9_bookshelf_snapshots.png", written)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    results = argv[1]
    out = argv[2] if len(argv) > 2 else results
    os.makedirs(out, exist_ok=True)
    written = []
    for draw in (fig4_8, fig4_13, fig4_15, table5_3, fig4_5, fig5_9):
        draw(results, out, written)
    for w in written:
        print("figure: %s" % w)
    if not written:
        print("no figure data (*.fig.json) in %s" % results)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
