"""Network analysis of a FOON (chapter 3 of the dissertation).

- :mod:`.projection`: the one-mode projection of objects at a level;
- :mod:`.centrality`: degree, Katz and eigenvector centrality;
- :mod:`.frequency`: motion, object and state frequencies;
- :mod:`.plots`: the PNG figures (top objects, top motions).

The graph data come from the Prolog KB (``kb/analysis/network.pl``); the numbers
are computed here with numpy.
"""

from .centrality import (
    KATZ_FRACTION,
    CentralityReport,
    ObjectCentrality,
    centrality,
    centrality_of,
    eigenvector_centrality,
    eigenvector_status,
    in_degree,
    katz_alpha,
    katz_centrality,
    out_degree,
    spectral_radius,
    strongly_connected_components,
)
from .frequency import (
    Frequency,
    MotionCount,
    ObjectCount,
    StateCount,
    motion_frequency,
    object_frequency,
    state_frequency,
)
from .projection import Projection, projection

__all__ = [
    "Projection",
    "projection",
    "KATZ_FRACTION",
    "CentralityReport",
    "ObjectCentrality",
    "centrality",
    "centrality_of",
    "eigenvector_centrality",
    "eigenvector_status",
    "in_degree",
    "katz_alpha",
    "katz_centrality",
    "out_degree",
    "spectral_radius",
    "strongly_connected_components",
    "Frequency",
    "MotionCount",
    "ObjectCount",
    "StateCount",
    "motion_frequency",
    "object_frequency",
    "state_frequency",
]
