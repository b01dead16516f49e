"""Reading a run's CSV (adrc-sim's output: one header row of "name [unit]" cells) by column name.

Shared by the scripts that analyse one run (gap_crossings.py, gap_observability.py).
"""
import csv
import sys


def named_rows(path, names, who, hint):
    """Yields, per data row, a dict of the named columns as floats. Exits naming `who`, the
    file and the missing columns (with `hint`, e.g. "not a play_inverse run?") when the header
    lacks one of `names`."""
    with open(path) as fh:
        rows = csv.reader(fh)
        header = [h.split(" ")[0] for h in next(rows)]
        missing = [c for c in names if c not in header]
        if missing:
            sys.exit(f"{who}: {path} has no column {', '.join(missing)} ({hint})")
        col = {c: header.index(c) for c in names}
        for r in rows:
            yield {c: float(r[i]) for c, i in col.items()}
