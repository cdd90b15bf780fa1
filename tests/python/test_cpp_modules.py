"""The C++ engine's module graph (a module: a header in cpp/include/swarmc/<layer>/
and its source in cpp/src/<layer>/, or a private header): the layers are held
by the build (docs/architecture.md); within a layer, the circles of modules
that still use each other are listed here, and the test fails on any new one
or any that grows, so that the list can only shrink."""

import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

# Each a set of modules that reach each other by their includes (docs/architecture.md: left to untie).
KNOWN_CIRCLES = [
]


def module_graph(root=ROOT):
    graph = {}
    for base in ("cpp/include/swarmc", "cpp/src"):
        for folder, _, names in os.walk(os.path.join(root, base)):
            for name in names:
                if not name.endswith((".hpp", ".cpp")):
                    continue
                path = os.path.join(folder, name)
                module = os.path.splitext(os.path.relpath(path, os.path.join(root, base)))[0]
                with open(path, encoding="utf-8") as f:
                    for target in INCLUDE.findall(f.read()):
                        if target.startswith("swarmc/"):
                            used = os.path.splitext(target[len("swarmc/"):])[0]
                        else:  # a private header beside the file
                            used = os.path.splitext(os.path.join(os.path.dirname(module), target))[0]
                        if used != module:
                            graph.setdefault(module, set()).add(used)
    return graph


def circles(graph):
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(component)

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def test_no_new_module_circle_in_the_engine():
    for circle in circles(module_graph()):
        assert any(circle <= known for known in KNOWN_CIRCLES), f"a new circle of C++ modules: {sorted(circle)}"


def test_every_known_circle_is_still_there():
    """An entry that no longer closes is removed from the list, so that it cannot come back unnoticed."""
    found = circles(module_graph())
    for known in KNOWN_CIRCLES:
        assert any(circle <= known for circle in found), f"untied, to remove from KNOWN_CIRCLES: {sorted(known)}"


def test_the_circle_finder_finds_one():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [{"a", "b", "c"}]
    assert circles({"a": {"b"}, "b": set()}) == []
