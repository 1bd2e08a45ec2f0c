"""The contract suite's independent checks: :mod:`igpath.bench.oracle` (shared with the soak)."""

from igpath.bench.oracle import (  # noqa: F401 - re-exported for the contract tests
    Reference,
    VisibilityOracle,
    check_path,
    path_exists,
    rejection_is_justified,
    shortest_free_length,
    tolerance,
)
