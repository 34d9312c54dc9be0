"""The error that settings which cannot run raise, shared by the validator and the checkpoint's resume check."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["ConfigError"]


class ConfigError(ValueError):
    """Settings that cannot run; ``problems`` lists every one, each naming its key and allowed range."""

    def __init__(self, problems: Sequence[str], header: str = "invalid settings") -> None:
        self.problems = list(problems)
        self.header = header
        n = len(self.problems)
        super().__init__(
            f"{header} ({n} problem{'s' if n != 1 else ''}):\n" + "\n".join(f"  - {p}" for p in self.problems)
        )
