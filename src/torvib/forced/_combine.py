"""Combining the harmonic torques of an element (dynamics.md section 3).

- Excitations whose frequency lines coincide (same fixed part and slope over speed: two
  meshes of one frequency, a torque and a mesh harmonic at the same order) add as complex
  amplitudes, so their phases count.
- Over distinct frequencies, the amplitudes add: sum |T_f|, the worst-phase bound.
- Where every frequency is an integer multiple q_g of one fundamental, the waveform
  T(theta) = sum Re(T_g e^{i q_g theta}) is periodic in theta = 2 pi f_0 t, and its peak over
  one period is the synthesised value (IACS UR M68).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

_SAME = 1e-9
_MAX_MULTIPLE = 64
_SAMPLES_PER_PERIOD = 8
_CANDIDATES = 256
_MAX_SAMPLES = 1 << 16


def frequency_groups(lines: list[tuple[float, float]]) -> np.ndarray:
    """Group index of each excitation line (fixed_hz, hz_per_rpm): equal lines share one."""
    groups: list[tuple[float, float]] = []
    out = np.empty(len(lines), dtype=np.intp)
    for j, (fixed, slope) in enumerate(lines):
        for g, (f2, s2) in enumerate(groups):
            if (abs(fixed - f2) <= _SAME * max(abs(fixed), abs(f2), 1e-300)
                    and abs(slope - s2) <= _SAME * max(abs(slope), abs(s2), 1e-300)):
                out[j] = g
                break
        else:
            out[j] = len(groups)
            groups.append((fixed, slope))
    return out


def multiples(lines: list[tuple[float, float]]) -> np.ndarray | None:
    """Integer multiples q_g of a common fundamental for distinct lines, or None.

    All lines must move with the speed (fixed part 0) or all be fixed; their slopes (or
    fixed frequencies) must be integer multiples of one value, with multiples up to 64.
    """
    if not lines:
        return None
    fixed = np.array([f for f, _ in lines])
    slope = np.array([s for _, s in lines])
    if np.all(fixed == 0) and np.all(slope > 0):
        values = slope
    elif np.all(slope == 0) and np.all(fixed > 0):
        values = fixed
    else:
        return None
    base = values.min()
    ratios = [Fraction(float(v / base)).limit_denominator(_MAX_MULTIPLE) for v in values]
    if any(abs(float(r) - v / base) > _SAME * (v / base) for r, v in zip(ratios, values,
                                                                          strict=True)):
        return None
    denominator = int(np.lcm.reduce([r.denominator for r in ratios]))
    q = np.array([int(r * denominator) for r in ratios])
    if q.max() > _MAX_MULTIPLE * denominator or q.max() > 4096:
        return None
    return q // int(np.gcd.reduce(q))


def waveform_peak(amplitudes: np.ndarray, q: np.ndarray) -> np.ndarray:
    """max over theta of |sum_g Re(T_g e^{i q_g theta})|.

    ``amplitudes``: complex ``(..., n_groups)``. The waveform is sampled at 8 points per
    period of its highest harmonic; from every local maximum of the samples within the
    sampling error of the largest, Newton's method on the derivative finds the peaks
    exactly (to round-off), and the largest is returned.
    """
    q = np.asarray(q, dtype=float)
    n = int(min(_MAX_SAMPLES, _SAMPLES_PER_PERIOD * int(q.max())))
    theta = 2 * np.pi * np.arange(n) / n
    flat = amplitudes.reshape(-1, amplitudes.shape[-1])
    out = np.empty(len(flat))
    step = max(1, int(2e6 // (n * max(1, len(q)))))
    for start in range(0, len(flat), step):
        block = flat[start:start + step]
        wave = \
            np.abs((block @ np.exp(1j * np.outer(q, theta))).real)
        # Candidates: the local maxima of the samples within the sampling error of the
        # largest sample, (d theta)^2 / 8 max|T''| <= (d theta)^2 / 8 sum q^2 |T_g|: the true
        # peak lies near one of them.
        bound = (2 * np.pi / n) ** 2 / 8 * (np.abs(block) * q**2).sum(axis=1)
        local = (wave >= np.roll(wave, 1, axis=1)) & (wave >= np.roll(wave, -1, axis=1))
        near = local & (wave >= wave.max(axis=1, keepdims=True) - bound[:, None])
        peaks = np.where(near, wave, -np.inf)
        count = int(min(max(1, near.sum(axis=1).max()), n, _CANDIDATES))
        top = np.argpartition(-peaks, count - 1, axis=1)[:, :count]
        t = theta[top]                                            # (rows, count)
        for _ in range(5):
            phase = np.exp(1j * q[None, None, :] * t[:, :, None])  # (rows, count, groups)
            d1 = (1j * q * block[:, None, :] * phase).real.sum(-1)
            d2 = (-(q**2) * block[:, None, :] * phase).real.sum(-1)
            with np.errstate(divide="ignore", invalid="ignore"):
                move = np.where(d2 != 0, d1 / d2, 0.0)
            t = t - np.clip(move, -2 * np.pi / n, 2 * np.pi / n)
        value = np.abs((block[:, None, :] * np.exp(1j * q[None, None, :] * t[:, :, None]))
                       .real.sum(-1))
        out[start:start + step] = np.maximum(value.max(axis=1), wave.max(axis=1))
    return out.reshape(amplitudes.shape[:-1])
