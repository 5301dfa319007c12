"""series.csv as the standalone program writes it, for the YADE scripts (the
plugin's simple_shear.py and the soft-DEM soft_dem_shear.py): the column order
of the standalone program's series.csv (README, "What a run writes"), one cell format, one writer. No YADE import: plain Python."""
import math
import os

# The columns of the standalone program's series.csv (README, "What a run writes"), in order.
SERIES_COLUMNS = ['step', 'time', 'stage', 'gamma', 'p_star', 'q_star', 'sxx', 'syy', 'sxy', 'eps_p', 'eps_q',
                  'void_ratio', 'y_wall', 'x_wall', 'n_contacts', 'n_bonded', 'kappa', 'iterations']


def cell(v):
    """A CSV cell as the standalone program writes it (shortest round-trip text; NaN -> empty)."""
    if isinstance(v, bool):
        return '1' if v else '0'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return ''
        t = repr(v)
        return t[:-2] if t.endswith('.0') else t  # 0.0 -> '0', as fmt's {} writes it
    return str(v)


class SeriesWriter:
    """A series.csv with SERIES_COLUMNS and then `extra`; rows are dicts (kept in .rows), flushed per row."""

    def __init__(self, path, extra=()):
        self.columns = SERIES_COLUMNS + list(extra)
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        self.f = open(path, 'w')
        self.f.write(','.join(self.columns) + '\n')
        self.rows = []

    def add(self, row):
        self.f.write(','.join(cell(row[c]) for c in self.columns) + '\n')
        self.f.flush()
        self.rows.append(row)
        return row

    def close(self):
        self.f.close()
