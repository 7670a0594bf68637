"""The application layer: the ``pinleg`` command, the report and the demo table."""
