"""The measurements the report judges the runs by, as pure functions of
numbers (arrays of a run's rows, lists of points): the yield point as the
first rigid peak of q* (the rule of cemcd's summary, src/analysis.cpp
find_yield, so that runs whose summary predates it are judged alike), the
spread of p*, the sign change of the dilatancy, the deviation of the plastic
strain vectors from normality, the curvature of a trajectory, the slope of
the volume, the covered share of a range, the band's shear rate. No file
reading here (results_io.py), no text (report.py)."""
from __future__ import annotations

import math

import numpy as np

nan = math.nan

# The window of eps_q after a peak that no larger q* may come within, and over which the plastic increment
# at yield is taken (cemcd's summary: find_yield's default).
YIELD_WINDOW_EPS_Q = 0.005


def first_peak(eps_q, q) -> int:
    """Index of the yield point: the first row whose q* is at least every earlier row's and is not exceeded
    by any row up to YIELD_WINDOW_EPS_Q of eps_q after it (the largest q* qualifies); -1 without rows."""
    eps_q, q = np.asarray(eps_q, float), np.asarray(q, float)
    if q.size == 0:
        return -1
    best = -math.inf
    reach = YIELD_WINDOW_EPS_Q * (1 + 1e-9)  # a row one window later is inside it, whatever the rounding
    for k in range(q.size):
        if not q[k] >= best:
            continue
        best = q[k]
        j = k + 1
        exceeded = False
        while j < q.size and eps_q[j] - eps_q[k] <= reach:
            if q[j] > q[k]:
                exceeded = True
                break
            j += 1
        if not exceeded:
            return k
    return int(np.nanargmax(q))


def yield_point(eps_q, eps_p, p, q) -> dict:
    """The yield point of a shear's rows (first_peak) and its plastic increment over [peak, peak +
    YIELD_WINDOW_EPS_Q] (the increment leading to it if it is the last row): q*, p*, eps_q, d_eps_p,
    d_eps_q, psi (degrees, dilation positive: compression-positive eps_p). Empty without two rows."""
    eps_q, eps_p, p, q = (np.asarray(x, float) for x in (eps_q, eps_p, p, q))
    if q.size < 2:
        return {}
    k = first_peak(eps_q, q)
    end = k
    while end + 1 < q.size and eps_q[end] - eps_q[k] < YIELD_WINDOW_EPS_Q:
        end += 1
    a, b = (k - 1, k) if end == k and k > 0 else (k, end)
    dp, dq = float(eps_p[b] - eps_p[a]), float(eps_q[b] - eps_q[a])
    # As cemcd computes it (times 180, then over pi), to the same bits.
    psi = math.asin(max(-1.0, min(1.0, -dp / dq))) * 180.0 / math.pi if dq != 0 else nan
    return {"index": k, "q_star": float(q[k]), "p_star": float(p[k]), "eps_q": float(eps_q[k]),
            "d_eps_p": dp, "d_eps_q": dq, "dilatancy_angle": psi, "softens": bool(np.nanmin(q[k:]) < q[k])}


def spread_below(x, limit_x, values) -> float:
    """max - min of `values` over the rows with x <= limit_x (nan without any)."""
    x, values = np.asarray(x, float), np.asarray(values, float)
    sel = values[(x <= limit_x) & np.isfinite(values)]
    return float(sel.max() - sel.min()) if sel.size else nan


def window_means(x, y, width: float) -> list[float]:
    """Means of y over consecutive windows [k width, (k + 1) width) of x that hold a row (fluctuations of a
    row or two average out; a trend does not)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if not x.size:
        return []
    k = np.floor(x / width).astype(int)
    return [float(y[k == j].mean()) for j in np.unique(k)]


def sign_change(x, y) -> float:
    """The x at which y first changes sign along increasing x (linear between the neighbouring points);
    nan if it does not."""
    order = np.argsort(np.asarray(x, float))
    x, y = np.asarray(x, float)[order], np.asarray(y, float)[order]
    for k in range(1, x.size):
        if y[k - 1] == 0:
            return float(x[k - 1])
        if y[k - 1] * y[k] < 0:
            return float(x[k - 1] + (x[k] - x[k - 1]) * y[k - 1] / (y[k - 1] - y[k]))
    return nan


def quadratic_fit(p, q):
    """Coefficients (c2, c1, c0) of the least-squares parabola q = c2 p^2 + c1 p + c0 (None with < 3
    points)."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    return np.polyfit(p, q, 2) if p.size >= 3 else None


def normality_deviation(p, q, d_eps_p, d_eps_q) -> list[float]:
    """Per yield point, the angle in degrees between its plastic strain vector (d eps_p, d eps_q), drawn in
    the (p*, q*) plane, and the outward normal (-dq*/dp*, 1) of the quadratic fit of the yield surface
    through all the points (nan where the vector is zero; empty with fewer than 3 points)."""
    c = quadratic_fit(p, q)
    if c is None:
        return []
    out = []
    for pi, a, b in zip(p, d_eps_p, d_eps_q):
        slope = 2 * c[0] * pi + c[1]
        n = np.array([-slope, 1.0])
        v = np.array([a, b], float)
        norm = np.linalg.norm(v)
        if not norm > 0:
            out.append(nan)
            continue
        cos = float(np.dot(v, n) / (norm * np.linalg.norm(n)))
        out.append(math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
    return out


def curvature_ratio(p, q) -> float:
    """Squared residual of a parabola through (p, q) over that of a straight line: well below 1 when the
    points lie on a curve (nan with fewer than 4 points, where a parabola through 3 fits anything; 1 for
    points on a straight line)."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    if p.size < 4:
        return nan
    r2 = float(np.sum((np.polyval(np.polyfit(p, q, 2), p) - q) ** 2))
    r1 = float(np.sum((np.polyval(np.polyfit(p, q, 1), p) - q) ** 2))
    if r1 <= 1e-20 * float(np.sum(q ** 2)):
        return 1.0  # on a straight line to round-off: a parabola does no better
    return r2 / r1


def slope_over_tail(x, y, fraction: float) -> float:
    """Least-squares slope dy/dx over the rows with x >= x_end - fraction (x_end - x_start); nan with fewer
    than 3 rows there."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 3:
        return nan
    sel = x >= x.max() - fraction * (x.max() - x.min())
    return float(np.polyfit(x[sel], y[sel], 1)[0]) if sel.sum() >= 3 else nan


def covered_share(values, lo: float, hi: float) -> float:
    """Share of [lo, hi] that [min(values), max(values)] covers (0 to 1)."""
    v = [x for x in values if x == x]
    if not v or hi <= lo:
        return nan
    return max(0.0, min(max(v), hi) - max(min(v), lo)) / (hi - lo)


def rows_resolve_start(gamma, eps_q, gamma_limit: float = 0.01, spacing: float = 1e-4) -> bool:
    """Whether a shear's rows resolve a peak within its first steps: over gamma <= gamma_limit they come at
    most `spacing` of eps_q apart (rows every step do; rows every 0.005 of gamma do not)."""
    g, e = np.asarray(gamma, float), np.asarray(eps_q, float)
    e = e[g <= gamma_limit]
    return e.size >= 3 and float(np.max(np.diff(np.concatenate([[0.0], e])))) <= spacing


def half_life(x, y) -> float:
    """The first x at which y falls to half its first finite value (linear between rows); inf if it does
    not within the rows, nan without rows."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(y)
    x, y = x[ok], y[ok]
    if y.size == 0:
        return nan
    half = 0.5 * y[0]
    for k in range(1, y.size):
        if y[k] <= half:
            return float(x[k - 1] + (x[k] - x[k - 1]) * (y[k - 1] - half) / (y[k - 1] - y[k]))
    return math.inf


def inertia_number(shear_rate: float, d_mean: float, sigma: float, rho: float) -> float:
    """The paper's Eq. 16: I = gamma_dot <d> / sqrt(|sigma_wall| / rho) (nan where undefined)."""
    if not (sigma and rho > 0 and shear_rate == shear_rate):
        return nan
    return shear_rate * d_mean / math.sqrt(abs(sigma) / rho)
