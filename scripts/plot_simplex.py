#!/usr/bin/python3
"""Simplex plots of users coloured by cluster, one PNG per env/dist/seed with a
method x K grid (like the seed's figures), from the per-run JSON of `prec eval clustering`.

usage: scripts/plot_simplex.py [results/clustering]
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["Random", "K-Means", "MLP", "K-Means (Axis)", "W-K-Means (Axis)", "PREC", "PREC+"]
# Vertices: feat1 top, feat2 bottom right, feat3 bottom left (the seed's layout).
VERT = [(0.5, math.sqrt(3) / 2), (1.0, 0.0), (0.0, 0.0)]


def to_xy(w):
    return (sum(w[i] * VERT[i][0] for i in range(3)), sum(w[i] * VERT[i][1] for i in range(3)))


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "results/clustering"
    groups = {}
    for dirpath, _, files in os.walk(os.path.join(root, "runs")):
        for name in files:
            if name.endswith(".json"):
                with open(os.path.join(dirpath, name)) as f:
                    run = json.load(f)
                groups.setdefault((run["env"], run["dist"], run["seed"]), []).append(run)
    for (env, dist, seed), runs in sorted(groups.items()):
        methods = [m for m in ORDER if any(r["method"] == m for r in runs)]
        ks = sorted({r["k"] for r in runs})
        fig, axes = plt.subplots(len(methods), len(ks), figsize=(2.6 * len(ks), 2.4 * len(methods)),
                                 squeeze=False)
        for r in runs:
            ax = axes[methods.index(r["method"])][ks.index(r["k"])]
            xy = [to_xy(u["w"]) for u in r["users"]]
            ax.plot([0, 1, 0.5, 0], [0, 0, math.sqrt(3) / 2, 0], color="0.6", lw=0.8)
            ax.scatter([p[0] for p in xy], [p[1] for p in xy], s=14,
                       c=[u["cluster"] for u in r["users"]], cmap="tab10", vmin=0, vmax=9)
            ax.set_title("%s K=%d SH %.2f (%d used)" % (r["method"], r["k"], r["sh"], r["non_empty"]),
                         fontsize=7)
            ax.set_aspect("equal")
            ax.axis("off")
        for row in axes:
            for ax in row:
                if not ax.has_data():
                    ax.axis("off")
        fig.tight_layout()
        out = os.path.join(root, "simplex_%s_%s_seed%d.png" % (env, dist, seed))
        fig.savefig(out, dpi=80)
        plt.close(fig)
        print(out)


if __name__ == "__main__":
    main()
