"""The run store: one JSON file per run, ``DIR/runs/<run_id>.json``, written atomically.

A run is keyed by :meth:`RunConfig.run_id` (a hash of its full input and the engine version), so a run already in the
store is never computed again and a run can never be stored twice. Each file is written to a temporary name in the
same directory, flushed and fsync'ed, then moved over its final name with :func:`os.replace` (atomic on POSIX and
Windows): a campaign killed at any moment leaves either the whole record or none of it, never half of one.

A record is used only if it can be verified (:meth:`RunStore.check`): it parses as JSON, is an object with the
schema's fields and types, its ``run_id`` is its file's name, and its ``config``, validated again as a
:class:`~trackdamage.config.RunConfig`, hashes with its ``engine_version`` (:meth:`RunConfig.run_id`) to that name.
Anything else (``null``, ``[]``, wrong types, another run's record copied over, truncated, binary, not UTF-8) counts
as absent, so it is computed again; a campaign run (which holds the folder's lock) moves the bad file to
``DIR/quarantine/<name>.<UTC time>-<n>`` with a sidecar ``<that>.reason.json`` saying why (:meth:`RunStore.quarantine`).

A write that fails (e.g. ``ENOSPC``, no space left on device) removes its temporary file and raises
:class:`StoreError` naming the file; the records written before it are untouched.

A record is plain JSON::

    {"schema": 1, "run_id": "...", "engine_version": "...", "status": "done" | "failed",
     "config": {RunConfig fields}, "point": {design axes}, "role": "design" | "baseline",
     "summary": {run_summary keys} | null, "error": null | "SimulationError: ...", "wall_s": 1.23,
     "host": "...", "pid": 123}
"""

from __future__ import annotations

import errno
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any, Iterator

from ..errors import InputError, TrackdamageError

SCHEMA = 1
STATUSES = ("done", "failed")
#: the required fields of a record and their JSON types (``None`` allowed where listed)
RECORD_FIELDS: dict[str, tuple[type, ...]] = {
    "schema": (int,),
    "run_id": (str,),
    "engine_version": (str,),
    "status": (str,),
    "config": (dict,),
}
#: optional fields and their JSON types, checked when present
RECORD_OPTIONAL: dict[str, tuple[type, ...]] = {
    "summary": (dict, type(None)),
    "error": (str, type(None)),
    "point": (dict,),
    "role": (str,),
    "wall_s": (int, float, type(None)),
}
QUARANTINE = "quarantine"


class StoreError(TrackdamageError, OSError):
    """A campaign file could not be written (disk full, read-only, no permission); the message names the file.

    Parameters
    ----------
    message : str
        The message, naming the file.
    code : int, optional
        The ``errno`` of the underlying OSError.
    """

    def __init__(self, message: str, code: int | None = None):
        super().__init__(message)
        self.errno = code


def describe_os_error(exc: OSError) -> str:
    """``exc``'s reason in words, e.g. "no space left on device" for ENOSPC.

    Parameters
    ----------
    exc : OSError
        The error.

    Returns
    -------
    str
    """
    text = exc.strerror or (errno.errorcode.get(exc.errno or 0) if exc.errno else None) or str(exc) or type(exc).__name__
    return text[0].lower() + text[1:] if text else text


def write_json_atomic(path: str | Path, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` atomically (temporary file, fsync, os.replace, fsync of the directory).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    data : object
        JSON-serialisable data.
    """
    path = Path(path)
    payload = (json.dumps(data, indent=1, sort_keys=True, allow_nan=True) + "\n").encode("utf-8")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise StoreError(f"cannot write {path}: {describe_os_error(exc)}", exc.errno) from None
    try:
        try:
            view = memoryview(payload)
            while view:  # os.write may write less than asked
                n = os.write(fd, view)
                view = view[n:]
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError) and not isinstance(exc, StoreError):
            raise StoreError(f"cannot write {path}: {describe_os_error(exc)}", exc.errno) from None
        raise
    _fsync_dir(path.parent)


def _fsync_dir(directory: Path) -> None:
    try:
        dfd = os.open(directory, os.O_RDONLY)
    except OSError:  # e.g. Windows: directories cannot be opened
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)




def read_json_file(path: Path) -> tuple[Any, str | None]:
    """``(data, None)`` for a file that is UTF-8 JSON, else ``(None, why)`` (missing files: ``(None, "missing")``).

    Parameters
    ----------
    path : pathlib.Path
        The file.

    Returns
    -------
    tuple
    """
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None, "missing"
    except OSError as exc:
        return None, f"cannot be read: {describe_os_error(exc)}"
    if not raw.strip():
        return None, "empty file"
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        return None, f"not UTF-8 text (byte {exc.start}: {raw[exc.start:exc.start + 1]!r})"
    try:
        return json.loads(text), None
    except json.JSONDecodeError as exc:
        return None, f"not valid JSON (truncated or edited?): {exc.msg} (line {exc.lineno}, column {exc.colno})"
    except RecursionError:
        return None, "not valid JSON: nested too deeply"


def check_fields(data: Any, required: dict[str, tuple[type, ...]], optional: dict[str, tuple[type, ...]]) -> str | None:
    """Why ``data`` is not an object with these fields of these JSON types, or None if it is.

    Parameters
    ----------
    data : object
        Parsed JSON.
    required : dict
        Field name -> allowed types.
    optional : dict
        Field name -> allowed types.

    Returns
    -------
    str or None
    """
    if not isinstance(data, dict):
        return f"is {_json_type(data)}, not a JSON object"
    for key, types in required.items():
        if key not in data:
            return f"has no {key!r}"
    for key, types in {**required, **optional}.items():
        if key in data and not _is_a(data[key], types):
            return f"{key!r} is {_json_type(data[key])}, expected {' or '.join(_type_name(t) for t in types)}"
    return None


def _is_a(value: Any, types: tuple[type, ...]) -> bool:
    if isinstance(value, bool):  # JSON true/false is not a number
        return bool in types
    return isinstance(value, types)


def _type_name(t: type) -> str:
    return {dict: "an object", list: "a list", str: "a string", int: "an integer", float: "a number",
            bool: "true/false", type(None): "null"}.get(t, t.__name__)


def _json_type(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true/false"
    return _type_name(type(value))


def config_hash_error(config: dict[str, Any], engine_version: str, key: str) -> str | None:
    """Why ``config`` (validated as a RunConfig) with ``engine_version`` does not hash to the run id ``key``.

    Parameters
    ----------
    config : dict
        A run configuration.
    engine_version : str
        Version string of the engine (part of every run id).
    key : str
        The run id it should hash to.

    Returns
    -------
    str or None
    """
    from ..config import RunConfig

    try:
        rc = RunConfig.from_dict(dict(config))
    except (InputError, ValueError, TypeError) as exc:
        return f"its config is not a valid run configuration: {exc}"
    rid = rc.run_id(engine_version)
    if rid != key:
        return f"its config and engine version {engine_version!r} hash to {rid}, not to {key}"
    return None


def check_record(data: Any, key: str) -> str | None:
    """Why ``data`` is not a valid record of the run ``key`` (see the module docstring), or None if it is.

    Parameters
    ----------
    data : object
        Parsed record.
    key : str
        The run id of the record's file.

    Returns
    -------
    str or None
    """
    why = check_fields(data, RECORD_FIELDS, RECORD_OPTIONAL)
    if why is not None:
        return why
    if data["schema"] != SCHEMA:
        return f"schema {data['schema']!r} is not {SCHEMA}"
    if data["run_id"] != key:
        return f"its run_id {data['run_id']!r} is not its file's name {key!r} (another run's record?)"
    if data["status"] not in STATUSES:
        return f"status {data['status']!r} is not one of {', '.join(STATUSES)}"
    if data["status"] == "done" and not isinstance(data.get("summary"), dict):
        return "status done without a summary"
    return config_hash_error(data["config"], data["engine_version"], key)


def move_to_quarantine(path: Path, root: Path, reason: str) -> Path | None:
    """Move ``path`` to ``root/quarantine/<name>.<UTC time>-<n>`` with ``<that>.reason.json``; None if it is gone.

    Nothing is deleted: the file is renamed (same file system), and the sidecar records where it was and why.

    Parameters
    ----------
    path : pathlib.Path
        The file to move.
    root : pathlib.Path
        The campaign folder.
    reason : str
        Why, recorded in the sidecar.

    Returns
    -------
    pathlib.Path or None
    """
    qdir = root / QUARANTINE
    qdir.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    n = 0
    while True:
        dest = qdir / f"{path.name}.{stamp}-{n}"
        if not dest.exists() and not Path(f"{dest}.reason.json").exists():
            break
        n += 1
    try:
        os.replace(path, dest)
    except FileNotFoundError:
        return None
    try:
        rel = str(path.relative_to(root))
    except ValueError:
        rel = str(path)
    write_json_atomic(Path(f"{dest}.reason.json"), {
        "file": rel, "quarantined": dest.name, "reason": reason,
        "time_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    })
    return dest


def quarantined(root: str | Path) -> list[dict[str, Any]]:
    """The files kept aside in ``root/quarantine`` with where they came from and why (oldest first).

    Parameters
    ----------
    root : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    list of dict
    """
    qdir = Path(root) / QUARANTINE
    out = []
    if not qdir.is_dir():
        return out
    for side in sorted(qdir.glob("*.reason.json")):
        data, why = read_json_file(side)
        if not isinstance(data, dict):
            data = {"reason": f"(reason file unreadable: {why or 'not an object'})"}
        name = side.name[: -len(".reason.json")]
        out.append({"file": str(data.get("file", "?")), "quarantined": f"{QUARANTINE}/{name}",
                    "reason": str(data.get("reason", "?")), "time_utc": data.get("time_utc")})
    return out


class RunStore:
    """The run records of one campaign directory ``DIR`` (records live in ``DIR/runs``).

    ``quarantine=True`` (what a campaign run uses, holding the folder's lock) moves a record that fails verification
    to ``DIR/quarantine``; otherwise (status, report: read only) such a record is only counted as absent and listed
    in :attr:`invalid`.

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder ``DIR``.
    quarantine : bool, optional
        Move records that fail verification to ``DIR/quarantine``.
    """

    def __init__(self, directory: str | Path, *, quarantine: bool = False):
        self.root = Path(directory)
        self.runs_dir = self.root / "runs"
        self.quarantine_bad = quarantine
        self.invalid: dict[str, str] = {}  # run id -> why its record was not used (read-only stores)
        self.moved: dict[str, str] = {}  # run id -> why its record was moved to quarantine by this store

    def create(self) -> "RunStore":
        try:
            self.runs_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"cannot create {self.runs_dir}: {describe_os_error(exc)}", exc.errno) from None
        return self

    def path(self, run_id: str) -> Path:
        """The file of run ``run_id``.

        Parameters
        ----------
        run_id : str
            The run id (hash of the run's configuration and the engine version).

        Returns
        -------
        pathlib.Path
        """
        return self.runs_dir / f"{run_id}.json"

    def has(self, run_id: str) -> bool:
        """Whether a file exists under this run id (verified or not: see :meth:`read`).

        Parameters
        ----------
        run_id : str
            The run id (hash of the run's configuration and the engine version).

        Returns
        -------
        bool
        """
        return self.path(run_id).is_file()

    def write(self, record: dict[str, Any]) -> Path:
        """Store one record (atomically). The record must carry ``run_id`` and a ``status`` of done/failed.

        Parameters
        ----------
        record : dict
            The run record (``run_id``, ``status``, ...).

        Returns
        -------
        pathlib.Path
        """
        rid = record.get("run_id")
        if not isinstance(rid, str) or not rid:
            raise InputError(f"run record without a run_id: {record!r:.200}")
        if record.get("status") not in STATUSES:
            raise InputError(f"run record {rid}: status must be one of {STATUSES}, got {record.get('status')!r}")
        p = self.path(rid)
        write_json_atomic(p, record)
        self.invalid.pop(rid, None)
        return p

    def check(self, run_id: str) -> tuple[dict[str, Any] | None, str | None]:
        """``(record, None)`` for a verified record, ``(None, None)`` if there is none, ``(None, why)`` if the file
        there fails verification (:func:`check_record`).

        Parameters
        ----------
        run_id : str
            The run id (hash of the run's configuration and the engine version).

        Returns
        -------
        tuple
        """
        p = self.path(run_id)
        data, why = read_json_file(p)
        if why == "missing":
            return None, None
        if why is None:
            why = check_record(data, run_id)
        if why is None:
            return data, None
        return None, why

    def read(self, run_id: str) -> dict[str, Any] | None:
        """The verified record of ``run_id``, or None: a file that fails verification counts as absent (and is moved
        to quarantine if this store was opened with ``quarantine=True``).

        Parameters
        ----------
        run_id : str
            The run id (hash of the run's configuration and the engine version).

        Returns
        -------
        dict or None
        """
        rec, why = self.check(run_id)
        if why is not None:
            self.invalid[run_id] = why
            if self.quarantine_bad and move_to_quarantine(self.path(run_id), self.root, why) is not None:
                self.moved[run_id] = why
        return rec

    def ids(self) -> set[str]:
        """Ids of the stored runs (done or failed; files not yet verified)."""
        if not self.runs_dir.is_dir():
            return set()
        return {p.stem for p in self.runs_dir.glob("*.json") if not p.name.startswith(".")}

    def records(self) -> Iterator[dict[str, Any]]:
        for rid in sorted(self.ids()):
            rec = self.read(rid)
            if rec is not None:
                yield rec

    def remove(self, run_id: str) -> None:
        """Delete the record of ``run_id`` if there is one.

        Parameters
        ----------
        run_id : str
            The run id (hash of the run's configuration and the engine version).
        """
        try:
            self.path(run_id).unlink()
        except FileNotFoundError:
            pass

    def clean_temporaries(self) -> int:
        """Delete temporary files left by a process killed while writing; returns how many."""
        n = 0
        if self.runs_dir.is_dir():
            for p in self.runs_dir.glob(".*.tmp"):
                try:
                    p.unlink()
                    n += 1
                except FileNotFoundError:
                    pass
        return n
