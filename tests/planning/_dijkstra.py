"""The textbook Dijkstra the brute-force oracles of the planner tests share."""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterable


def dijkstra(n: int, neighbours: Callable[[int], Iterable[tuple[int, float]]],
             source: int = 0, target: int = 1) -> float:
    """Length of the shortest path from ``source`` to ``target`` (inf if none) on ``n`` nodes."""
    dist = [math.inf] * n
    dist[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        if u == target:
            return d
        for v, w in neighbours(u):
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return math.inf
