"""The files of a campaign folder (``dpdesign campaign CAMPAIGN -o DIR``), all Parquet (pyarrow),
one row per run:

* ``parts/<task key>.parquet``: the rows of one finished task, written atomically when the task
  returns (a part on disk is a finished task; a killed process leaves at most a temporary
  ``.dpdesign-tmp-*`` file, which is never read as a part);
* ``results.parquet``: every run of the campaign in grid order, written atomically at the end,
  with the campaign's name, file hash and criteria in the schema metadata (key ``dpdesign``);
* ``series/<run key>.parquet``: the time series of a run, when the campaign asks for them.

:func:`load_campaign_results` reads a campaign folder back (for the capability summary and the
report); its errors name the file, the key, what was expected and what was found (exit 2).
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.core.atomic import TMP_PREFIX, AtomicDirWriter
from dpdesign.core.errors import InputError

RESULTS_SCHEMA = "dpdesign.campaign-results/1"
RESULTS_FILE = "results.parquet"
PARTS = "parts"
SERIES = "series"
_META_KEY = b"dpdesign"
#: columns every row has (the axes of dpdesign.sim.campaign.AXES among them)
REQUIRED_COLUMNS = ("run_key", "design", "direction_deg", "Hs_m", "seed", "status", "max_offset_m",
                    "max_heading_err_deg", "util_mean", "saturated_fraction")


def _pa():
    import pyarrow as pa
    import pyarrow.parquet as pq

    return pa, pq


def _columns(rows: list[dict]) -> list[str]:
    cols: dict[str, None] = {}
    for r in rows:
        for k in r:
            cols.setdefault(k, None)
    return list(cols)


def parquet_bytes(rows: list[dict], meta: dict | None = None) -> bytes:
    """The rows as one Parquet table (columns: the union of the rows' keys; a number missing in a
    row is NaN, a string empty)."""
    pa, pq = _pa()
    cols = _columns(rows)
    arrays = {}
    for c in cols:
        vals = [r.get(c) for r in rows]
        kind = next((v for v in vals if v is not None), None)
        if isinstance(kind, str):
            arrays[c] = pa.array(["" if v is None else v for v in vals], type=pa.string())
        elif isinstance(kind, (bool, np.bool_)):
            arrays[c] = pa.array([bool(v) for v in vals], type=pa.bool_())
        elif isinstance(kind, (int, np.integer)) and all(isinstance(v, (int, np.integer)) for v in vals):
            arrays[c] = pa.array([int(v) for v in vals if isinstance(v, (int, np.integer))],   # all of them
                                 type=pa.int64())
        else:
            arrays[c] = pa.array([math.nan if v is None else float(v) for v in vals], type=pa.float64())
    table = pa.table(arrays) if arrays else pa.table({})
    if meta is not None:
        table = table.replace_schema_metadata({_META_KEY: json.dumps(meta).encode()})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()


def series_bytes(series: dict[str, np.ndarray]) -> bytes:
    pa, pq = _pa()
    buf = io.BytesIO()
    pq.write_table(pa.table({k: pa.array(np.asarray(v, dtype=float)) for k, v in series.items()}), buf)
    return buf.getvalue()


def write_part(out: Path, task_key: str, rows: list[dict], series: dict | None = None) -> Path:
    """One finished task's rows (and series) committed together, atomically."""
    target = Path(out) / PARTS / f"{task_key}.parquet"
    with AtomicDirWriter(out) as w:
        if series:
            for run_key, cols in series.items():
                w.stage_bytes(Path(out) / SERIES / f"{run_key}.parquet", series_bytes(cols))
        w.stage_bytes(target, parquet_bytes(rows))
    return target


def read_table(path: Path) -> tuple[list[dict], dict]:
    """The rows and the ``dpdesign`` metadata of a Parquet file (InputError naming it if unreadable)."""
    _, pq = _pa()
    try:
        table = pq.read_table(path)
    except Exception as exc:  # noqa: BLE001 - pyarrow raises several kinds
        raise InputError(str(path), None, "a Parquet file written by dpdesign campaign",
                         f"{type(exc).__name__}: {exc}") from None
    meta_raw = (table.schema.metadata or {}).get(_META_KEY)
    meta = json.loads(meta_raw) if meta_raw else {}
    return table.to_pylist(), meta


def finished_rows(out: Path) -> tuple[dict[str, dict], list[Path]]:
    """The rows of every finished task under ``out/parts`` by run key (the first part wins if two
    hold the same run), and the part files that could not be read (not counted as finished)."""
    rows: dict[str, dict] = {}
    bad: list[Path] = []
    folder = Path(out) / PARTS
    if not folder.is_dir():
        return rows, bad
    for p in sorted(folder.glob("*.parquet")):
        if p.name.startswith(TMP_PREFIX):
            continue
        try:
            part, _ = read_table(p)
        except InputError:
            bad.append(p)
            continue
        for r in part:
            rows.setdefault(r["run_key"], r)
    return rows, bad


@dataclass(frozen=True)
class CampaignResults:
    """A campaign folder read back: its rows and the metadata of results.parquet."""

    folder: Path
    rows: tuple[dict, ...]
    meta: dict

    @property
    def name(self) -> str:
        return self.meta.get("campaign", self.folder.name)


def load_campaign_results(folder: str | Path) -> CampaignResults:
    """Read ``folder/results.parquet`` (InputError, exit 2, naming the file and what is wrong)."""
    folder = Path(folder)
    path = folder / RESULTS_FILE
    if not path.is_file():
        raise InputError(str(path), None, "the results of 'dpdesign campaign CAMPAIGN -o DIR'",
                         "no such file" if not folder.exists() else "a folder without results.parquet")
    rows, meta = read_table(path)
    if meta.get("schema") != RESULTS_SCHEMA:
        raise InputError(str(path), "dpdesign.schema", RESULTS_SCHEMA, repr(meta.get("schema")))
    if rows:
        missing = [c for c in REQUIRED_COLUMNS if c not in rows[0]]
        if missing:
            raise InputError(str(path), missing[0], f"the columns {list(REQUIRED_COLUMNS)}", f"missing {missing}")
    for key in ("criteria", "campaign"):
        if key not in meta:
            raise InputError(str(path), f"dpdesign.{key}", f"the campaign's {key}", "no such key")
    return CampaignResults(folder, tuple(rows), meta)
