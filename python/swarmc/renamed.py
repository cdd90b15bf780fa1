"""Names that changed, so that one quantity has one name across Python, JSON
and the command line (CHANGELOG.md lists each). A dict of statistics reads
its old keys still, with a DeprecationWarning naming the new one."""

from __future__ import annotations

import warnings
from typing import Any, Mapping

#: old key -> new key, in every statistics record (robust training and
#: validation, out-of-sample checks, the robust job's rows).
RENAMED_KEYS = {"by_constraint": "violations", "quantile_90": "quantile"}


class Statistics(dict):
    """A statistics record; ``d["by_constraint"]`` reads ``d["violations"]`` with a DeprecationWarning."""

    def __init__(self, record: Mapping[str, Any] = (), **more: Any):
        super().__init__(record, **more)
        for old, new in RENAMED_KEYS.items():  # a record written before the rename
            if old in self and new not in self:
                self[new] = super().pop(old)

    def _renamed(self, key: Any) -> Any:
        if key in RENAMED_KEYS and not super().__contains__(key):
            warnings.warn(f"{key!r} is now {RENAMED_KEYS[key]!r} (CHANGELOG.md)", DeprecationWarning, stacklevel=3)
            return RENAMED_KEYS[key]
        return key

    def __getitem__(self, key: Any) -> Any:
        return super().__getitem__(self._renamed(key))

    def get(self, key: Any, default: Any = None) -> Any:
        return super().get(self._renamed(key), default)

    def __contains__(self, key: Any) -> bool:
        return super().__contains__(key) or (key in RENAMED_KEYS and super().__contains__(RENAMED_KEYS[key]))

    def __reduce__(self):
        return (Statistics, (dict(self),))
