#!/usr/bin/python3
"""Plots deploy_active_query_bench's CSV: share of new users assigned right against the number
of labels, suggested segments against random ones, with the 90% line."""
import csv
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

if len(sys.argv) != 3:
    raise SystemExit('usage: plot_active_query.py CURVES.csv OUT.png')
rows = list(csv.DictReader(open(sys.argv[1])))
n = [int(r['labels']) for r in rows]
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(n, [100 * float(r['random']) for r in rows], 'o-', ms=3, label='random segments')
ax.plot(n, [100 * float(r['suggested']) for r in rows], 's-', ms=3, label='suggested segments')
ax.axhline(90, color='grey', ls='--', lw=1, label='90%')
ax.set_xlabel('labels from the new user')
ax.set_ylabel('assigned to the right cluster (%)')
ax.set_ylim(0, 102)
ax.legend(loc='lower right')
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print('wrote', sys.argv[2])
