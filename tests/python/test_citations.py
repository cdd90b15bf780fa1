"""Code comments cite the project's own documents by anchors the docs build
defines (docs/model.md's sections, BENCHMARKS.md's labels), never a model
document outside the repository, a benchmark paragraph's number or an issue
number, which rot."""

import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CODE = ("cpp", "python", "tests", "bench", "scripts")
SUFFIXES = (".cpp", ".hpp", ".py", ".sh")
SELF = {"test_citations.py", "test_docs.py"}


def code_files():
    for base in CODE:
        for folder, _, names in os.walk(os.path.join(ROOT, base)):
            for name in names:
                if name.endswith(SUFFIXES) and name not in SELF:
                    path = os.path.join(folder, name)
                    with open(path, encoding="utf-8") as f:
                        yield os.path.relpath(path, ROOT), f.read()


def labels(document):
    with open(os.path.join(ROOT, document), encoding="utf-8") as f:
        return set(re.findall(r"^\(([a-z0-9-]+)\)=$", f.read(), re.M))


def test_every_cited_anchor_exists():
    known = {"docs/model.md": labels("docs/model.md"), "BENCHMARKS.md": labels("BENCHMARKS.md")}
    cited = 0
    for path, text in code_files():
        for document, first, more in re.findall(r"(docs/model\.md|BENCHMARKS\.md)#([a-z0-9-]+)((?: and #[a-z0-9-]+)*)",
                                               text):
            for anchor in [first] + re.findall(r"#([a-z0-9-]+)", more):
                cited += 1
                assert anchor in known[document], f"{path}: {document}#{anchor} is not a label of {document}"
    assert cited > 80  # the code cites the model throughout


def test_no_citation_that_rots():
    for path, text in code_files():
        for pattern in (r"MODEL\.md", r"\bissues? \d+\b", r"BENCHMARKS(?:\.md)? \d"):
            found = re.search(pattern, text)
            assert found is None, f"{path}: cites {found.group(0)!r}; cite docs/model.md#... or BENCHMARKS.md#..."
