"""The load-displacement curve of a three-point bending test: smoothing, failure, stress (no yade import).

Rows are the recorder's samples (pin displacement m, pin force N, support force N); displacement
<= 0 is travel before the pin reaches the nominal top of the mat.
"""
from .io import SimulationFailed


def moving_mean(values, w):
    out = []
    s = 0.0
    for k, v in enumerate(values):
        s += v
        if k >= w:
            s -= values[k - w]
        out.append(s / min(k + 1, w))
    return out


def load_dropped(samples, win, drop, post_travel):
    """Failure: the smoothed load has stayed below `drop` x peak over the last `post_travel` of pin
    travel (a contact bump or ringing recovers within that)."""
    rows = [r for r in samples if r[0] > 0]
    if len(rows) < win + 2:
        return False
    d = [r[0] for r in rows]
    f = moving_mean([r[1] for r in rows], win)
    k = max(range(len(f)), key=f.__getitem__)
    if f[k] <= 0 or d[-1] - d[k] < post_travel:
        return False
    recent = [fv for dv, fv in zip(d, f) if dv >= d[-1] - post_travel]
    return max(recent) <= drop * f[k]


def stress_curve(samples, win, to_stress):
    """Rows (displacement m, stress Pa, force N, stress_raw Pa, support force N) from the first
    touch on (displacement counted from the sample before it); force smoothed over `win` samples,
    stress = to_stress x force. Raises SimulationFailed if the pin never reached the mat."""
    rows = [r for r in samples if r[0] > 0]
    touch = next((k for k, r in enumerate(rows) if r[1] > 0), None)
    if touch is None or len(rows) - touch < 3:
        raise SimulationFailed("bend: the loading pin never reached the mat")
    d0 = rows[touch - 1][0] if touch > 0 else 0.0   # displacement counted from the first touch
    rows = [(r[0] - d0, r[1], r[2]) for r in rows[max(touch - 1, 0):]]
    f_s = moving_mean([r[1] for r in rows], win)
    return [(r[0], fs * to_stress, fs, r[1] * to_stress, r[2]) for r, fs in zip(rows, f_s)]
