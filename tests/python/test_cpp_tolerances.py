"""The C++ tests' tolerances say what they are: Catch2's Approx adds a relative
epsilon of about 1.2e-5 by default (100 float epsilons), so an Approx with a
margin and no epsilon of its own checks against the looser of the two, not the
margin written beside it. Every Approx(...).margin(...) in tests/cpp names its
epsilon: .epsilon(0) where the margin is the tolerance."""

import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TESTS = os.path.join(ROOT, "tests", "cpp")


def approx_chains(text):
    """Each Approx(...) expression with its chained calls, up to the end of its statement."""
    for m in re.finditer(r"\bApprox\(", text):
        yield text.count("\n", 0, m.start()) + 1, text[m.start():text.find(";", m.start())]


def margins_without_epsilon(root=TESTS):
    found = []
    for name in sorted(os.listdir(root)):
        if name.endswith((".cpp", ".hpp")):
            with open(os.path.join(root, name)) as f:
                text = f.read()
            found += [f"{name}:{line}" for line, chain in approx_chains(text)
                      if ".margin(" in chain and ".epsilon(" not in chain]
    return found


def test_every_margin_names_its_epsilon():
    assert margins_without_epsilon() == []


def test_the_check_sees_a_margin_alone(tmp_path):
    (tmp_path / "t.cpp").write_text("CHECK(x == Approx(1.0)\n  .margin(1e-9));\nCHECK(y == Approx(2.0).epsilon(0)"
                                    ".margin(1e-9));\nCHECK(z == Approx(3.0));\n")
    assert margins_without_epsilon(tmp_path) == ["t.cpp:1"]
