"""Objects derived once from a mechanism or a Pinocchio model, and freed with it.

Solvers, thread pools and index tables are kept with what they were computed from rather
than in module-level dictionaries keyed by ``id()``: a design sweep that loads thousands of
mechanisms does not keep them all alive, and a new object never inherits a dead one's
entries.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Hashable
from typing import TypeVar

import pinocchio as pin

T = TypeVar("T")

_STORE = "_derived"
_PER_MODEL: weakref.WeakKeyDictionary[pin.Model, dict] = weakref.WeakKeyDictionary()


def _get(store: dict, key: Hashable, make: Callable[[], T]) -> T:
    try:
        return store[key]
    except KeyError:
        value = store[key] = make()
        return value


def derived(owner: object, key: Hashable, make: Callable[[], T]) -> T:
    """``make()`` computed once for ``owner`` (a mechanism) and stored in it."""
    return _get(vars(owner).setdefault(_STORE, {}), key, make)


def per_model(model: pin.Model, key: Hashable, make: Callable[[], T]) -> T:
    """``make()`` computed once per live Pinocchio model.

    The value must not refer to the model, or the entry would keep the model alive.
    """
    store = _PER_MODEL.get(model)
    if store is None:
        store = _PER_MODEL[model] = {}
    return _get(store, key, make)
