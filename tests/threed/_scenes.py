"""Hypothesis strategies for small 3-D scenes: boxes with mixed heights between two ends."""

from __future__ import annotations

import math
from dataclasses import dataclass

import shapely
from hypothesis import strategies as st

from igpath import Prism

BAND = (0.0, 30.0)


@dataclass
class Scene:
    prisms: list
    start: tuple
    goal: tuple
    alpha: float
    beta: float
    band: tuple = BAND


@st.composite
def boxes(draw, heights=True):
    # Thin, long walls across the ends' x direction as often as small blocks: going over
    # them is then often cheaper than going around.
    x = draw(st.integers(0, 16))
    y = draw(st.integers(-6, 16))
    w = draw(st.integers(1, 4))
    h = draw(st.sampled_from([1, 3, 5, 12, 24, 30]))
    if not heights:
        return Prism(shapely.box(x, y, x + w, y + h))
    bottom = draw(st.sampled_from([-math.inf, -math.inf, 0.0, 6.0, 12.0]))
    top = draw(st.sampled_from([2.0, 4.0, 8.0, 14.0, 20.0, math.inf]).filter(lambda t: t > bottom))
    return Prism(shapely.box(x, y, x + w, y + h), bottom, top)


@st.composite
def scenes(draw, max_prisms=4, heights=True, same_altitude=False):
    prisms = draw(st.lists(boxes(heights), min_size=1, max_size=max_prisms))
    alpha = draw(st.sampled_from([0.0, 0.5]))
    beta = draw(st.sampled_from([0.0, 0.5, 1.0]))
    # Low ends more often than not, so that the prisms are in the way.
    altitude = st.sampled_from([0.0, 0.0, 1.0, 3.0, 7.0, 15.0, 30.0])
    zs = draw(altitude)
    zg = zs if same_altitude else draw(altitude)
    # The ends lie left and right of every footprint, so they are always valid.
    start = (-3.0, float(draw(st.integers(-6, 21))), zs)
    goal = (23.0, float(draw(st.integers(-6, 21))), zg)
    return Scene(prisms, start, goal, alpha, beta)


@st.composite
def crossings(draw):
    """Walls across the whole way (climb over them or not at all) and overhangs to fly under.

    Each wall spans every y the ends can have, so its low top must be climbed; an overhang
    (a prism from some altitude up) sits before or after it. The route must then change
    altitude in the middle more often than in :func:`scenes`.
    """
    prisms = []
    for _ in range(draw(st.integers(1, 3))):
        x = draw(st.integers(0, 18))
        top = draw(st.sampled_from([2.0, 4.0, 8.0]))
        prisms.append(Prism(shapely.box(x, -12, x + 1, 30), top=top))
    for _ in range(draw(st.integers(0, 2))):
        x = draw(st.integers(-6, 16))  # over the start's column at times
        y = draw(st.integers(-6, 16))
        bottom = draw(st.sampled_from([3.0, 6.0]))
        prisms.append(Prism(shapely.box(x, y, x + draw(st.integers(2, 6)), y + 6), bottom))
    alpha = draw(st.sampled_from([0.0, 0.5]))
    beta = draw(st.sampled_from([0.0, 0.5]))
    zs, zg = draw(st.sampled_from([0.0, 1.0])), draw(st.sampled_from([0.0, 1.0, 9.0]))
    start = (-3.0, float(draw(st.integers(-6, 21))), zs)
    goal = (23.0, float(draw(st.integers(-6, 21))), zg)
    return Scene(prisms, start, goal, alpha, beta)


def _u_shape(x, y, s):
    """A U open to +y: a 3s x 3s square without its upper middle third."""
    return shapely.Polygon([(x, y), (x + 3 * s, y), (x + 3 * s, y + 3 * s), (x + 2 * s, y + 3 * s),
                            (x + 2 * s, y + s), (x + s, y + s), (x + s, y + 3 * s),
                            (x, y + 3 * s)])


def _l_shape(x, y, s):
    return shapely.Polygon([(x, y), (x + 3 * s, y), (x + 3 * s, y + s), (x + s, y + s),
                            (x + s, y + 3 * s), (x, y + 3 * s)])


def _ring(x, y, s):
    """A 3s x 3s square with a hole of side 1.6 s in its middle."""
    outer = [(x, y), (x + 3 * s, y), (x + 3 * s, y + 3 * s), (x, y + 3 * s)]
    lo, hi = 0.7 * s, 2.3 * s
    hole = [(x + lo, y + lo), (x + lo, y + hi), (x + hi, y + hi), (x + hi, y + lo)]
    return shapely.Polygon(outer, [hole])


@st.composite
def shapes(draw):
    """A concave or holed footprint (U, L, ring) or a box, with an altitude band."""
    kind = draw(st.sampled_from([_u_shape, _l_shape, _ring, None]))
    s = draw(st.sampled_from([2.0, 3.0]))
    x = float(draw(st.integers(0, 20 - 3 * int(s))))
    y = float(draw(st.integers(-6, 12)))
    footprint = shapely.box(x, y, x + s, y + 2 * s) if kind is None else kind(x, y, s)
    bottom = draw(st.sampled_from([-math.inf, -math.inf, 0.0, 6.0]))
    top = draw(st.sampled_from([4.0, 8.0, 14.0, math.inf]).filter(lambda t: t > bottom))
    return Prism(footprint, bottom, top)


@st.composite
def shape_scenes(draw, max_prisms=3, alphas=(0.0, 0.5)):
    """Scenes of concave and holed footprints (see :func:`shapes`), ends left and right."""
    prisms = draw(st.lists(shapes(), min_size=1, max_size=max_prisms))
    alpha = draw(st.sampled_from(alphas))
    beta = draw(st.sampled_from([0.0, 0.5]))
    altitude = st.sampled_from([0.0, 0.0, 1.0, 5.0, 15.0])
    start = (-3.0, float(draw(st.integers(-6, 21))), draw(altitude))
    goal = (23.0, float(draw(st.integers(-6, 21))), draw(altitude))
    return Scene(prisms, start, goal, alpha, beta)
