#!/usr/bin/env python3
"""The module include graph of lib/dustcake (docs/ARCHITECTURE.md "Layers").

Reads every header and source under lib/dustcake/<module>/, collects its `#include "dustcake/<other>/..."`
lines and prints the graph between modules: one line per module with the modules it includes, then the layers
(each module above everything it includes) and any cycle. With --check it exits 1 when the graph has a cycle or an
edge that lib/CMakeLists.txt does not allow (the DEPENDS of each dustcake_module()), or when the graph printed in
docs/ARCHITECTURE.md is not this one, so the documented arrows, the build's arrows and the code's arrows are the
same. With --markdown it prints the block for docs/ARCHITECTURE.md.

Usage: scripts/include-graph.py [--check] [--markdown] [--files]
"""
import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
LIB = ROOT / "lib" / "dustcake"
INCLUDE = re.compile(r'^\s*#\s*include\s+"dustcake/([a-z_]+)/([^"]+)"')


def module_edges():
    """{module: {other: [file, ...]}} for every include of another module."""
    edges = {}
    for d in sorted(p for p in LIB.iterdir() if p.is_dir()):
        m = d.name
        edges.setdefault(m, {})
        for f in sorted(d.rglob("*")):
            if f.suffix not in (".hpp", ".cpp", ".h", ".c", ".in"):
                continue
            for line in f.read_text(errors="replace").splitlines():
                g = INCLUDE.match(line)
                if g and g.group(1) != m:
                    edges[m].setdefault(g.group(1), []).append(str(f.relative_to(ROOT)))
    return edges


def allowed_edges():
    """{module: set(dependencies)} from the dustcake_module() calls of lib/CMakeLists.txt."""
    text = (ROOT / "lib" / "CMakeLists.txt").read_text()
    allowed = {"reader": set()}  # the SPH reader is its own target (lib/dustcake/reader/CMakeLists.txt): alone
    for name, body in re.findall(r"dustcake_module\(\s*([a-z_]+)([^)]*)\)", text):
        deps = set()
        for key in ("DEPENDS", "HEADERS_FROM"):
            m = re.search(key + r"((?:\s+[a-z_]+)+)", body)
            if m:
                deps |= set(m.group(1).split()) - {"DEPENDS", "HEADERS_FROM"}
        allowed[name] = deps
    return allowed


def closure(allowed, m, seen=None):
    seen = set() if seen is None else seen
    for d in allowed.get(m, ()):
        if d not in seen:
            seen.add(d)
            closure(allowed, d, seen)
    return seen


def layers(edges):
    """Longest-path layering (0 = includes nothing); None when there is a cycle."""
    level, visiting = {}, set()

    def depth(m):
        if m in level:
            return level[m]
        if m in visiting:
            raise ValueError(m)
        visiting.add(m)
        level[m] = 1 + max((depth(o) for o in edges.get(m, {})), default=-1)
        visiting.discard(m)
        return level[m]

    try:
        for m in edges:
            depth(m)
    except ValueError as e:
        return None, str(e)
    return level, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 on a cycle or an edge the build does not allow")
    ap.add_argument("--markdown", action="store_true", help="print the block for docs/ARCHITECTURE.md")
    ap.add_argument("--files", action="store_true", help="list the files behind each edge")
    a = ap.parse_args()
    edges = module_edges()
    allowed = allowed_edges()
    level, cycle = layers(edges)
    out = []
    if level is not None:
        out.append("layer  module       includes (direct)")
        for m in sorted(edges, key=lambda m: (-level[m], m)):
            out.append(f"{level[m]:>5}  {m:<12} {' '.join(sorted(edges[m])) or '-'}")
            if a.files:
                for o in sorted(edges[m]):
                    for f in sorted(set(edges[m][o])):
                        out.append(f"{'':>20}{o}: {f}")
    bad = []
    for m, os_ in edges.items():
        if m not in allowed:
            bad.append(f"{m}: no dustcake_module({m} ...) in lib/CMakeLists.txt")
            continue
        ok = closure(allowed, m)
        for o in os_:
            if o not in ok:
                bad.append(f"{m} -> {o}: not allowed by lib/CMakeLists.txt ({', '.join(sorted(set(os_[o])))})")
    if cycle:
        bad.append(f"cycle through {cycle}")
    doc = (ROOT / "docs" / "ARCHITECTURE.md").read_text()
    if level is not None and "```\n" + "\n".join(out) + "\n```" not in doc:
        bad.append("docs/ARCHITECTURE.md does not show this graph (paste the output of --markdown)")
    if a.markdown:
        print("```")
        print("\n".join(out))
        print("```")
    else:
        print("\n".join(out))
    for b in bad:
        print("UPWARD/UNDECLARED:", b, file=sys.stderr)
    if not bad:
        print("no cycle; every edge is one the build allows" if level is not None else "", file=sys.stderr)
    return 1 if (a.check and bad) else 0


if __name__ == "__main__":
    sys.exit(main())
