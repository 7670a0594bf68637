"""One study per seed paper: figures and a findings table computed by code.

``STUDIES`` maps each study's name to its :class:`~pinleg.studies.base.Study`; the CLI
(``pinleg study``) and the report run them through that protocol only.
"""

from pinleg.studies import design000, seed000, seed001, seed002, seed003, seed004
from pinleg.studies.base import Animation, Study
from pinleg.studies.findings import Finding

#: Every study by name, in seed order.
STUDIES: dict[str, Study] = {
    s.name: s for s in (seed000.STUDY, seed001.STUDY, seed002.STUDY, seed003.STUDY,
                    seed004.STUDY, design000.STUDY)
}

__all__ = ["STUDIES", "Animation", "Finding", "Study"]
