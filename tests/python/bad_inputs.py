"""The shared list of invalid scenario texts (tests/data/bad_inputs.json), as
(text, fragment) pairs: the C++, Python and CLI tests all read it."""

import json
import os

_PATH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "bad_inputs.json")

with open(_PATH, encoding="utf-8") as _f:
    BAD_INPUTS = [(c["text"], c["fragment"]) for c in json.load(_f)["cases"]]
