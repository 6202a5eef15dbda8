#!/usr/bin/python3
"""Regenerates the spread and noise-rate tables of docs/users.md from data/pools/<env>.h5.

  scripts/users_tables.py docs/users.md        (PREC=path/to/prec, default devel/lib/prec_learning/prec)
"""
import os
import subprocess
import sys
P = os.environ.get("PREC", "devel/lib/prec_learning/prec")
envs = [e for e in ['hopper', 'walker2d', 'halfcheetah', 'ant'] if os.path.exists('data/pools/%s.h5' % e)]
rows = ['| env | segments | component | std | p95 - p05 | corr (1,2) (1,3) (2,3) | check |', '|---|---|---|---|---|---|---|']
for e in envs:
    out = subprocess.run([P, 'users', 'describe', '--pool', 'data/pools/%s.h5' % e], capture_output=True, text=True).stdout.splitlines()
    seg = out[0].split()[3]
    comps = [l.split() for l in out[2:5]]
    corr = out[5].split()
    check = out[6].split()[-1]
    for i, c in enumerate(comps):
        rows.append('| %s | %s | %s | %s | %s | %s | %s |' % (e if i == 0 else '', seg if i == 0 else '', c[0], c[2], c[5],
                    ' '.join([corr[2], corr[4], corr[6]]) if i == 0 else '', check if i == 0 else ''))
spread = '\n'.join(rows)
noise = subprocess.run([P, 'users', 'noise-rates', '--pools', 'data/pools', '--envs', ','.join(envs), '--seeds', '3'], capture_output=True, text=True).stdout.strip()
noise = '\n'.join(l for l in noise.splitlines() if l.startswith('|'))
doc = open(sys.argv[1]).read()
def put(doc, tag, text):
    start = '<!-- %s -->' % tag
    end = '<!-- /%s -->' % tag
    if tag.upper() + '_TABLE' in doc:
        return doc.replace(tag.upper() + '_TABLE', start + '\n' + text + '\n' + end)
    a = doc.index(start); b = doc.index(end)
    return doc[:a] + start + '\n' + text + '\n' + doc[b:]
doc = put(doc, 'spread', spread)
doc = put(doc, 'noise', noise)
open(sys.argv[1], 'w').write(doc)
print(spread); print(noise)
