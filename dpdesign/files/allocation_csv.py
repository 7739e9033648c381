"""Demand and set-point files of ``dpdesign allocate`` (CSV).

Input: a header row with exactly the columns ``t, tau_surge, tau_sway, tau_yaw``
(any order; t in s, forces in N, moment in N m), then one row per sample; t must
increase strictly.  Output: the demand, per thruster the shaft speed
(``omega_<name>_hz``, rev/s) and for rudders the angle (``delta_<name>_deg``), the
produced force through the forward model (E.5)-(E.8), the saturation flag and the
rudder used (7.4.2).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.allocation.allocator import AllocationResult
from dpdesign.core.atomic import write_text_atomic
from dpdesign.core.errors import InputError
from dpdesign.core.limits import MAX_CSV_ROWS
from dpdesign.core.validate import read_input_bytes

DEMAND_COLUMNS = ("t", "tau_surge", "tau_sway", "tau_yaw")


class DemandFileError(InputError):
    """A demand CSV file that cannot be used as given."""


@dataclass(frozen=True)
class Demands:
    """A demand time series: t (m,) s and tau_c (m x 3) [N, N, N m]."""

    t: np.ndarray
    tau_c: np.ndarray
    source: str


def read_demands(path: str | Path) -> Demands:
    """Read and validate a demand file; raises :class:`DemandFileError` naming the file,
    the row (line number) and column, what was expected and what was found."""
    name = str(path)
    raw = read_input_bytes(path, DemandFileError, "demand CSV")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise DemandFileError(name, None, "a UTF-8 CSV file", "binary data") from None
    try:
        rows = [r for r in csv.reader(io.StringIO(text))]
    except csv.Error as exc:
        raise DemandFileError(name, None, "a CSV file with fields under the csv module's limit", str(exc)) from None
    if len(rows) > MAX_CSV_ROWS + 1:
        raise DemandFileError(name, None, f"at most {MAX_CSV_ROWS} demand rows", f"{len(rows) - 1} rows")
    lines = [(i + 1, r) for i, r in enumerate(rows) if r and any(c.strip() for c in r)]
    if not lines:
        raise DemandFileError(name, None, f"a header row {', '.join(DEMAND_COLUMNS)} and data rows", "an empty file")
    _, header = lines[0]
    header = [h.strip() for h in header]
    for h in header:
        if h not in DEMAND_COLUMNS:
            raise DemandFileError(name, f"line 1, column '{h}'", f"only the columns {', '.join(DEMAND_COLUMNS)}",
                                  f"unknown column '{h}'")
    for c in DEMAND_COLUMNS:
        if header.count(c) != 1:
            raise DemandFileError(name, "line 1", f"column '{c}' exactly once", f"{header.count(c)} times")
    if len(lines) < 2:
        raise DemandFileError(name, None, "at least one data row after the header", "none")
    idx = [header.index(c) for c in DEMAND_COLUMNS]
    data = np.empty((len(lines) - 1, 4))
    for j, (lineno, r) in enumerate(lines[1:]):
        if len(r) != len(header):
            raise DemandFileError(name, f"line {lineno}", f"{len(header)} fields", f"{len(r)}")
        for col, (c, i) in enumerate(zip(DEMAND_COLUMNS, idx)):
            s = r[i].strip()
            try:
                x = float(s)
            except ValueError:
                raise DemandFileError(name, f"line {lineno}, column '{c}'", "a number", f"'{s}'") from None
            if not math.isfinite(x):
                raise DemandFileError(name, f"line {lineno}, column '{c}'", "a finite number", f"'{s}'")
            data[j, col] = x
    t = data[:, 0]
    if t.size > 1:
        k = np.flatnonzero(np.diff(t) <= 0)
        if k.size:
            lineno = lines[k[0] + 2][0]
            raise DemandFileError(name, f"line {lineno}, column 't'", "strictly increasing time",
                                  f"{t[k[0] + 1]!r} after {t[k[0]]!r}")
    return Demands(t=t, tau_c=data[:, 1:].copy(), source=name)


def setpoint_columns(result: AllocationResult, rudder_names: set[str]) -> list[str]:
    cols = list(DEMAND_COLUMNS)
    cols += [f"omega_{n}_hz" for n in result.names]
    cols += [f"delta_{n}_deg" for n in result.names if n in rudder_names]
    cols += ["tau_surge_produced", "tau_sway_produced", "tau_yaw_produced", "saturated", "rudder"]
    return cols


def format_setpoints(t: np.ndarray, result: AllocationResult, rudder_names: set[str]) -> str:
    """CSV text of the set-points (one row per demand)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(setpoint_columns(result, rudder_names))
    ridx = [i for i, n in enumerate(result.names) if n in rudder_names]
    deg = np.rad2deg(result.delta_rad)
    for j in range(len(t)):
        row = [repr(float(t[j]))] + [f"{x:.12g}" for x in result.tau_c[j]]
        row += [f"{x:.12g}" for x in result.omega_hz[j]]
        row += [f"{deg[j, i]:.12g}" for i in ridx]
        row += [f"{x:.12g}" for x in result.tau_produced[j]]
        row += [str(int(result.saturated[j])), result.names[result.rudder[j]] if result.rudder[j] >= 0 else "none"]
        w.writerow(row)
    return buf.getvalue()


def write_setpoints(path: str | Path, t: np.ndarray, result: AllocationResult, rudder_names: set[str]) -> Path:
    """Write the set-point CSV atomically (:func:`dpdesign.core.atomic.write_text_atomic`)."""
    return write_text_atomic(path, format_setpoints(t, result, rudder_names))
