"""yade-batch jobs: whether this process is one, its table line as option defaults (SI
units), the line's description. Outside a batch every function returns "nothing"
({}, "", set()) without importing YADE."""

from __future__ import annotations

import os

__all__ = ["in_batch", "description", "table_columns", "table_defaults"]


def in_batch() -> bool:
    """True in a job started by yade-batch (YADE_BATCH is set)."""
    return bool(os.environ.get("YADE_BATCH"))


def _tag(name: str) -> str | None:
    """One of the scene's tags (yade-batch puts the job's description and parameters
    there), or None."""
    try:
        from yade import O

        return str(O.tags[name]) if name in O.tags.keys() else None
    except Exception:  # noqa: BLE001 - no YADE or no such tag: nothing
        return None


def description() -> str:
    """The description of this job's table line, made safe for a folder name (letters,
    digits and ``-_.=,``; anything else becomes ``_``); "" outside a batch or without
    one."""
    if not in_batch():
        return ""
    desc = _tag("description") or ""
    return "".join(c if c.isalnum() or c in "-_.=," else "_" for c in desc)


def table_columns() -> set:
    """The column names of this job's table line (empty outside a batch)."""
    if not in_batch():
        return set()
    params = _tag("params") or ""
    return {kv.split("=", 1)[0] for kv in params.split(",") if "=" in kv}


def table_defaults(defaults: dict, lengths=(), *, unknown_ok: bool = True) -> dict:
    """Option defaults from the job's table line (``yade.params.table``), in SI units.

    Under yade-batch the line is read with ``utils.readParamsFromTable`` the first time
    (columns: option names with underscores; the options named in ``lengths`` are in mm
    there, as on the command line, and come back in metres). ``defaults`` (SI) are the
    run's options; ``unknown_ok`` lets the table hold other columns. Returns the
    options the table holds, {} outside a batch or outside YADE."""
    try:
        from yade import params, utils
    except ImportError:
        return {}
    if in_batch() and not hasattr(params, "table"):
        base = {k: (v * 1e3 if k in lengths else v) for k, v in defaults.items() if v is not None}
        if unknown_ok:
            utils.readParamsFromTable(noTableOk=True, unknownOk=True, **base)
        else:
            utils.readParamsFromTable(noTableOk=True, **base)
    table = getattr(params, "table", None)
    if table is None:
        return {}
    out = {}
    for key in defaults:
        if hasattr(table, key):
            v = getattr(table, key)
            out[key] = v * 1e-3 if key in lengths and v is not None else v
    return out
