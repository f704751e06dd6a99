#!/usr/bin/env python3
"""Lists the import cycles between the modules of each crate (strongly
connected components of their `crate::` and `super::` paths, comments and
test modules left out). Run from the repository root: python3
scripts/import-cycles.py"""
import re, os, glob, sys
sys.setrecursionlimit(10000)
def graph(root):
    d = {}
    for f in glob.glob(root + '/**/*.rs', recursive=True):
        rel = os.path.relpath(f, root)[:-3].replace('/mod', '')
        parts = rel.split('/')
        m = '::'.join(parts)
        src = open(f).read()
        i = src.find('#[cfg(test)]')
        if i >= 0: src = src[:i]
        src = '\n'.join(l for l in src.split('\n') if not l.strip().startswith('//'))
        for u in re.findall(r'\bcrate::([a-z_]+(?:::[a-z_]+)?)', src):
            top = u.split('::')[0]
            d.setdefault(m, set()).add(u if top in ('cmd', 'light', 'brdf', 'bvh') else top)
        for u in re.findall(r'\bsuper::([a-z_]+)', src):
            parent = '::'.join(parts[:-1])
            d.setdefault(m, set()).add((parent + '::' if parent else '') + u)
    return d
for root in ['crates/glint-core/src', 'crates/glint-gpu/src', 'crates/glint-app/src', 'src']:
    d = graph(root)
    idx = {}; low = {}; st = []; on = set(); sccs = []; c = [0]
    def sc(v):
        idx[v] = low[v] = c[0]; c[0] += 1; st.append(v); on.add(v)
        for w in d.get(v, ()):
            if w not in idx: sc(w); low[v] = min(low[v], low[w])
            elif w in on: low[v] = min(low[v], idx[w])
        if low[v] == idx[v]:
            comp = []
            while True:
                w = st.pop(); on.discard(w); comp.append(w)
                if w == v: break
            if len(comp) > 1: sccs.append(sorted(comp))
    for v in list(d):
        if v not in idx: sc(v)
    print(root, sccs)
