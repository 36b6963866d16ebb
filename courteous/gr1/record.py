"""Bases for the value types of `courteous.gr1`: records with equality, hash and repr.

`Frozen` is an immutable record whose fields are the ``__slots__`` of its classes: equal
(and hashed) by class and field values, shown as ``Name(field=value, ...)``, pickled and
copied by its fields; assigning a field raises AttributeError. `Record` is the mutable
counterpart, its fields named by ``_fields``: equal by class and field values, unhashable.
``replace(**changes)`` copies either with some fields changed. Subclasses write their own
``__init__``, taking the fields as keywords (a Frozen one sets them with
``object.__setattr__``).

They stand in for `dataclasses`, which compiles every generated method at class creation:
about 1 ms CPU per class, 0.025 s for the classes one synthesis command loads, more than
the solve of a small spec.
"""

from __future__ import annotations

from typing import Any, ClassVar


def _show(obj: object, names: tuple[str, ...]) -> str:
    return f"{type(obj).__name__}({', '.join(f'{n}={getattr(obj, n)!r}' for n in names)})"


class Frozen:
    """Immutable record: fields are the ``__slots__`` of its classes (see module docstring)."""

    __slots__ = ()
    #: the field names: the ``__slots__`` of the class and its bases, bases first
    _names: ClassVar[tuple[str, ...]] = ()

    def __init_subclass__(cls, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        cls._names = tuple(n for k in reversed(cls.__mro__)
                           for n in k.__dict__.get("__slots__", ()))

    def _values(self) -> tuple:
        return tuple([getattr(self, n) for n in self._names])

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._values() == other._values()  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash(self._values())

    def __repr__(self) -> str:
        return _show(self, self._names)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"cannot assign to field {name!r}: a {type(self).__name__} "
                             "is immutable")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"cannot delete field {name!r}: a {type(self).__name__} "
                             "is immutable")

    def __reduce__(self) -> tuple[type, tuple]:
        return (self.__class__, self._values())

    def replace(self, **changes: Any) -> Any:
        """Return a copy with the fields in `changes` replaced (as `dataclasses.replace`)."""
        return self.__class__(**{**dict(zip(self._names, self._values(), strict=True)),
                                 **changes})


class Record:
    """Mutable record: fields named by the subclass's ``_fields`` (see module docstring)."""

    _fields: ClassVar[tuple[str, ...]] = ()
    __hash__ = None  # type: ignore[assignment]  # mutable: not hashable

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return all(getattr(self, n) == getattr(other, n) for n in self._fields)

    def __repr__(self) -> str:
        return _show(self, self._fields)

    def replace(self, **changes: Any) -> Any:
        """Return a shallow copy with the fields in `changes` replaced (as
        `dataclasses.replace`)."""
        return self.__class__(**{**{n: getattr(self, n) for n in self._fields}, **changes})

