"""Meshcat previews of closed-chain mechanisms: live viewer, animations, static HTML."""

from pinleg.viz.viewer import Viewer

__all__ = ["Viewer"]
