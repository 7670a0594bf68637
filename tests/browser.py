"""Headless Chromium for the tests: load a page, return its screenshot and console messages."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--enable-logging=stderr",
    "--v=0",
    "--window-size=900,650",
    "--virtual-time-budget=5000",
]


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def render(page: Path) -> tuple[np.ndarray, list[str]]:
    """Screenshot (RGB float array) and the page's console messages."""
    import matplotlib.image

    exe = chromium()
    assert exe is not None
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "shot.png"
        proc = subprocess.run(
            [
                exe,
                *FLAGS,
                f"--user-data-dir={tmp}/profile",
                f"--screenshot={shot}",
                page.resolve().as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert proc.returncode == 0, proc.stderr[-2000:]
        image = matplotlib.image.imread(shot)[..., :3]
    console = [line for line in proc.stderr.splitlines() if "CONSOLE" in line]
    return image, console


def page_errors(console: list[str]) -> list[str]:
    """Console messages that are errors of the page (not the software renderer's notices)."""
    return [
        line
        for line in console
        if ("Uncaught" in line or "Error" in line or "error" in line)
        and "GL Driver Message" not in line
    ]
