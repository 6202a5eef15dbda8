#!/usr/bin/python3
"""Writes a tiny Hopper trajectory pool in the docs/data-formats.md layout.

It is a test fixture, not a behaviour pool: the states are seeded noise, not MuJoCo rollouts.
The collector's segment registry reads only the root attrs and segments/start, but every key of
the layout is written so other readers can open it too.

usage: scripts/make_tiny_pool.py OUT.h5 [--episodes 6] [--length 50] [--seed 0]
"""
import argparse
import json

import h5py
import numpy as np

OBS_DIM, ACT_DIM, NQ, NV = 11, 3, 6, 6  # Hopper (docs/robots.md)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--episodes", type=int, default=6)
    p.add_argument("--length", type=int, default=50)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args()
    rng = np.random.default_rng(a.seed)
    n = a.episodes * a.length
    obs = rng.normal(size=(n, OBS_DIM)).astype(np.float32)
    f32 = np.float32
    with h5py.File(a.out, "w") as f:
        kw = dict(compression="gzip", compression_opts=4)
        f.create_dataset("observations", data=obs, **kw)
        f.create_dataset("actions", data=rng.uniform(-1, 1, (n, ACT_DIM)).astype(f32), **kw)
        f.create_dataset("rewards", data=rng.normal(size=n).astype(f32), **kw)
        f.create_dataset("terminals", data=np.zeros(n, np.uint8))
        timeouts = np.zeros(n, np.uint8)
        timeouts[a.length - 1 :: a.length] = 1
        f.create_dataset("timeouts", data=timeouts)
        nxt = np.roll(obs, -1, axis=0)
        f.create_dataset("next_observations", data=nxt, **kw)
        f.create_dataset("infos/qpos", data=rng.normal(size=(n, NQ)), **kw)
        f.create_dataset("infos/qvel", data=rng.normal(size=(n, NV)), **kw)
        starts = np.arange(a.episodes, dtype=np.int64) * a.length
        f.create_dataset("episodes/start", data=starts)
        f.create_dataset("episodes/length", data=np.full(a.episodes, a.length, np.int64))
        f.create_dataset("episodes/tier", data=(np.arange(a.episodes) % 3).astype(np.uint8))
        f.create_dataset("episodes/return", data=rng.normal(size=a.episodes))
        f.create_dataset("segments/start", data=starts)  # one segment per episode
        f.attrs["env"] = "hopper"
        f.attrs["obs_dim"] = OBS_DIM
        f.attrs["act_dim"] = ACT_DIM
        f.attrs["segment_length"] = a.length
        f.attrs["seed"] = np.uint64(a.seed)
        f.attrs["generator"] = json.dumps({"fixture": "make_tiny_pool.py", "episodes": a.episodes})
        f.attrs["code_version"] = "fixture"


if __name__ == "__main__":
    main()
