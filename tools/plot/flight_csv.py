"""The reader of a windhover-sim --csv flight log (tools/lib/io/csv_log.cpp) that the plot scripts
share: the named columns as lists of floats, every refusal a CsvError naming the file, the line
and the cause."""

import csv
import math

# Columns the logger leaves empty in the last row (no control step follows the last sample;
# docs/cli.md, "The CSV log").
CONTROLLER_COLUMNS = {"rx_mps2", "ry_mps2", "rz_mps2", "roll_ref_rad", "pitch_ref_rad",
                      "u1", "u2", "u3", "u4", "omega1_radps", "omega2_radps", "omega3_radps",
                      "omega4_radps", "esc1", "esc2", "esc3", "esc4",
                      "mass_est_kg", "dist_x_est_mps2", "dist_y_est_mps2"}


class CsvError(Exception):
    pass


def read_flight(path, columns):
    """The named columns of the flight CSV at path, as lists of floats (None where the logger
    left a controller column empty in the last row)."""
    try:
        f = open(path, newline="", encoding="ascii")
    except OSError as e:
        raise CsvError(f"{path}: cannot open: {e.strerror}")
    with f:
        try:
            rows = list(csv.reader(f))
        except (csv.Error, UnicodeDecodeError) as e:
            raise CsvError(f"{path}: not a CSV file: {e}")
    if not rows or not rows[0]:
        raise CsvError(f"{path}: empty file, expected the header of windhover-sim --csv")
    header = rows[0]
    missing = [c for c in columns if c not in header]
    if missing:
        raise CsvError(f"{path}:1: column(s) {', '.join(missing)} missing from the header")
    index = {c: header.index(c) for c in columns}
    data = {c: [] for c in columns}
    body = rows[1:]
    for n, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise CsvError(f"{path}:{n}: {len(row)} fields, the header has {len(header)}")
        last = n == len(body) + 1
        for c in columns:
            text = row[index[c]]
            if text == "" and last and c in CONTROLLER_COLUMNS:
                data[c].append(None)
                continue
            try:
                v = float(text)
            except ValueError:
                raise CsvError(f"{path}:{n}: {c} \"{text}\" is not a number")
            if not math.isfinite(v):
                raise CsvError(f"{path}:{n}: {c} \"{text}\" is not finite")
            data[c].append(v)
    if len(body) < 2:
        raise CsvError(f"{path}: {len(body)} data rows, a flight has at least two")
    if "t_s" in data:
        t = data["t_s"]
        if any(b <= a for a, b in zip(t, t[1:])):
            raise CsvError(f"{path}: t_s does not increase")
    return data
