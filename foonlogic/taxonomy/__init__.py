"""The motion taxonomy of chapter 4: motion codes, distances, codes from data.

- :mod:`.codes`: the tables (from Prolog), :func:`decode` and :func:`encode`;
- :mod:`.distance`: Hamming and weighted distances, :func:`nearest`;
- :mod:`.aliases`: Table 3.2's alias classes and FOON labels' codes;
- :mod:`.demonstration`: trajectory bits from positions and orientations;
- :mod:`.embedding`: a 2D map of all motions (t-SNE or MDS) and its plot.
"""

from .aliases import (
    TaxonCode,
    alias_classes,
    alias_motions,
    all_alias_classes,
    motion_code,
    motion_codes,
)
from .codes import (
    Correction,
    Layout,
    MotionEntry,
    Taxonomy,
    decode,
    encode,
    load_layout,
    load_taxonomy,
)
from .demonstration import (
    TrajectoryEstimate,
    estimate_prismatic,
    estimate_recurrence,
    estimate_revolute,
    estimate_trajectory,
)
from .distance import METRICS, Neighbour, distance, distance_matrix, nearest
from .embedding import Embedding, embed_motions, plot_embedding

__all__ = [
    "Correction",
    "Layout",
    "MotionEntry",
    "Taxonomy",
    "decode",
    "encode",
    "load_layout",
    "load_taxonomy",
    "METRICS",
    "Neighbour",
    "distance",
    "distance_matrix",
    "nearest",
    "TaxonCode",
    "alias_classes",
    "alias_motions",
    "all_alias_classes",
    "motion_code",
    "motion_codes",
    "TrajectoryEstimate",
    "estimate_prismatic",
    "estimate_revolute",
    "estimate_recurrence",
    "estimate_trajectory",
    "Embedding",
    "embed_motions",
    "plot_embedding",
]
