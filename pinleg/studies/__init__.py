"""One study per seed paper: figures and a findings table computed by code."""

STUDIES = {
    "seed000": "pinleg.studies.seed000",
    "seed001": "pinleg.studies.seed001",
    "seed002": "pinleg.studies.seed002",
}
