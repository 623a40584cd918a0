#!/usr/bin/env python3
"""The include graph of wheeltrack by folder, and the layering rules it must keep.

Usage: scripts/include-graph.py [--check] [--dot]
Prints one line per folder edge ("model -> track (5)": five includes from model/ into track/).
With --check it exits 1 when a rule is broken:
  * base/ includes nothing of the project; io/ includes only base/;
  * no physics folder includes model/, cli/, report/ or calibration/;
  * calibration/core includes neither Ceres nor NLopt;
  * MPI stays in mpi/: nothing of src/ but src/cli/main.cc includes mpi/, calibration/ does
    not, and only mpi/ includes <mpi.h>;
  * no cycle between folders.
"""
import collections, os, re, sys

ROOT = os.getcwd() if os.path.isdir('src') else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
PHYSICS = {'track', 'vehicle', 'wheel', 'contact', 'integration', 'post', 'frequency'}


def folder_of(rel):
    parts = rel.split('/')
    if parts[0] == 'src':
        return parts[1]
    if parts[0] == 'mpi':
        return 'mpi'
    return 'calibration/' + (parts[1] if len(parts) > 2 else '.')


def target_of(inc, here, including_dir):
    head = inc.split('/')[0]
    if '/' not in inc:
        if os.path.exists(os.path.join(including_dir, inc)):
            return here
        if os.path.exists(os.path.join(ROOT, 'calibration', inc)):
            return 'calibration/.'
        return None
    if os.path.exists(os.path.join(ROOT, 'src', inc)):
        return head
    if head == 'mpi' and os.path.exists(os.path.join(ROOT, inc)):
        return 'mpi'
    if os.path.exists(os.path.join(ROOT, 'calibration', inc)):
        return 'calibration/' + head
    return None


def graph():
    edges = collections.Counter()
    externals = collections.defaultdict(set)
    includers = collections.defaultdict(set)  # folder -> files including it, for the mpi rules
    for base in ('src', 'calibration', 'mpi'):
        for dp, _, fs in os.walk(os.path.join(ROOT, base)):
            for f in fs:
                if not f.endswith(('.h', '.cc')):
                    continue
                rel = os.path.relpath(os.path.join(dp, f), ROOT)
                here = folder_of(rel)
                for line in open(os.path.join(dp, f), encoding='utf-8'):
                    m = re.match(r'\s*#\s*include\s*[<"]([^">]+)[">]', line)
                    if not m:
                        continue
                    inc = m.group(1)
                    if inc.startswith(('ceres/', 'nlopt')) and '"' not in line:
                        externals[here].add(inc.split('/')[0].split('.')[0])
                    if inc == 'mpi.h' and here != 'mpi':
                        externals[here].add('mpi')
                    dst = target_of(inc, here, dp) if '"' in line else None
                    if dst and dst != here:
                        edges[(here, dst)] += 1
                        includers[dst].add(rel)
    return edges, externals, includers


def cycles(edges):
    adj = collections.defaultdict(set)
    for a, b in edges:
        adj[a].add(b)
    found, state = [], {}

    def visit(node, path):
        state[node] = 1
        for nxt in sorted(adj[node]):
            if state.get(nxt) == 1:
                found.append(path[path.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 2

    for n in sorted(adj):
        if n not in state:
            visit(n, [n])
    return found


def main():
    edges, externals, includers = graph()
    if '--dot' in sys.argv:
        print('digraph includes {')
        for (a, b), n in sorted(edges.items()):
            print(f'  "{a}" -> "{b}" [label={n}];')
        print('}')
    else:
        for (a, b), n in sorted(edges.items()):
            print(f'{a} -> {b} ({n})')
    broken = []
    for (a, b) in edges:
        if a == 'base':
            broken.append(f'base/ includes {b}/')
        if a == 'io' and b != 'base':
            broken.append(f'io/ includes {b}/ (only base/ is allowed)')
        if a in PHYSICS and (b in ('model', 'cli', 'report', 'io') or b.startswith('calibration')):
            broken.append(f'physics folder {a}/ includes {b}/')
    if externals.get('calibration/core'):
        broken.append('calibration/core includes ' + ', '.join(sorted(externals['calibration/core'])))
    for rel in sorted(includers['mpi']):
        if rel != 'src/cli/main.cc':
            broken.append(f'{rel} includes mpi/ (only src/cli/main.cc may)')
    for here, libs in sorted(externals.items()):
        if 'mpi' in libs:
            broken.append(f'{here}/ includes <mpi.h> (only mpi/ may)')
    for c in cycles(edges):
        broken.append('cycle: ' + ' -> '.join(c))
    for b in broken:
        print('rule broken: ' + b)
    if '--check' in sys.argv:
        print(f'{len(broken)} rules broken')
        return 1 if broken else 0
    return 0


if __name__ == '__main__':
    sys.exit(main())
