#!/usr/bin/env python3
"""The module import graph of src/ (use crate::a::b, use super::x): prints its cycles between the
top-level modules and inside sph, flow, models, case, ui, analysis, render and output, then every
top-level module with the modules it imports. Usage: scripts/module_cycles.py [src]"""
import os, re, sys, itertools
root = sys.argv[1] if len(sys.argv) > 1 else 'src'
mods = {}
for dp, _, fs in os.walk(root):
    for f in fs:
        if not f.endswith('.rs'): continue
        p = os.path.join(dp, f)
        rel = os.path.relpath(p, root)[:-3].split(os.sep)
        if rel[-1] == 'mod': rel = rel[:-1]
        if rel in (['lib'], ['main']): continue
        mods['::'.join(rel)] = open(p).read()
def resolve(cur, path):
    parts = path.split('::')
    if parts[0] == 'crate':
        parts = parts[1:]
    elif parts[0] == 'super':
        base = cur.split('::')[:-1]
        while parts and parts[0] == 'super':
            parts = parts[1:]
            if parts and parts[0]=='super': base = base[:-1]
        parts = base + parts
    elif parts[0] == 'self':
        parts = cur.split('::') + parts[1:]
    else:
        return None
    # longest existing module prefix
    for n in range(len(parts), 0, -1):
        m = '::'.join(parts[:n])
        if m in mods: return m
    return None
edges = {m: set() for m in mods}
for m, src in mods.items():
    src = src.split('#[cfg(test)]')[0]
    for use in re.findall(r'\buse\s+([^;]+);', src) + re.findall(r'\b((?:crate|super)(?:::\w+)+)', src):
        u = use.strip()
        heads = []
        mm = re.match(r'((?:crate|super|self)(?:::\w+)*)(?:::\{(.*)\})?', u, re.S)
        if not mm: continue
        base = mm.group(1)
        if mm.group(2):
            for item in mm.group(2).split(','):
                item = item.strip().split(' as ')[0].split('::{')[0]
                if item: heads.append(base + '::' + item.split('::')[0] if not item.startswith('self') else base)
        else:
            heads.append(base)
        for h in heads:
            t = resolve(m, h)
            if t and t != m and not m.startswith(t + '::') and not t.startswith(m + '::'):
                edges[m].add(t)
# collapse to a level: top-level modules and sph/flow/models/ui submodules
def level(m): 
    p = m.split('::')
    return '::'.join(p[:2]) if p[0] in ('sph','ui','case','flow','models','analysis','render','output') else p[0]
g = {}
for a, bs in edges.items():
    for b in bs:
        la, lb = level(a), level(b)
        if la != lb and not (la.split('::')[0]==lb.split('::')[0] and False):
            g.setdefault(la, set()).add(lb)
# find cycles between top-level modules (ignoring submodule-parent edges)
top = {}
for a, bs in edges.items():
    for b in bs:
        ta, tb = a.split('::')[0], b.split('::')[0]
        if ta != tb: top.setdefault(ta, set()).add(tb)
def sccs(graph):
    idx, low, st, on, out, c = {}, {}, [], set(), [], [0]
    nodes = set(graph) | {v for vs in graph.values() for v in vs}
    def visit(v):
        idx[v] = low[v] = c[0]; c[0] += 1; st.append(v); on.add(v)
        for w in graph.get(v, ()):
            if w not in idx: visit(w); low[v] = min(low[v], low[w])
            elif w in on: low[v] = min(low[v], idx[w])
        if low[v] == idx[v]:
            comp = []
            while True:
                w = st.pop(); on.discard(w); comp.append(w)
                if w == v: break
            if len(comp) > 1: out.append(sorted(comp))
    for v in nodes:
        if v not in idx: visit(v)
    return out
print('top-level cycles:', sccs(top))
for parent in ('sph','flow','models','case','ui','analysis','render','output'):
    sub = {}
    for a, bs in edges.items():
        if not a.startswith(parent + '::'): continue
        for b in bs:
            if b.startswith(parent + '::'): sub.setdefault(a, set()).add(b)
    cyc = sccs(sub)
    if cyc: print(f'{parent} cycles:', cyc)
for a in sorted(top): print(' ', a, '->', ', '.join(sorted(top[a])))
