"""Readers of robot description formats; each returns a :class:`~pinleg.model.Mechanism`."""
