"""Benchmarks that reproduce the paper's simulation (§IV) and extend it.

``paper``: the sweep behind Figs 7–9 (scenario JSONs + a CSV with provenance); ``figures``:
the figures, drawn from that CSV alone; ``scale``: query time against obstacle count and
area; ``cli``: the ``igpath bench`` subcommands.
"""

from .paper import EnvSpec, environment_specs, make_environment, run_paper

__all__ = ["EnvSpec", "environment_specs", "make_environment", "run_paper"]
