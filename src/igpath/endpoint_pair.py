"""A query's start and goal checked together: in one compiled call when both are plainly free.

:func:`resolve_endpoints` is what :meth:`igpath.Environment.plan` asks; it gives what
:func:`igpath.endpoints.resolve_endpoint` gives for the start, then the goal.
"""

from __future__ import annotations

import weakref

from .endpoints import Endpoint, free_endpoint, resolve_endpoint
from .geometry.coercion import plain_point
from .kernels import switch as kernel_switch  # light: numba is imported only when used
from .options import ObstacleModel
from .workspace import Workspace

__all__ = ["resolve_endpoints"]


def resolve_endpoints(ws: Workspace, start: object, goal: object,
                      model: ObstacleModel = ObstacleModel.HULL) -> tuple[Endpoint, Endpoint]:
    """Return ``resolve_endpoint`` of the start, then of the goal (a query's two end points).

    The usual pair (two plain points, both inside the bounds and certified outside every
    obstacle and grown cover) is checked in one compiled call
    (:func:`igpath.kernels.endpoints.free_pair`); any other goes through
    :func:`resolve_endpoint`, start first, so the errors are the same.
    """
    fast = _free_pair(ws, start, goal, model)
    if fast is not None:
        return fast
    return (resolve_endpoint(ws, start, "start", model),
            resolve_endpoint(ws, goal, "goal", model))


def _free_pair(ws: Workspace, start: object, goal: object, model: ObstacleModel
               ) -> tuple[Endpoint, Endpoint] | None:
    """Both end points, when the kernels certify them free; else None (check each in full)."""
    if not kernel_switch.enabled():
        return None
    s, g = plain_point(start), plain_point(goal)
    if s is None or g is None:
        return None
    prepared = _pair_arguments(ws, model)
    if prepared is None:
        return None
    (sx, sy), (gx, gy) = s.tolist(), g.tolist()
    local = prepared[0](sx, sy, gx, gy, *prepared[1])
    if len(local) != 2:
        return None
    return free_endpoint("start", s, local[0]), free_endpoint("goal", g, local[1])


# Per workspace and model: the pair kernel and its fixed arguments (origin, bounds, packs).
_PAIR_ARGUMENTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _pair_arguments(ws: Workspace, model: ObstacleModel) -> tuple | None:
    """Return ``(kernel, arguments after the two points)`` for ``_free_pair``, or None.

    Found once per workspace and model (the kernels on: the packs exist from then on).
    """
    per_model = _PAIR_ARGUMENTS.get(ws)
    if per_model is None:
        per_model = _PAIR_ARGUMENTS[ws] = {}
    if model in per_model:
        return per_model[model]
    reference, grown = ws.covers(model), ws.grown_covers(model)
    packs = [reference.kernel_pack()] + ([] if grown is reference else [grown.kernel_pack()])
    found = None
    if all(p is not None for p in packs):
        bounds = ws.bounds
        box = (False, 0.0, 0.0, 0.0, 0.0) if bounds is None else (True, *bounds)
        kernels = kernel_switch.kernel_module("endpoints")
        fn = kernels.free_pair if len(packs) == 1 else kernels.free_pair_grown
        found = (fn, (*ws.origin.tolist(), *box, *(a for p in packs for a in p)))
    per_model[model] = found
    return found
