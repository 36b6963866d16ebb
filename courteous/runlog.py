"""Run log: the files of one co-simulation run in ``runs/<id>/`` (layout in INTERFACES.md).

- ``events.jsonl``: one JSON object per line, ``{"t": [s], "car": id, "type": ..., ...}``,
  written and flushed as each event happens.
- ``trajectories.npz``: columnar arrays over (step, car) rows: t, car (index into
  ``car_ids``), x, y, theta [rad], v [m/s], phi [rad], signal_l, signal_r, stop, policy
  (index into ``policy_ids``, -1 for none). While the run is going, rows are buffered and
  written every `chunk_rows` rows as ``traj_chunks/chunk_NNNNN.npz`` (each written to a
  temporary name and renamed, so a chunk on disk is always whole), beside ``traj_ids.json``
  (ids so far). `close` merges the chunks into ``trajectories.npz`` and removes them.
- ``summary.json``: per-car and per-run figures, written by `close`.

A run killed mid-way loses only the rows buffered since the last chunk; `read_events`
skips a torn last line and `read_trajectories` merges whatever chunks exist.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

COLUMNS = ("t", "car", "x", "y", "theta", "v", "phi", "signal_l", "signal_r", "stop", "policy")
_DTYPES = {"t": np.float64, "car": np.int32, "x": np.float64, "y": np.float64,
           "theta": np.float64, "v": np.float32, "phi": np.float32, "signal_l": np.bool_,
           "signal_r": np.bool_, "stop": np.bool_, "policy": np.int32}


def _jsonable(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (set, frozenset, tuple)):
        return list(o)
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


def _event_dict(t: float, car: str, type: str, fields: Mapping) -> dict:
    """Return one event as its line's dict: time [s] (rounded to 1 µs), car, type, fields."""
    return {"t": round(float(t), 6), "car": car, "type": type, **fields}


def _atomic_write_bytes(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


class RunLog:
    """Write the outputs of one run into `run_dir` (created; see module docstring). A
    folder that already holds a run's log files gets a new log: its events, trajectory
    chunks, trajectories and summary are replaced, not added to (a re-run into the same
    folder, e.g. a sweep's failed run re-run by ``--resume``)."""

    def __init__(self, run_dir: str | Path, chunk_rows: int = 20000) -> None:
        if chunk_rows < 1:
            raise ValueError(f"chunk_rows must be >= 1, got {chunk_rows}")
        self.dir = Path(run_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        chunks = self.dir / "traj_chunks"
        chunks.mkdir(exist_ok=True)
        for p in chunks.glob("chunk_*.npz"):         # an earlier run's, in this folder
            p.unlink()
        for name in ("trajectories.npz", "traj_ids.json", "summary.json"):
            (self.dir / name).unlink(missing_ok=True)
        self.chunk_rows = chunk_rows
        self.car_ids: list[str] = []
        self.policy_ids: list[str] = []
        self._car_index: dict[str, int] = {}
        self._policy_index: dict[str, int] = {}
        self._pending: list[tuple] = []          # rows of `record` not yet in a block
        self._blocks: list[np.ndarray] = []      # buffered rows, (n, len(COLUMNS)) each
        self._n_rows = 0                         # rows buffered
        self._n_chunks = 0
        self._events = open(self.dir / "events.jsonl", "w", encoding="utf-8")
        # = json.dumps(..., default=_jsonable, separators=(",", ":")), made once
        self._encode = json.JSONEncoder(default=_jsonable, separators=(",", ":")).encode
        self.n_events = 0
        self.closed = False

    # -- events --------------------------------------------------------------------------
    def event(self, t: float, car: str, type: str, **fields) -> dict:
        """Append one event line and flush it to disk; return the event dict."""
        ev = _event_dict(t, car, type, fields)
        self._events.write(self._encode(ev) + "\n")
        self._events.flush()
        self.n_events += 1
        return ev

    def events(self, items: Iterable[tuple[float, str, str, dict]]) -> int:
        """Append the events (t [s], car, type, fields) of `items` as `event` does, in one
        write and one flush; return how many."""
        enc = self._encode
        lines = [enc(_event_dict(*item)) + "\n" for item in items]
        if lines:
            self._events.write("".join(lines))
            self._events.flush()
            self.n_events += len(lines)
        return len(lines)

    # -- trajectories --------------------------------------------------------------------
    def _index(self, table: dict[str, int], ids: list[str], key: str) -> int:
        i = table.get(key)
        if i is None:
            i = table[key] = len(ids)
            ids.append(key)
        return i

    def car_index(self, car: str) -> int:
        """Return the index of car id `car` in ``car_ids`` (appended on first use)."""
        return self._index(self._car_index, self.car_ids, car)

    def policy_index(self, policy: str | None) -> int:
        """Return the index of `policy` in ``policy_ids`` (appended on first use); -1 for
        None."""
        return -1 if policy is None else self._index(self._policy_index, self.policy_ids,
                                                     policy)

    def record(self, t: float, car: str, x: float, y: float, theta: float, v: float,
               phi: float = 0.0, signal_l: bool = False, signal_r: bool = False,
               stop: bool = False, policy: str | None = None) -> None:
        """Buffer one trajectory row [s, -, m, m, rad, m/s, rad]; write a chunk when full."""
        self._pending.append((t, self.car_index(car), x, y, theta, v, phi, signal_l, signal_r,
                              stop, self.policy_index(policy)))
        self._n_rows += 1
        if self._n_rows >= self.chunk_rows:
            self._write_full()

    def record_rows(self, rows: np.ndarray, copy: bool = True) -> None:
        """Buffer a block of trajectory rows (after those buffered so far), e.g. one step of
        many cars at once; write chunks when full.

        rows: shape (n, len(COLUMNS)), the columns in `COLUMNS` order as numbers: car and
        policy as indices (`car_index`, `policy_index`; -1: no policy), the flags as 0 / 1.
        Each column is stored in its file dtype, as `record` would store the same values.
        copy=False: a float64 array of the caller's that it will not change again is kept
        as it is (no copy).
        """
        block = np.array(rows, dtype=np.float64, copy=copy or None)
        if block.ndim != 2 or block.shape[1] != len(COLUMNS):
            raise ValueError(f"rows must have shape (n, {len(COLUMNS)}), got {block.shape}")
        if not len(block):
            return
        self._seal()
        self._blocks.append(block)
        self._n_rows += len(block)
        if self._n_rows >= self.chunk_rows:
            self._write_full()

    def _seal(self) -> None:
        """Turn the rows of `record` buffered so far into a block."""
        if self._pending:
            self._blocks.append(np.array(self._pending, dtype=np.float64))
            self._pending = []

    def _take(self) -> np.ndarray:
        """Return every buffered row as one (n, len(COLUMNS)) block and empty the buffer."""
        self._seal()
        blocks, self._blocks, self._n_rows = self._blocks, [], 0
        if not blocks:
            return np.zeros((0, len(COLUMNS)))
        return blocks[0] if len(blocks) == 1 else np.concatenate(blocks)

    def _write_full(self) -> None:
        """Write chunks of exactly `chunk_rows` rows while that many are buffered."""
        rows = self._take()
        n = self.chunk_rows
        k = 0
        while len(rows) - k >= n:
            self._write_chunk(rows[k:k + n])
            k += n
        if k < len(rows):
            self._blocks.append(rows[k:])
            self._n_rows = len(rows) - k

    def _write_chunk(self, rows: np.ndarray) -> None:
        arrays = {c: rows[:, i].astype(_DTYPES[c]) for i, c in enumerate(COLUMNS)}
        path = self.dir / "traj_chunks" / f"chunk_{self._n_chunks:05d}.npz"
        _atomic_write_bytes(path, lambda f: np.savez(f, **arrays))
        ids = json.dumps({"car_ids": self.car_ids, "policy_ids": self.policy_ids})
        _atomic_write_bytes(self.dir / "traj_ids.json", lambda f: f.write(ids.encode()))
        self._n_chunks += 1

    def flush_chunk(self) -> None:
        """Write the buffered rows as one chunk file (atomic) and the id lists."""
        rows = self._take()
        if len(rows):
            self._write_chunk(rows)

    # -- close ---------------------------------------------------------------------------
    def close(self, summary: Mapping | None = None) -> None:
        """Flush, merge the chunks into trajectories.npz, write summary.json (idempotent)."""
        if self.closed:
            return
        self.flush_chunk()
        self._events.close()
        chunks = sorted((self.dir / "traj_chunks").glob("chunk_*.npz"))
        ids = {"car_ids": self.car_ids, "policy_ids": self.policy_ids}
        _atomic_write_bytes(self.dir / "trajectories.npz",
                            lambda f: write_merged(f, chunks, ids))
        for p in sorted((self.dir / "traj_chunks").glob("chunk_*.npz")):
            p.unlink()
        (self.dir / "traj_chunks").rmdir()
        (self.dir / "traj_ids.json").unlink(missing_ok=True)
        if summary is not None:
            text = json.dumps(summary, default=_jsonable, indent=1, allow_nan=True)
            _atomic_write_bytes(self.dir / "summary.json", lambda f: f.write(text.encode()))
        self.closed = True

    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _npy_header(dtype: np.dtype, n: int) -> bytes:
    """Return the .npy header of a 1-D array of n items of `dtype`."""
    import io

    buf = io.BytesIO()
    np.lib.format.write_array_header_2_0(
        buf, {"descr": np.lib.format.dtype_to_descr(np.dtype(dtype)), "fortran_order": False,
              "shape": (n,)})
    return buf.getvalue()


def write_merged(f, chunks: list[Path], ids: Mapping[str, list[str]]) -> None:
    """Write the trajectories of `chunks` (in order) and the id lists as one .npz (the
    layout of ``np.savez``: a zip of one .npy per column) into the binary file f, one
    column of one chunk in memory at a time (memory bounded by the chunk size, not by the
    run's length)."""
    import zipfile

    n = 0
    for p in chunks:
        with np.load(p) as z:
            n += len(z["t"])
    with zipfile.ZipFile(f, "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
        for c in COLUMNS:
            with zf.open(f"{c}.npy", "w", force_zip64=True) as out:
                out.write(_npy_header(_DTYPES[c], n))
                for p in chunks:
                    with np.load(p) as z:
                        out.write(np.ascontiguousarray(z[c], dtype=_DTYPES[c]).tobytes())
        for key in ("car_ids", "policy_ids"):
            arr = np.asarray(list(ids.get(key, [])), dtype=str)
            with zf.open(f"{key}.npy", "w", force_zip64=True) as out:
                np.lib.format.write_array(out, arr, allow_pickle=False)


def iter_trajectory_blocks(run_dir: str | Path, columns: Iterable[str] = COLUMNS,
                           rows: int = 100_000):
    """Yield the trajectory columns of a finished run (``trajectories.npz``) in blocks of at
    most `rows` rows, in file order: dicts column -> 1-D array, read straight from the
    file's members, so that memory is bounded by the block, not by the run's length. A
    compressed or otherwise unusual file is read whole and cut into blocks."""
    import zipfile

    path = Path(run_dir) / "trajectories.npz"
    cols = list(columns)
    with zipfile.ZipFile(path) as zf:
        infos = {i.filename: i for i in zf.infolist()}
        if not all(f"{c}.npy" in infos and infos[f"{c}.npy"].compress_type
                   == zipfile.ZIP_STORED for c in cols):
            with np.load(path) as z:
                whole = {c: z[c] for c in cols}
            n = len(whole[cols[0]]) if cols else 0
            for k in range(0, n, rows):
                yield {c: a[k:k + rows] for c, a in whole.items()}
            return
        files, dtypes, total = {}, {}, None
        try:
            for c in cols:
                fh = files[c] = zf.open(f"{c}.npy")
                version = np.lib.format.read_magic(fh)
                read_header = {(1, 0): np.lib.format.read_array_header_1_0,
                               (2, 0): np.lib.format.read_array_header_2_0}.get(version)
                if read_header is None:
                    raise ValueError(f"{path}: column {c}: .npy format {version}")
                shape, fortran, dtype = read_header(fh)
                if len(shape) != 1 or fortran or dtype.hasobject:
                    raise ValueError(f"{path}: column {c} is not a plain 1-D array")
                dtypes[c] = dtype
                if total is None:
                    total = shape[0]
                elif shape[0] != total:
                    raise ValueError(f"{path}: columns of unequal length")
            done = 0
            while total is not None and done < total:
                k = min(rows, total - done)
                yield {c: np.frombuffer(files[c].read(k * dtypes[c].itemsize), dtype=dtypes[c])
                       for c in cols}
                done += k
        finally:
            for fh in files.values():
                fh.close()


def read_events(run_dir: str | Path) -> list[dict]:
    """Return the events of a run in order; a torn (incomplete) last line is skipped."""
    path = Path(run_dir) / "events.jsonl"
    out = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.endswith("\n"):
                break
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                break
    return out


def read_trajectories(run_dir: str | Path) -> dict[str, np.ndarray]:
    """Return the trajectory columns of a run (merged file, else whatever chunks exist)."""
    d = Path(run_dir)
    merged = d / "trajectories.npz"
    chunk_dir = d / "traj_chunks"
    chunks = sorted(chunk_dir.glob("chunk_*.npz")) if chunk_dir.is_dir() else []
    if merged.exists() and not chunks:
        with np.load(merged) as z:
            return {k: z[k] for k in z.files}
    parts: dict[str, list[np.ndarray]] = {c: [] for c in COLUMNS}
    for p in chunks:
        with np.load(p) as z:
            for c in COLUMNS:
                parts[c].append(z[c])
    out = {c: (np.concatenate(v) if v else np.zeros(0, dtype=_DTYPES[c]))
           for c, v in parts.items()}
    ids_path = d / "traj_ids.json"
    ids = json.loads(ids_path.read_text()) if ids_path.exists() else {}
    out["car_ids"] = np.asarray(ids.get("car_ids", []), dtype=str)
    out["policy_ids"] = np.asarray(ids.get("policy_ids", []), dtype=str)
    return out


def format_summary(summary: Mapping, cars: Iterable[str] | None = None) -> str:
    """Return a console table of a summary (run figures, then one row per car)."""
    lines = []
    run = summary.get("run", {})
    for k, v in run.items():
        lines.append(f"{k:>24}: {_fmt(v)}")
    per_car = summary.get("cars", {})
    if per_car:
        every = {k for row in per_car.values() for k in row}
        nested = sorted(k for k in every if any(isinstance(row.get(k), Mapping)
                                                for row in per_car.values()))
        keys = sorted(every - set(nested))
        names = list(cars) if cars is not None else sorted(per_car)
        w = max([3] + [len(n) for n in names])
        lines.append("")
        lines.append(f"{'car':<{w}}  " + "  ".join(f"{_with_unit(k):>12}" for k in keys))
        for n in names:
            row = per_car.get(n, {})
            lines.append(f"{n:<{w}}  " + "  ".join(f"{_fmt(row.get(k, '')):>12}" for k in keys))
        for k in nested:                # one line per car (e.g. stop time by cause [s])
            lines.append("")
            lines.append(f"{k} [s]:" if k.startswith(("stop_time", "hazard_time")) else f"{k}:")
            for n in names:
                lines.append(f"{n:<{w}}  {_fmt(per_car.get(n, {}).get(k, {}))}")
    return "\n".join(lines)


#: units of the per-car columns of `format_summary` (times are simulation times)
UNITS = {"parked": "s", "exited": "s", "distance": "m", "hazard_time": "s", "stop_time": "s",
         "min_clearance": "m"}


def _with_unit(key: str) -> str:
    """Return a column header: the key and its unit, if it has one (``parked [s]``)."""
    unit = UNITS.get(key)
    return f"{key} [{unit}]" if unit else key


def _fmt(v) -> str:
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.2f}"
    if isinstance(v, Mapping):
        return "  ".join(f"{k} {_fmt(x)}" for k, x in v.items())
    return str(v)
