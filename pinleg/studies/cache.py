"""A cache of study results, so an unchanged study is computed once.

An entry is keyed by the study's name, its settings (their ``repr``: every field), pinleg's
version and a hash of pinleg's own source and robot files (:func:`source_hash`): any edit to
the code or a robot makes a new key, so a cached result is always the one the current code
would compute. Entries are pickled results with the time their computation took; writes go
through a temporary file and a rename, so concurrent writers (the report's workers, pytest's
workers) never leave half an entry, and a computation holds a lock on its key, so a second
process asking for the same entry meanwhile (the docs build beside the tests, two reports)
waits for it instead of computing it again. Each study keeps one entry per mode (full,
quick): a new key replaces the old one.

The folder is ``$PINLEG_CACHE_DIR``, else ``$XDG_CACHE_HOME/pinleg``, else
``~/.cache/pinleg``. Removing it loses nothing but time.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import pickle
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pinleg._version import __version__
from pinleg.model.registry import ROBOTS_DIR, URDF_DIR
from pinleg.studies.base import Study

_PACKAGE = Path(__file__).resolve().parent.parent
#: Bumped when the entry format changes.
_FORMAT = 1


def default_folder() -> Path:
    """``$PINLEG_CACHE_DIR``, else ``$XDG_CACHE_HOME/pinleg``, else ``~/.cache/pinleg``."""
    if os.environ.get("PINLEG_CACHE_DIR"):
        return Path(os.environ["PINLEG_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "pinleg"


def _files(root: Path, suffixes: tuple[str, ...] | None) -> Iterator[Path]:
    if not root.is_dir():
        return
    for path in sorted(root.rglob("*")):
        if (
            path.is_file()
            and "__pycache__" not in path.parts
            and (suffixes is None or path.suffix in suffixes)
        ):
            yield path


@functools.cache
def source_hash() -> str:
    """A hash of pinleg's Python source and its robots' files (``robots/``, ``urdf/``)."""
    h = hashlib.sha256()
    for root, suffixes in (
        (_PACKAGE, (".py", ".toml", ".yaml", ".json")),
        (ROBOTS_DIR, None),
        (URDF_DIR, None),
    ):
        for path in _files(root, suffixes):
            h.update(str(path.relative_to(root)).encode())
            h.update(b"\0")
            h.update(path.read_bytes())
            h.update(b"\0")
    return h.hexdigest()


def _write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    A concurrent reader sees the old file or the new one, never half of one.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)


def _mode(quick: bool) -> str:
    return "quick" if quick else "full"


@dataclass(frozen=True)
class Entry:
    """A study's results as computed or as read from the cache.

    Attributes:
        results: What ``study.run`` returned.
        seconds: How long computing them took [s] (when read from the cache: the original
            computation's time).
        cached: Whether they were read from the cache.
    """

    results: Any
    seconds: float
    cached: bool


class ResultsCache:
    """Study results on disk, keyed by study, settings, version and source.

    Args:
        folder: Where entries live (default: :func:`default_folder`).
    """

    def __init__(self, folder: str | Path | None = None):
        self.folder = Path(folder) if folder is not None else default_folder()

    def key(self, study: Study, settings: Any) -> str:
        """The entry's key: a hash of the study's name, settings, version and source."""
        text = json.dumps([_FORMAT, study.name, repr(settings), __version__, source_hash()])
        return hashlib.sha256(text.encode()).hexdigest()[:24]

    def _path(self, study: Study, quick: bool, key: str) -> Path:
        return self.folder / "studies" / f"{study.name}-{_mode(quick)}-{key}.pkl"

    @contextlib.contextmanager
    def lock(self, study: Study, quick: bool, settings: Any) -> Iterator[None]:
        """Hold the entry's lock (an advisory ``flock``, released when the process ends).

        Best effort: where the folder cannot be written or the platform has no ``flock``,
        nothing is locked (two processes may then compute the same entry).
        """
        path = self._path(study, quick, self.key(study, settings)).with_suffix(".lock")
        try:
            import fcntl

            path.parent.mkdir(parents=True, exist_ok=True)
            f = path.open("a")
        except (ImportError, OSError):
            yield
            return
        with f:
            try:
                fcntl.flock(f, fcntl.LOCK_EX)
            except OSError:
                pass
            yield

    def load(self, study: Study, quick: bool, settings: Any) -> Entry | None:
        """The cached entry, or None (absent, or unreadable: then it is removed)."""
        path = self._path(study, quick, self.key(study, settings))
        try:
            with path.open("rb") as f:
                seconds, results = pickle.load(f)
        except FileNotFoundError:
            return None
        except Exception:  # a damaged or foreign file: recompute and replace it
            path.unlink(missing_ok=True)
            return None
        return Entry(results, float(seconds), True)

    def store(self, study: Study, quick: bool, settings: Any, results: Any, seconds: float) -> Path:
        """Keep ``results``; older entries of the same study and mode are removed."""
        path = self._path(study, quick, self.key(study, settings))
        _write_atomically(path, pickle.dumps((seconds, results), protocol=pickle.HIGHEST_PROTOCOL))
        for old in path.parent.glob(f"{study.name}-{_mode(quick)}-*.*"):
            if old.suffix in (".pkl", ".lock") and old.stem != path.stem:
                old.unlink(missing_ok=True)
        self.remember_time(study, quick, seconds)
        return path

    # the last run's time of each study, for the report's estimates (kept across keys)
    def _times_path(self) -> Path:
        return self.folder / "times.json"

    def last_time(self, study: Study, quick: bool) -> float | None:
        """The time the study's last computation took [s], or None."""
        try:
            times = json.loads(self._times_path().read_text())
        except (OSError, ValueError):
            return None
        value = times.get(f"{study.name}-{_mode(quick)}")
        return float(value) if isinstance(value, int | float) else None

    def remember_time(self, study: Study, quick: bool, seconds: float) -> None:
        """Record a computation's time (best effort: an unwritable folder loses only that)."""
        path = self._times_path()
        try:
            times = json.loads(path.read_text()) if path.exists() else {}
        except (OSError, ValueError):
            times = {}
        times[f"{study.name}-{_mode(quick)}"] = round(seconds, 3)
        try:
            _write_atomically(path, json.dumps(times, indent=1, sort_keys=True).encode())
        except OSError:
            pass


def compute(
    study: Study,
    quick: bool = False,
    processes: int | None = None,
    cache: ResultsCache | None = None,
    refresh: bool = False,
) -> Entry:
    """The study's results: read from ``cache`` when it holds them, else computed (and kept).

    Args:
        study: The study.
        quick: Its coarse settings.
        processes: Worker processes the study may start (None: its own choice).
        cache: Where results are kept (None: always compute, keep nothing).
        refresh: Compute even when the cache holds them (and replace the entry).
    """
    settings = study.make_settings(quick)
    if cache is None:
        start = time.perf_counter()
        results = study.run(settings, processes)
        return Entry(results, time.perf_counter() - start, False)
    with cache.lock(study, quick, settings):  # another process computing it: wait for it
        if not refresh:
            entry = cache.load(study, quick, settings)
            if entry is not None:
                return entry
        start = time.perf_counter()
        results = study.run(settings, processes)
        seconds = time.perf_counter() - start
        try:
            cache.store(study, quick, settings, results, seconds)
        except (OSError, pickle.PicklingError, TypeError, AttributeError):
            cache.remember_time(study, quick, seconds)  # results that do not pickle: no entry
    return Entry(results, seconds, False)
