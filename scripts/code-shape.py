#!/usr/bin/env python3
"""Reports source files over a line limit and functions over a length limit.

Usage: scripts/code-shape.py [--max-file 600] [--max-function 100] [paths...]
A function is a brace block whose opening line looks like a definition (a ')' before '{',
not a control statement, a lambda or an initializer), at any nesting of namespaces or classes.
Comments and string literals are stripped first. Exits 1 when anything is over a limit.
"""
import argparse, os, re, sys

def strip(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i); i = n if j < 0 else j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2); seg = text[i:(n if j < 0 else j + 2)]
            out.append('\n' * seg.count('\n')); i = n if j < 0 else j + 2
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:]); d = m.group(1) if m else ''
            j = text.find(')' + d + '"', i); seg = text[i:(n if j < 0 else j + len(d) + 2)]
            out.append('""' + '\n' * seg.count('\n')); i = n if j < 0 else j + len(d) + 2
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + c); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)

CONTROL = re.compile(r'\b(if|for|while|switch|catch|do|else|return)\b')

def functions(text):
    text = strip(text)
    lines = text.split('\n')
    stack = []  # (kind, start_line, header)
    result = []
    line_of = []
    pos = 0
    for ln, l in enumerate(lines):
        line_of.append(pos); pos += len(l) + 1
    def line_at(p):
        lo, hi = 0, len(line_of) - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if line_of[mid] <= p: lo = mid
            else: hi = mid - 1
        return lo + 1
    last = 0
    for m in re.finditer(r'[{};]', text):
        ch, p = m.group(), m.start()
        if ch == '{':
            header = text[last:p]
            h = ' '.join(header.split())
            kind = 'block'
            inside_function = any(k == 'function' for k, _, _ in stack)
            if not inside_function and h.endswith((')', 'const', 'override', 'noexcept', 'final')) \
                    and not CONTROL.search(h.split('(')[0]) and '=' not in h.split('(')[0] \
                    and not h.startswith(('namespace', 'struct', 'class', 'enum', 'union')):
                kind = 'function'
            elif not inside_function and re.search(r'\)\s*(const)?\s*(->\s*[\w:<>&*, ]+)?$', h) \
                    and not CONTROL.search(h) and re.match(r'^[\w:<>~&*, \[\]]+\(', h) and '=' not in h.split('(')[0]:
                kind = 'function'
            stack.append((kind, line_at(p), h))
            last = p + 1
        elif ch == '}':
            if stack:
                kind, start, h = stack.pop()
                if kind == 'function':
                    result.append((start, line_at(p), h[-80:]))
            last = p + 1
        else:
            last = p + 1
    return result

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--max-file', type=int, default=600)
    ap.add_argument('--max-function', type=int, default=100)
    ap.add_argument('paths', nargs='*', default=['src', 'calibration', 'report', 'mpi'])
    a = ap.parse_args()
    bad = 0
    for root in a.paths:
        for dp, _, fs in os.walk(root):
            for f in sorted(fs):
                if not f.endswith(('.h', '.cc', '.js')): continue
                p = os.path.join(dp, f)
                text = open(p, encoding='utf-8', errors='replace').read()
                n = text.count('\n')
                if n > a.max_file:
                    print(f'{p}: {n} lines (file limit {a.max_file})'); bad += 1
                for start, end, h in functions(text):
                    if end - start + 1 > a.max_function:
                        print(f'{p}:{start}: function of {end - start + 1} lines: {h}'); bad += 1
    print(f'{bad} over the limits')
    return 1 if bad else 0

if __name__ == '__main__':
    sys.exit(main())
