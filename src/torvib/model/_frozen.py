"""An immutable, hashable dict for the mappings inside frozen models and results.

A frozen dataclass that holds a plain dict is not frozen: ``model.shafts["input"] = ...``
would change it in place, and ``hash(model)`` fails. :class:`FrozenDict` is a ``dict``
(``json.dumps``, ``dict(...)``, ``{**d}``, ``isinstance(d, dict)`` work as before) whose
mutating methods raise ``TypeError``; it hashes by its items, so a model is hashable when its
values are. Models and results convert the plain dicts they are given in ``__post_init__``,
so building them from plain dicts keeps working.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, NoReturn, TypeVar

K = TypeVar("K")
V = TypeVar("V")


class FrozenDict(dict[K, V]):
    """A dict that cannot be changed after construction; hashable where its values are.

    Equal to any dict with the same items (order does not matter, as for dict); its hash is
    that of the frozenset of its items.
    """

    __slots__ = ("_hash",)

    def _immutable(self, *_args: Any, **_kwargs: Any) -> NoReturn:
        raise TypeError(f"{type(self).__name__} is immutable: build a new one (for a model, "
                        f"use torvib.with_values or dataclasses.replace)")

    __setitem__ = _immutable
    __delitem__ = _immutable
    __ior__ = _immutable
    clear = _immutable
    pop = _immutable
    popitem = _immutable
    setdefault = _immutable
    update = _immutable

    def __hash__(self) -> int:  # type: ignore[override]
        try:
            return self._hash
        except AttributeError:
            self._hash: int = hash(frozenset(self.items()))
            return self._hash

    def __reduce__(self) -> tuple[type, tuple[dict[K, V]]]:
        # pickle and copy rebuild it from a plain dict (their default would call __setitem__)
        return type(self), (dict(self),)

    def __copy__(self) -> FrozenDict[K, V]:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> FrozenDict[K, V]:
        import copy

        return type(self)({copy.deepcopy(k, memo): copy.deepcopy(v, memo)
                           for k, v in self.items()})

    def __repr__(self) -> str:
        return dict.__repr__(self)


def frozen(mapping: Mapping[K, V] | Iterable[tuple[K, V]] | None) -> FrozenDict[K, V]:
    """``mapping`` as a :class:`FrozenDict` (itself where it is one already)."""
    if isinstance(mapping, FrozenDict):
        return mapping
    return FrozenDict(mapping or {})


def freeze_arrays(obj: object, *names: str) -> None:
    """In a frozen dataclass's ``__post_init__``: make the named NumPy array fields read-only
    (``arr.flags.writeable = False``), so that a result cannot be changed behind the values
    derived from it. Arrays are not copied: the caller hands them over."""
    for name in names:
        value = getattr(obj, name)
        if hasattr(value, "flags"):
            value.flags.writeable = False


def freeze_fields(obj: object, *names: str) -> None:
    """In a frozen dataclass's ``__post_init__``: turn the named dict fields into
    :class:`FrozenDict` and list fields into tuples (in place, past the frozen guard)."""
    for name in names:
        value = getattr(obj, name)
        if isinstance(value, FrozenDict) or value is None:
            continue
        if isinstance(value, Mapping):
            object.__setattr__(obj, name, FrozenDict(value))
        elif isinstance(value, list):
            object.__setattr__(obj, name, tuple(value))
