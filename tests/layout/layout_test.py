"""The layout issue 26 asks for, checked on the source tree (no build): cores apart from nodes, no
folder that includes from a folder including it back, no include from a core up into the nodes,
and no function under components/ longer than 60 lines (docs/architecture.md "Folders")."""
import collections
import os
import re
import unittest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
COMPONENTS = os.path.join(REPO, "components")
MAX_FUNCTION_LINES = 60
CONTROL = re.compile(r"(if|for|while|switch|else|do|catch|try|namespace|class|struct|enum|union|return|case)\b")


def sources():
    for root, _, files in os.walk(COMPONENTS):
        for name in sorted(files):
            if name.endswith((".cpp", ".hpp")):
                yield os.path.join(root, name)


def folder_of(path):
    """components/<x>, or components/nodes/<x> for a node: the unit the layout is about."""
    parts = os.path.relpath(path, COMPONENTS).split(os.sep)
    return "nodes/" + parts[1] if parts[0] == "nodes" else parts[0]


def include_graph():
    """folder -> {folder it includes from: an example 'file: header'}, through "scara/..." headers."""
    owner = {}
    for path in sources():
        match = re.search(r"/include/(scara/.+)$", path)
        if match:
            owner[match.group(1)] = folder_of(path)
    edges = collections.defaultdict(dict)
    for path in sources():
        with open(path, encoding="utf-8", errors="replace") as handle:
            for line in handle:
                match = re.match(r'#include "(scara/[^"]+)"', line)
                if match and match.group(1) in owner and owner[match.group(1)] != folder_of(path):
                    edges[folder_of(path)].setdefault(owner[match.group(1)],
                                                      f"{os.path.relpath(path, REPO)}: {match.group(1)}")
    return edges


def long_functions(path):
    """(lines, first line, header) of each function body in `path` longer than the limit: a line at
    file or class level (indent <= 2) that ends with '{' after a ')' and is no control statement,
    up to its matching '}'."""
    with open(path, encoding="utf-8", errors="replace") as handle:
        lines = handle.read().split("\n")
    found, i = [], 0
    while i < len(lines):
        text = lines[i].strip()
        indent = len(lines[i]) - len(lines[i].lstrip())
        if (text.endswith("{") and ")" in text and indent <= 2 and not CONTROL.match(text)
                and not text.startswith("}") and "= [" not in text):
            depth, j = 0, i
            while j < len(lines):
                depth += lines[j].count("{") - lines[j].count("}")
                if depth <= 0 and j > i:
                    break
                j += 1
            if j - i + 1 > MAX_FUNCTION_LINES:
                found.append((j - i + 1, i + 1, text[:80]))
            i = j + 1
        else:
            i += 1
    return found


class Layout(unittest.TestCase):
    def test_no_folder_includes_from_a_folder_that_includes_it_back(self):
        edges = include_graph()
        both = [f"{a} <-> {b} ({edges[a][b]}; {edges[b][a]})" for a in sorted(edges) for b in sorted(edges[a])
                if a < b and a in edges.get(b, {})]
        self.assertEqual(both, [])

    def test_no_core_includes_a_node(self):
        edges = include_graph()
        up = [f"{a} -> {b} ({why})" for a, targets in sorted(edges.items()) if not a.startswith("nodes/")
              for b, why in sorted(targets.items()) if b.startswith("nodes/")]
        self.assertEqual(up, [])

    def test_no_function_is_longer_than_60_lines(self):
        long = [f"{os.path.relpath(path, REPO)}:{line}: {n} lines: {head}"
                for path in sources() for n, line, head in long_functions(path)]
        self.assertEqual(long, [], "\n".join(long))

    def test_the_checker_sees_a_long_function(self):
        # The rule can fail: a function of 61 lines (signature to closing brace) is found, one of 60 is not.
        import tempfile
        for body_lines, expected in ((57, 0), (58, 1)):
            with tempfile.NamedTemporaryFile("w", suffix=".cpp", delete=False) as handle:
                handle.write("int f(int x) {\n" + "  x += 1;\n" * body_lines + "  return x;\n}\n")
            try:
                self.assertEqual(len(long_functions(handle.name)), expected, body_lines)
            finally:
                os.unlink(handle.name)


if __name__ == "__main__":
    unittest.main()
