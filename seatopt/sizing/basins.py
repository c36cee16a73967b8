"""Distinct basins of the screened designs: the starts of the local solves.

The best screened design starts the first local solve; each further start is the best
design farther than :data:`SEPARATION` (in the scaled box, largest coordinate) from every
start taken, so that the starts lie in different regions of the box rather than at
neighbouring samples of one basin.  Feasible designs rank first (by objective), then the
least violating.
"""

from __future__ import annotations

import numpy as np

from .exact import Row

__all__ = ["basins", "SEPARATION"]

SEPARATION = 0.15


def basins(rows: list[Row], count: int) -> list[Row]:
    """Up to ``count`` starts from ranked rows (best first), pairwise at least
    :data:`SEPARATION` apart.

    Parameters
    ----------
    rows : list of Row
        Designs ranked best first.
    count : int
        Starts wanted at most.

    Returns
    -------
    list of Row
        The starts, best first: each the best row at least :data:`SEPARATION` (largest
        scaled coordinate) from every start before it.
    """
    out: list[Row] = []
    for row in rows:
        if len(out) >= count:
            break
        if all(np.max(np.abs(row.s - o.s)) >= SEPARATION for o in out):
            out.append(row)
    return out
