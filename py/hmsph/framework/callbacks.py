"""The callbacks that YADE's PyRunner engines call, by name.

A PyRunner runs a string of Python; :func:`register` files a callable under a name and
returns the string that calls it, so the engine list holds no reference to the
object::

    runner = PyRunner(command=callbacks.register("sphRunControl", controller), iterPeriod=1)

Registering another callable under the same name replaces the first (a new scene of
the same kind); :func:`unregister` (or leaving a :func:`registered` block) removes it,
after which the PyRunner's command does nothing.
"""

from __future__ import annotations

from contextlib import contextmanager

__all__ = ["register", "unregister", "registered", "call", "command", "active"]

_REGISTRY: dict = {}


def command(name: str) -> str:
    """The PyRunner command string that calls the callback ``name``."""
    return f"__import__('hmsph.framework.callbacks', fromlist=['call']).call({name!r})"


def register(name: str, callback) -> str:
    """File ``callback`` (a callable without arguments) under ``name``; returns
    :func:`command` (name)."""
    if not callable(callback):
        raise ValueError(f"callback must be callable, got {callback!r}")
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    _REGISTRY[name] = callback
    return command(name)


def unregister(name: str) -> None:
    """Remove the callback ``name`` (nothing if there is none)."""
    _REGISTRY.pop(name, None)


def active(name: str):
    """The callback registered under ``name``, or None."""
    return _REGISTRY.get(name)


def call(name: str) -> None:
    """Call the callback ``name`` if one is registered (the PyRunner's command)."""
    callback = _REGISTRY.get(name)
    if callback is not None:
        callback()


@contextmanager
def registered(name: str, callback):
    """``with registered(name, cb) as cmd:`` -- ``cb`` is registered inside the block
    (``cmd`` is its command string) and removed when the block ends."""
    cmd = register(name, callback)
    try:
        yield cmd
    finally:
        if _REGISTRY.get(name) is callback:
            del _REGISTRY[name]
