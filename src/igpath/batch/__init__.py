"""Batch planning: many queries on every core, or on a Dask cluster.

``plan_many`` yields a row per query as it finishes; ``plan_to_file`` streams the rows to a
``.csv``, ``.parquet`` or ``.geojson`` results file (``igpath batch`` on the command line).
"""

from .queries import Query, QueryFile, QueryList, read_queries
from .results import read_results
from .rows import ROW_COLUMNS, ROW_STATUSES, BatchRow
from .runner import BatchSummary, plan_many, plan_to_file

__all__ = [
    "plan_many",
    "plan_to_file",
    "BatchSummary",
    "BatchRow",
    "Query",
    "QueryFile",
    "QueryList",
    "read_queries",
    "read_results",
    "ROW_COLUMNS",
    "ROW_STATUSES",
]
