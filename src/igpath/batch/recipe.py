"""What a worker needs to plan in the plane or among prisms: a small picklable recipe.

A recipe holds the inputs an environment is built from (the raw obstacles, clearance, safety,
bounds) and the query settings (method, obstacle model, options, time limit), not the built
environment: it is sent once to each worker (a pool initializer, or a Dask scatter), and each
worker builds the same environment from it exactly as the caller did, once
(:mod:`igpath.batch.prepared`). Building is deterministic, so a worker's answers equal the
caller's own ``env.plan`` calls bit for bit.
caller's own ``env.plan`` calls bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .settings import PlanSettings, new_key

if TYPE_CHECKING:
    from ..environment import Environment
    from ..threed.front import Environment3D

__all__ = ["PlaneRecipe", "SpaceRecipe"]


@dataclass(frozen=True)
class PlaneRecipe:
    """The inputs of an :class:`~igpath.Environment` and the batch's plan settings."""

    obstacles: tuple[Any, ...]
    clearance: float
    safety: str
    bounds: tuple[float, float, float, float] | None
    arc_segments: int
    settings: PlanSettings
    key: str = field(default_factory=new_key)
    geo = False

    @classmethod
    def from_environment(cls, env: Environment, settings: PlanSettings) -> PlaneRecipe:
        """Return the recipe an environment was built from.

        Parameters
        ----------
        env : Environment
            The environment (its constructor's inputs are kept, not its prepared state).
        settings : PlanSettings
            How the queries are planned.

        Returns
        -------
        PlaneRecipe
        """
        ws = env.workspace  # immutable, and it keeps its inputs as given
        return cls(tuple(ws.input_polygons), ws.clearance, str(ws.safety.value), ws.bounds,
                   ws.arc_segments, settings)

    def environment(self) -> Environment:
        """Build the environment in this process, exactly as the caller's was built."""
        from ..environment import Environment

        return Environment(list(self.obstacles), clearance=self.clearance, safety=self.safety,
                           bounds=self.bounds, arc_segments=self.arc_segments)


@dataclass(frozen=True)
class SpaceRecipe:
    """The inputs of an :class:`~igpath.Environment3D` and the batch's plan settings.

    The prisms, band and clearances as the environment checked them; every query is from
    (x, y, z) to (x, y, z).
    """

    prisms: tuple[Any, ...]
    band: tuple[float, float]
    clearance: float
    vertical_clearance: float
    bounds: tuple[float, float, float, float] | None
    arc_segments: int
    settings: PlanSettings
    key: str = field(default_factory=new_key)
    geo = False
    dim = 3

    @classmethod
    def from_environment(cls, env: Environment3D, settings: PlanSettings) -> SpaceRecipe:
        """Return the recipe a 3-D environment was built from (its checked inputs)."""
        m = env.model
        bounds = None if m.bounds is None else tuple(float(b) for b in m.bounds)
        return cls(tuple(m.prisms), m.band, m.alpha, m.beta, bounds, m.arc_segments, settings)

    def environment(self) -> Environment3D:
        """Build the 3-D environment in this process."""
        from ..threed.front import Environment3D

        return Environment3D(list(self.prisms), band=self.band, clearance=self.clearance,
                             vertical_clearance=self.vertical_clearance, bounds=self.bounds,
                             arc_segments=self.arc_segments)
