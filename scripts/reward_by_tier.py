#!/usr/bin/python3
"""Per cluster of a `prec train` run: the learned reward per step over the pool, per pool tier
and for long and short episodes. The validation gate's reward_margin compares a policy's reward
on its own rollouts with the pool mean; this shows which of the pool's behaviours lift or lower
that mean (docs/deploy.md).

usage: reward_by_tier.py RUN_DIR POOL.h5
Reads RUN_DIR/relabel/rewards_<k>.bin (the PRECBIN format of docs/nn.md, kind
prec_relabelled_rewards) and the pool's episodes/{start,length,tier}."""
import glob
import os
import struct
import sys

import h5py
import numpy as np

KIND = b'prec_relabelled_rewards'
LONG_EPISODE = 900  # steps: an episode that (nearly) lasted the 1000-step limit
SHORT_EPISODE = 100
TIER_NAMES = {0: 'random', 1: 'medium', 2: 'expert', 255: 'unknown'}  # data::Tier


def read_rewards(path):
    raw = open(path, 'rb').read()
    if not raw.startswith(b'PRECBIN\n'):
        raise SystemExit(f'{path}: not a PRECBIN file')
    version, kind_len = struct.unpack_from('<II', raw, 8)
    kind = raw[16:16 + kind_len]
    if version != 1 or kind != KIND:
        raise SystemExit(f'{path}: version {version}, kind {kind!r}; want 1, {KIND!r}')
    at = 16 + kind_len + 8  # the u64 payload size
    (source_len,) = struct.unpack_from('<Q', raw, at)
    at += 8 + source_len
    clusters, n = struct.unpack_from('<IQ', raw, at)
    at += 12
    rewards = np.frombuffer(raw, dtype='<f4', count=clusters * n, offset=at)
    return rewards.reshape(clusters, n)


def steps_of(starts, lengths):
    return np.concatenate([np.arange(s, s + l) for s, l in zip(starts, lengths)])


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    run, pool_path = sys.argv[1], sys.argv[2]
    with h5py.File(pool_path, 'r') as pool:
        start = pool['episodes/start'][:]
        length = pool['episodes/length'][:]
        tier = pool['episodes/tier'][:]
    groups = [(f'{TIER_NAMES.get(int(t), t)} tier', tier == t) for t in np.unique(tier)]
    groups += [(f'episodes >= {LONG_EPISODE} steps', length >= LONG_EPISODE),
               (f'episodes < {SHORT_EPISODE} steps', length < SHORT_EPISODE)]
    files = sorted(glob.glob(os.path.join(run, 'relabel', 'rewards_*.bin')))
    if not files:
        raise SystemExit(f'{run}/relabel: no rewards_<k>.bin')
    print('| reward file | pool mean | ' + ' | '.join(
        f'{name} ({mask.sum()} episodes, {length[mask].sum()} steps)' for name, mask in groups) +
          ' |')
    print('|---|---:|' + '---:|' * len(groups))
    for path in files:
        for r in read_rewards(path):
            if r.size != length.sum():
                raise SystemExit(f'{path}: {r.size} rewards, the pool has {length.sum()} steps')
            cells = [f'{r[steps_of(start[m], length[m])].mean():.3f}' if m.any() else 'n/a'
                     for _, m in groups]
            print(f'| {os.path.basename(path)} | {r.mean():.3f} | ' + ' | '.join(cells) + ' |')


if __name__ == '__main__':
    main()
