#!/usr/bin/python3
"""Plots descriptor spread: the three histograms (top) and the three pairwise scatters
(bottom) of phi_e over a pool's segments.

Input: the CSV of `prec users describe --pool FILE --csv phi.csv` (header "env,name1,name2,
name3", then "segment,phi1,phi2,phi3" rows), or an HDF5 file with an N x 3 dataset
(--key, default "descriptors") and optional attribute "names".

  scripts/plot_descriptors.py phi.csv --out docs/img/descriptors_hopper.png
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or len(rows[0]) != 4:
        sys.exit("%s: header must be 'env,name1,name2,name3'" % path)
    env, names = rows[0][0], rows[0][1:]
    phi = np.array([[float(x) for x in r[1:4]] for r in rows[1:] if r], dtype=float)
    return env, names, phi


def read_h5(path, key):
    import h5py
    with h5py.File(path, "r") as f:
        if key not in f:
            sys.exit("%s: no dataset '%s'" % (path, key))
        phi = np.asarray(f[key], dtype=float)
        names = [str(n) for n in f[key].attrs.get("names", ["phi1", "phi2", "phi3"])]
        env = str(f.attrs.get("env", ""))
    return env, names, phi


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("--out", required=True, help="PNG path")
    ap.add_argument("--key", default="descriptors", help="dataset name in an HDF5 input")
    a = ap.parse_args()
    if a.input.endswith((".h5", ".hdf5")):
        env, names, phi = read_h5(a.input, a.key)
    else:
        env, names, phi = read_csv(a.input)
    if phi.ndim != 2 or phi.shape[1] != 3 or phi.shape[0] < 2:
        sys.exit("%s: need at least 2 rows of 3 descriptors, got shape %s" % (a.input, phi.shape))
    fig, ax = plt.subplots(2, 3, figsize=(12, 7.5))
    for c in range(3):
        x = phi[:, c]
        p05, p95 = np.percentile(x, [5, 95])
        ax[0, c].hist(x, bins=30, range=(0, 1), color="tab:blue", alpha=0.8)
        ax[0, c].set_title("%s\nstd %.3f, p95-p05 %.3f" % (names[c], x.std(ddof=1), p95 - p05))
        ax[0, c].set_xlim(0, 1)
    corr = np.corrcoef(phi.T)
    for k, (i, j) in enumerate([(0, 1), (0, 2), (1, 2)]):
        ax[1, k].scatter(phi[:, i], phi[:, j], s=3, alpha=0.4)
        ax[1, k].set_xlabel(names[i])
        ax[1, k].set_ylabel(names[j])
        ax[1, k].set_xlim(0, 1)
        ax[1, k].set_ylim(0, 1)
        ax[1, k].set_title("corr %.3f" % corr[i, j])
    fig.suptitle("descriptors phi_e over %d segments (%s)" % (phi.shape[0], env))
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print("wrote %s" % a.out)


if __name__ == "__main__":
    main()
