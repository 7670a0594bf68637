"""One study per seed paper: figures and a findings table computed by code.

``STUDIES`` maps each study's name to its :class:`~pinleg.studies.base.Study`; the CLI
(``pinleg study``) and the report run them through that protocol only.
"""

from typing import Any

from pinleg._api import keyword_only
from pinleg._optional import require_installed
from pinleg.exceptions import UnknownName

# what the studies compute with and draw with: pip install "pinleg[studies]"
require_installed(
    ("matplotlib", "tqdm", "cyipopt", "pymoo", "meshcat"), "The studies (pinleg.studies)"
)

from pinleg.studies import design000, design001, seed000, seed001, seed002, seed003, seed004  # noqa: E402 (after the extras' check)
from pinleg.studies.base import Animation, Study  # noqa: E402 (after the extras' check)
from pinleg.studies.cache import ResultsCache, compute  # noqa: E402 (after the extras' check)
from pinleg.studies.findings import Finding  # noqa: E402 (after the extras' check)

#: Every study by name, in seed order.
STUDIES: dict[str, Study] = {
    s.name: s
    for s in (
        seed000.STUDY,
        seed001.STUDY,
        seed002.STUDY,
        seed003.STUDY,
        seed004.STUDY,
        design000.STUDY,
        design001.STUDY,
    )
}


@keyword_only
def results(
    name: str, *, quick: bool = False, cache: bool = True, processes: int | None = None
) -> Any:
    """A registered study's results, from the results cache when it holds them.

    ``pinleg.studies.results("seed000", quick=True)`` is what ``pinleg study seed000
    --quick`` computes; a second call (in any process) reads it back.

    Args:
        name: The study (a key of :data:`pinleg.studies.STUDIES`).
        quick: Its coarse settings.
        cache: Read and keep results in the cache (False: compute, keep nothing).
        processes: Worker processes the study may start (None: its own choice).

    Raises:
        UnknownName: No such study.
    """
    if name not in STUDIES:
        raise UnknownName("study", name, STUDIES)
    return compute(STUDIES[name], quick, processes, ResultsCache() if cache else None).results


__all__ = ["STUDIES", "Animation", "Finding", "ResultsCache", "Study", "results"]
