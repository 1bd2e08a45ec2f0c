"""Benchmarks that reproduce the paper's simulation (§IV) and extend it.

``paper``: the sweep behind Figs 7–9 (scenario JSONs + a CSV with provenance); ``figures``:
the figures, drawn from that CSV alone; ``scale``: query time against obstacle count and
area. Judged benchmarks, each exiting 1 when it misses its bar: ``igp`` (time, SUCCESS and
ratio to the optimum on the paper's maps), ``exact`` (the visibility graph against other
exact planners), ``fairness`` (grid A* against ``pathfinding``), ``soak`` (every answer of
every method checked), ``large`` (up to 10,000 obstacles), ``geo`` (lon/lat zone fields).
Shared: ``records`` (provenance, CSV, timing), ``report`` (bars, the JSON record and the
Markdown summary), ``oracle`` (checks independent of igpath's own); ``cli``: the
``igpath bench`` subcommands.
"""

from .paper import EnvSpec, environment_specs, make_environment, run_paper

__all__ = ["EnvSpec", "environment_specs", "make_environment", "run_paper"]
