"""How every query of a batch is planned (the method, options, time limit), and recipe keys."""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from typing import Any

__all__ = ["PlanSettings", "new_key"]


@dataclass(frozen=True)
class PlanSettings:
    """How every query of a batch is planned: the method, its options, the time limit."""

    method: str = "igp"
    model: str | None = None  # the obstacle model; None: the method's default
    time_limit: float | None = None
    options: tuple[tuple[str, Any], ...] = ()

    def plan_kwargs(self) -> dict[str, Any]:
        """Return the keyword arguments of ``Environment.plan`` (besides start and goal)."""
        kwargs: dict[str, Any] = dict(self.options)
        if self.model is not None:
            kwargs["model"] = self.model
        if self.time_limit is not None:
            kwargs["time_limit"] = self.time_limit
        return kwargs


def new_key() -> str:
    """Return a fresh key naming one batch's recipe in every worker."""
    return uuid.uuid4().hex
