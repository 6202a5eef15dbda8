#!/usr/bin/python3
"""Figure 2 and the label-budget curves from the report.json of `prec suite report`.

usage: scripts/plot_welfare.py REPORT.json [OUT_PREFIX]

Writes, beside REPORT.json unless OUT_PREFIX is given (REPORT.json -> REPORT_...):
  <prefix>_figure2.png        rows = welfare metrics, columns = env x noise (x label budget when
                              an env has several), one bar per method: the mean over seeds, the
                              seed-to-seed standard deviation as the error bar, a star on the
                              best and its Wilcoxon ties, "n/a" where no seed finished
  <prefix>_budget_<env>.png   for an env with more than one labels_per_user: welfare against
                              labels per user (log x), one line per method, rows = metrics,
                              columns = noise levels
One figure of each per (dist, IQL steps); their names gain _<dist>_<steps> when a report holds
several.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {"utilitarian": "utilitarian", "egalitarian": "egalitarian", "nash": "Nash"}


def by_key(cells, *keys):
    out = {}
    for c in cells:
        out.setdefault(tuple(c[k] for k in keys), []).append(c)
    return out


def colours(methods):
    cmap = plt.get_cmap("tab10")
    return {m: cmap(i % 10) for i, m in enumerate(methods)}


def figure2(cells, methods, metrics, out):
    budgets = {}
    for c in cells:
        budgets.setdefault(c["env"], set()).add(c["labels_per_user"])
    envs = list(dict.fromkeys(c["env"] for c in cells))
    columns = sorted({(c["env"], c["labels_per_user"], c["noise"]) for c in cells},
                     key=lambda k: (envs.index(k[0]), k[1], k[2]))
    index = {(c["env"], c["labels_per_user"], c["noise"], c["metric"], c["method"]): c
             for c in cells}
    colour = colours(methods)
    fig, axes = plt.subplots(len(metrics), len(columns),
                             figsize=(max(4.5, 0.35 * len(methods) * len(columns) + 1.5),
                                      2.6 * len(metrics)),
                             squeeze=False)
    for row, metric in enumerate(metrics):
        for col, (env, labels, noise) in enumerate(columns):
            ax = axes[row][col]
            for i, m in enumerate(methods):
                c = index.get((env, labels, noise, metric, m))
                if c is None:
                    continue
                if c["mean"] is None:
                    ax.text(i, 0.01, "n/a", rotation=90, ha="center", va="bottom", fontsize=6,
                            color="0.4")
                    continue
                err = c["std"] if c["std"] is not None else 0.0  # one seed: no spread
                ax.bar(i, c["mean"], yerr=err if c["std"] is not None else None,
                       color=colour[m], capsize=2, error_kw={"lw": 0.8})
                if c["bold"]:
                    ax.plot(i, c["mean"] + err + 0.03, "*", color="k", ms=4)
            ax.set_xticks(range(len(methods)))
            ax.set_xticklabels(methods if row == len(metrics) - 1 else [], rotation=90,
                               fontsize=6)
            ax.set_ylim(0, 1.05)
            ax.tick_params(axis="y", labelsize=7)
            ax.grid(axis="y", alpha=0.3)
            if row == 0:
                title = "%s, noise %d" % (env, noise)
                if len(budgets[env]) > 1:
                    title += ", %d labels" % labels
                ax.set_title(title, fontsize=8)
            if col == 0:
                ax.set_ylabel(TITLES.get(metric, metric), fontsize=8)
    fig.text(0.01, 0.003, "mean over seeds, error bar: std over seeds\n"
             "*: best and Wilcoxon ties; n/a: no finished seed", fontsize=6, color="0.3")
    fig.tight_layout(rect=(0, 0.035, 1, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print("wrote", out)


def budget_curves(cells, methods, metrics, env, out):
    noises = sorted({c["noise"] for c in cells})
    budgets = sorted({c["labels_per_user"] for c in cells})
    colour = colours(methods)
    fig, axes = plt.subplots(len(metrics), len(noises), figsize=(3.2 * len(noises) + 1.5,
                                                                 2.4 * len(metrics)),
                             squeeze=False)
    for row, metric in enumerate(metrics):
        for col, noise in enumerate(noises):
            ax = axes[row][col]
            for m in methods:
                pts = sorted((c["labels_per_user"], c["mean"], c["std"]) for c in cells
                             if c["method"] == m and c["metric"] == metric and c["noise"] == noise
                             and c["mean"] is not None)
                if not pts:
                    continue
                ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                            yerr=[p[2] if p[2] is not None else 0.0 for p in pts], fmt="o-",
                            ms=3, lw=1, capsize=2, color=colour[m], label=m)
            ax.set_xscale("log")
            ax.set_xticks(budgets)
            ax.set_xticklabels([str(b) for b in budgets])
            ax.minorticks_off()
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
            if row == 0:
                ax.set_title("%s, noise %d" % (env, noise), fontsize=8)
            if row == len(metrics) - 1:
                ax.set_xlabel("labels per user", fontsize=8)
            if col == 0:
                ax.set_ylabel(TITLES.get(metric, metric), fontsize=8)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="center right", fontsize=7)
    fig.tight_layout(rect=(0, 0, 0.85, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print("wrote", out)


def main():
    if len(sys.argv) not in (2, 3):
        raise SystemExit("usage: plot_welfare.py REPORT.json [OUT_PREFIX]")
    with open(sys.argv[1]) as f:
        report = json.load(f)
    prefix = sys.argv[2] if len(sys.argv) == 3 else os.path.splitext(sys.argv[1])[0]
    methods, metrics = report["methods"], report["metrics"]
    runs = by_key(report["cells"], "dist", "iql_steps")
    if not runs:
        raise SystemExit("%s: no cells" % sys.argv[1])
    for (dist, steps), cells in runs.items():
        tag = "" if len(runs) == 1 else "_%s_%d" % (dist, steps)
        figure2(cells, methods, metrics, "%s_figure2%s.png" % (prefix, tag))
        for (env,), env_cells in by_key(cells, "env").items():
            if len({c["labels_per_user"] for c in env_cells}) > 1:
                budget_curves(env_cells, methods, metrics, env,
                              "%s_budget_%s%s.png" % (prefix, env, tag))


if __name__ == "__main__":
    main()
