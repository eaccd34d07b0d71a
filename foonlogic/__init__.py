"""foonlogic: a logical knowledge base for robot task planning built on FOON.

The knowledge lives in SWI-Prolog (``kb/``); this package loads and
merges FOON files, retrieves task trees, plans with human–robot
collaboration, executes plans with rerun recordings, and analyses the
network.  Start with :class:`foonlogic.kb.KnowledgeBase`.
"""

from .errors import FoonError, FoonPathError, FoonSyntaxError, UnknownLabelError
from .kb import KnowledgeBase
from .model import Node, State, Stats, Step, TaskTree, Unit

__all__ = [
    "KnowledgeBase",
    "Node",
    "State",
    "Unit",
    "Stats",
    "Step",
    "TaskTree",
    "FoonError",
    "FoonSyntaxError",
    "FoonPathError",
    "UnknownLabelError",
]

__version__ = "0.1.0"
