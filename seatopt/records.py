"""Measured crash records: SAE J211 / ISO 6487 channel filters and pulse identification.

Filtering (SAE J211/1, Appendix C; ISO 6487)
--------------------------------------------
A channel frequency class (CFC 60, 180, 600, 1000) filter is a 4-pole *phaseless*
Butterworth low-pass: a 2-pole Butterworth run forward and then backward over the data.
J211's digital design of the 2-pole section, with T the sample period::

    ω_d = 2π · CFC · 2.0775,     ω_a = sin(ω_d T/2) / cos(ω_d T/2),
    a₀ = ω_a² / (1 + √2 ω_a + ω_a²),   a₁ = 2a₀,   a₂ = a₀,
    b₁ = −2(ω_a² − 1) / (1 + √2 ω_a + ω_a²),   b₂ = (−1 + √2 ω_a − ω_a²) / (1 + √2 ω_a + ω_a²),
    Y(t) = a₀X(t) + a₁X(t−1) + a₂X(t−2) + b₁Y(t−1) + b₂Y(t−2).

The design frequency 2.0775·CFC puts the −3 dB point of the forward–backward pair at
about (√2 − 1)^{1/4} · 2.0775 ≈ 1.667·CFC, the standard's F_N (100, 300, 1000, 1650 Hz).

*End handling.*  J211 asks for pre- and post-event data so that the filter's start-up
transient does not distort the event.  Here each end is extended by an odd (point)
reflection about its end sample, x(−k) = 2x(0) − x(k) (value and slope continue), over
1.5/CFC s (the 2-pole section's envelope, e^{−ω_d t/√2}, has decayed below 1e-6 by then;
limited to the record's length), the recursion is started in its steady state for the first
padded value, and the padding is discarded after the backward pass (scipy's ``filtfilt``
with these coefficients).

*Sample rate.*  The record must be sampled at no less than 6 × F_N ≈ 10 × CFC (600 Hz for
CFC 60, 10 kHz for CFC 1000): the rate stated with the classes' −3 dB frequencies and
stop-band levels in FlexPro's documentation of the J211/ISO 6487 filters (weisang.com,
"CFC Filter Analysis Object").

Pulse identification (NACA Report 1332, Fig. 1)
-----------------------------------------------
The report filters its records (to 50 cps) and reads them as a base pulse with shorter
secondary pulses superimposed.  :func:`fit_pulse` does this as a tool:

1. filter the record (CFC, default 60);
2. *sparse non-negative fit*: a dictionary of unit trapezoid atoms (start, rise = decay,
   total duration on grids) and unit half-sine atoms (start, duration on grids), each
   filtered like the record; non-negative amplitudes c minimise
   ‖Dc − y‖²/M + λ Σ w_j c_j (weights w_j = the atom's ΔV, so the penalty is the velocity
   change spent), with λ = 0.05 λ_max (λ_max the smallest λ giving c = 0), solved by cvxpy
   (Clarabel);
3. candidates: the base from the trapezoid atoms (the corners of the strongest, with the
   amplitude of them all over its weight), secondaries from the half-sine atoms by greedy
   clustering (strongest first, atoms whose centres are within half a width of a chosen
   one are merged into it);
4. *cardinality rule*: for k = 0 … ``max_secondaries`` the base and the first k candidates
   are refined by nonlinear least squares (``scipy.optimize.least_squares``, the model
   filtered like the record, plus a residual that holds the fitted ΔV to the record's);
   the k with the least Bayesian information criterion n·ln(RSS/n) + p·ln(n) wins (p = 5
   for the base, 3 per secondary).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import cvxpy as cp
import numpy as np
from scipy.optimize import least_squares
from scipy.signal import filtfilt, freqz

from .physics.plausible import MAX_PEAK_G
from .physics.pulses import Composite, HalfSine, Trapezoid, check_samples, from_csv
from .physics.units import G0

__all__ = [
    "CFC_CLASSES",
    "F_N",
    "cfc_coefficients",
    "cfc_filter",
    "cfc_response",
    "min_sample_rate",
    "read_record",
    "fit_pulse",
    "FitResult",
    "plot_fit",
    "MAX_FIT_SECONDARIES",
]

CFC_CLASSES = (60, 180, 600, 1000)
F_N = {60: 100.0, 180: 300.0, 600: 1000.0, 1000: 1650.0}
"""The classes' F_N (Hz), where the response is about −3 dB (SAE J211/1, ISO 6487)."""

_DESIGN_FACTOR = 2.0775  # J211/1 Appendix C: ω_d = 2π·CFC·2.0775
_MIN_SAMPLES = 16


# --------------------------------------------------------------------------- validation


def _check_cfc(cfc: Any) -> int:
    if cfc not in CFC_CLASSES:
        raise ValueError(f"records: cfc must be one of {CFC_CLASSES} (SAE J211), got {cfc!r}")
    return int(cfc)


def min_sample_rate(cfc: int) -> float:
    """Least sample rate accepted for a class: 6 × F_N (see the module docstring).

    Parameters
    ----------
    cfc : {60, 180, 600, 1000}
        Channel frequency class (SAE J211).

    Returns
    -------
    float
        The least sample rate, Hz (600 Hz for CFC 60).
    """
    return 6.0 * F_N[_check_cfc(cfc)]


def _check_record(t: np.ndarray, a: np.ndarray, where: str = "record") -> None:
    check_samples(t, a, where, min_samples=_MIN_SAMPLES)
    peak = float(np.max(np.abs(a)))
    if peak > MAX_PEAK_G * G0:
        raise ValueError(
            f"{where}: a sample of {peak / G0:.4g} g exceeds {MAX_PEAK_G:g} g, more than any "
            "crash pulse: check the column's unit"
        )
    dt = np.diff(t)
    if np.max(dt) - np.min(dt) > 1e-6 * np.mean(dt):
        raise ValueError(
            f"{where}: the samples must be equally spaced for a J211 digital filter "
            f"(steps from {np.min(dt):g} s to {np.max(dt):g} s)"
        )


def _check_rate(fs: float, cfc: int, where: str = "record") -> None:
    need = min_sample_rate(cfc)
    if not fs >= need * (1 - 1e-9):
        raise ValueError(
            f"{where}: sample rate {fs:g} Hz is too low for CFC {cfc}: SAE J211 / ISO 6487 "
            f"filtering needs at least 6 × F_N = {need:g} Hz"
        )


# --------------------------------------------------------------------------- filters


def cfc_coefficients(cfc: int, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """The coefficients of J211's 2-pole section for scipy's filters (Appendix C).

    Parameters
    ----------
    cfc : {60, 180, 600, 1000}
        Channel frequency class (SAE J211).
    fs : float
        Sample rate, Hz; at least :func:`min_sample_rate`.

    Returns
    -------
    b : numpy.ndarray
        Numerator (a₀, a₁, a₂) in J211's notation.
    a : numpy.ndarray
        Denominator (1, −b₁, −b₂) in J211's notation.
    """
    _check_cfc(cfc)
    _check_rate(fs, cfc, "cfc filter")
    wd = 2.0 * math.pi * cfc * _DESIGN_FACTOR
    wa = math.sin(wd / (2.0 * fs)) / math.cos(wd / (2.0 * fs))
    den = 1.0 + math.sqrt(2.0) * wa + wa * wa
    a0 = wa * wa / den
    b1 = -2.0 * (wa * wa - 1.0) / den
    b2 = (-1.0 + math.sqrt(2.0) * wa - wa * wa) / den
    return np.array([a0, 2.0 * a0, a0]), np.array([1.0, -b1, -b2])


def cfc_response(cfc: int, fs: float, f: np.ndarray) -> np.ndarray:
    """Magnitude of the phaseless CFC filter: |H(f)|² of the 2-pole section.

    The forward and backward passes multiply the section's response H by its conjugate.

    Parameters
    ----------
    cfc : {60, 180, 600, 1000}
        Channel frequency class (SAE J211).
    fs : float
        Sample rate, Hz.
    f : numpy.ndarray
        Frequencies at which to evaluate the response, Hz.

    Returns
    -------
    numpy.ndarray
        The gain at each frequency, dB (about −3 dB at F_N).
    """
    b, a = cfc_coefficients(cfc, fs)
    _, h = freqz(b, a, worN=np.asarray(f, dtype=float), fs=fs)
    return 20.0 * np.log10(np.abs(h) ** 2)


def cfc_filter(
    a: np.ndarray, cfc: int = 60, fs: float | None = None, t: np.ndarray | None = None
) -> np.ndarray:
    """Filter a record with SAE J211 channel frequency class ``cfc`` (zero phase).

    End handling: odd reflection over 1.5/CFC s at each end (module docstring).

    Parameters
    ----------
    a : numpy.ndarray
        The record's samples (any unit; the filter is linear), equally spaced in time.
    cfc : {60, 180, 600, 1000}
        Channel frequency class (SAE J211).
    fs : float, optional
        Sample rate, Hz; give it or ``t``.
    t : numpy.ndarray, optional
        Time column, s, equally spaced; the sample rate is read from it.

    Returns
    -------
    numpy.ndarray
        The filtered samples, in the unit of ``a``.
    """
    x = np.asarray(a, dtype=float)
    if t is not None:
        tt = np.asarray(t, dtype=float)
        _check_record(tt, x, "cfc filter")
        fs = 1.0 / float(np.mean(np.diff(tt)))
    elif fs is None:
        raise ValueError("cfc filter: give the sample rate fs (Hz) or the time column t")
    else:
        _check_record(np.arange(x.size) / fs, x, "cfc filter")
    return _filt(x, _check_cfc(cfc), float(fs))


def read_record(
    source: Any, fs: float | None = None, g: float = G0
) -> tuple[np.ndarray, np.ndarray]:
    """A record as (t, a) in SI, checked for J211 filtering (equal steps, 16 samples or more).

    Parameters
    ----------
    source : str, Path, array_like or tuple
        A CSV path (units in the header, via :func:`seatopt.pulses.from_csv`), an array of
        decelerations (m/s²) sampled at ``fs``, or a (t, a) pair (s, m/s²).
    fs : float, optional
        Sample rate of an array record, Hz.
    g : float
        Standard gravity, m/s² per g, for a CSV column in g.

    Returns
    -------
    t : numpy.ndarray
        Sample times, s.
    a : numpy.ndarray
        Floor deceleration, m/s².
    """
    if isinstance(source, str | Path):
        rec = from_csv(source, g=g)
        t, a = rec.time, rec.values
    elif isinstance(source, tuple) and len(source) == 2:
        t, a = (np.asarray(s, dtype=float) for s in source)
    else:
        a = np.asarray(source, dtype=float)
        if fs is None or not (math.isfinite(fs) and fs > 0):
            raise ValueError("records: an array record needs a positive sample rate fs (Hz)")
        t = np.arange(a.size) / fs
    _check_record(np.asarray(t, float), np.asarray(a, float))
    return np.asarray(t, float), np.asarray(a, float)


# --------------------------------------------------------------------------- the model


def _trap(t, amp, start, rise, dwell, decay):
    return Trapezoid(amp, rise, dwell, decay, "linear", start)(t) if amp > 0 else 0.0 * t


def _hsine(t, amp, start, width):
    return HalfSine(amp, width, start)(t) if amp > 0 else 0.0 * t


def _model(p: np.ndarray, t: np.ndarray, k: int) -> np.ndarray:
    y = _trap(t, *p[:5])
    for i in range(k):
        y = y + _hsine(t, *p[5 + 3 * i : 8 + 3 * i])
    return y


@dataclass
class FitResult:
    """The identified pulse (NACA Report 1332, Fig. 1 as a tool).

    Parameters
    ----------
    pulse : Composite
        Trapezoid base plus half-sine secondaries, times from the base pulse's onset.
    t0 : float
        Record time of the base onset (s): ``pulse(t − t0)`` overlays the record.
    base : Trapezoid
        The base pulse, in ``pulse``'s time.
    secondaries : list of HalfSine
        The secondary pulses kept, in ``pulse``'s time, by start.
    residual : float
        RMS of (filtered record − filtered model), m/s².
    delta_v_record : float
        ∫a dt of the filtered record, m/s.
    delta_v_fit : float
        ∫a dt of the fitted pulse, m/s (Eq. 6a per component).
    bic : dict of int to float
        Bayesian information criterion against the number of secondaries tried (the
        cardinality rule picks the least).
    t : numpy.ndarray
        The record's sample times, s.
    raw : numpy.ndarray
        The record's deceleration as read, m/s².
    filtered : numpy.ndarray
        The record's deceleration filtered at ``cfc``, m/s².
    cfc : int
        Channel frequency class of the filter applied before the fit.
    """

    pulse: Composite
    t0: float
    base: Trapezoid
    secondaries: list[HalfSine]
    residual: float
    delta_v_record: float
    delta_v_fit: float
    bic: dict[int, float]
    t: np.ndarray
    raw: np.ndarray
    filtered: np.ndarray
    cfc: int

    def model(self, t: np.ndarray) -> np.ndarray:
        """The fitted pulse on the record's time axis.

        Parameters
        ----------
        t : numpy.ndarray
            Record times, s.

        Returns
        -------
        numpy.ndarray
            The fitted pulse's deceleration at ``t``, m/s².
        """
        return self.pulse(np.asarray(t) - self.t0)

    def to_toml(self, g: float = G0) -> str:
        """A ``[pulse]`` table for problem files (docs/problem-format.md).

        Parameters
        ----------
        g : float
            Standard gravity, m/s² per g: peaks are written in g.

        Returns
        -------
        str
            TOML text: the base trapezoid and one ``[[pulse.secondary]]`` per secondary,
            headed by comments on the fit's filter, onset, ΔV and residual.
        """
        b = self.base
        lines = [
            f"# identified from a record: CFC {self.cfc}, base onset at {self.t0:.6g} s,",
            f"# ΔV {self.delta_v_fit:.4g} m/s (record {self.delta_v_record:.4g} m/s), "
            f"RMS residual {self.residual / g:.3g} g",
            "[pulse]",
            'kind = "trapezoid"',
            f'peak = "{b.amplitude / g:.6g} g"',
            f'rise = "{b.rise:.6g} s"',
            f'dwell = "{b.dwell:.6g} s"',
            f'decay = "{b.decay:.6g} s"',
            f'shape = "{b.shape}"',
        ]
        for s in self.secondaries:
            lines += [
                "",
                "[[pulse.secondary]]",
                f'peak = "{s.amplitude / g:.6g} g"',
                f'duration = "{s.width:.6g} s"',
                f'start = "{s.start:.6g} s"',
            ]
        return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- sparse fit


def _atoms(t: np.ndarray, t_lo: float, t_hi: float):
    """Unit trapezoid and half-sine atoms over the record's active span [t_lo, t_hi]."""
    span = t_hi - t_lo
    params: list[tuple[str, *tuple[float, ...]]] = []  # ("trap", ...) or ("sine", ...)
    cols: list[np.ndarray] = []
    for frac in np.linspace(-0.1, 0.2, 7):
        s0 = max(t_lo + frac * span, float(t[0]))
        for total in np.linspace(0.6, 1.2, 7) * span:
            for rf in (0.1, 0.2, 0.3, 0.45):
                r = rf * total
                params.append(("trap", s0, r, total - 2 * r, r))
                cols.append(_trap(t, 1.0, s0, r, total - 2 * r, r))
    for w in np.geomspace(0.03 * span, 0.3 * span, 6):
        for s0 in np.arange(t_lo - 0.5 * w, t_hi - 0.5 * w, w / 3):
            if s0 >= t[0]:
                params.append(("sine", float(s0), float(w)))
                cols.append(_hsine(t, 1.0, s0, w))
    return params, np.stack(cols, axis=1)


def _filt(x: np.ndarray, cfc: int, fs: float) -> np.ndarray:
    b, den = cfc_coefficients(cfc, fs)
    pad = min(int(math.ceil(1.5 / cfc * fs)), x.shape[0] - 1)
    return filtfilt(b, den, x, axis=0, padtype="odd", padlen=pad)


def _sparse_fit(t, y, fs, cfc, t_lo, t_hi):
    """Non-negative, ΔV-weighted L1 fit of the filtered atoms (cvxpy, Clarabel)."""
    params, D = _atoms(t, t_lo, t_hi)
    Df = _filt(D, cfc, fs)
    w = np.maximum(D.sum(axis=0) / fs, 1e-12)  # ΔV of each unit atom
    scale = max(float(np.max(np.abs(y))), 1e-12)
    yy, m = y / scale, y.size
    lam = 0.05 * max(float(np.max(2.0 / m * (Df.T @ yy) / w)), 1e-12)
    # ‖D c − y‖² = cᵀ(DᵀD)c − 2(Dᵀy)ᵀc + ‖y‖²: a small dense QP in the atoms' space
    gram = cp.psd_wrap(Df.T @ Df / m)
    c = cp.Variable(D.shape[1], nonneg=True)
    obj = cp.quad_form(c, gram) - 2.0 / m * (Df.T @ yy) @ c + lam * (w @ c)
    cp.Problem(cp.Minimize(obj)).solve(solver="CLARABEL")
    return params, np.maximum(np.asarray(c.value), 0.0) * scale, w


def _candidates(params, coef, w, max_k):
    """Base guess (strongest trapezoid atom, total trapezoid amplitude) and secondaries."""
    contrib = coef * w
    trap = [i for i, p in enumerate(params) if p[0] == "trap"]
    base = None
    if trap and max(contrib[i] for i in trap) > 0:
        best = max(trap, key=lambda i: contrib[i])
        amp = sum(contrib[i] for i in trap) / w[best]
        base = [amp, *params[best][1:]]
    sine = sorted(
        (i for i, p in enumerate(params) if p[0] == "sine" and contrib[i] > 0),
        key=lambda i: -coef[i],
    )
    chosen: list[list[float]] = []
    for i in sine:
        _, s0, wd = params[i]
        centre = s0 + wd / 2
        if any(abs(centre - (q[1] + q[2] / 2)) < 0.5 * max(q[2], wd) for q in chosen):
            continue
        chosen.append([float(coef[i]), s0, wd])
        if len(chosen) == max_k:
            break
    return base, chosen


# --------------------------------------------------------------------------- refinement


def _delta_v(p: np.ndarray, k: int) -> float:
    """Exact ΔV of the model: A(dwell + (rise + decay)/2) + Σ 2AT/π (Eq. 6a)."""
    dv = p[0] * (p[3] + 0.5 * (p[2] + p[4]))
    return dv + sum(2.0 * p[5 + 3 * i] * p[7 + 3 * i] / math.pi for i in range(k))


def _refine(t, y, fs, cfc, base, secs, dv_rec):
    k = len(secs)
    p0 = np.array(base + [v for s in secs for v in s], dtype=float)
    span = t[-1] - t[0]
    lo = np.array([0.0, t[0], 1e-4, 0.0, 1e-4] + [0.0, t[0], 2e-3] * k)
    hi = np.array([np.inf, t[-1], span, span, span] + [np.inf, t[-1], span] * k)
    p0 = np.clip(p0, lo + 1e-9, hi - 1e-9)
    scale = max(float(np.max(np.abs(y))), 1e-12)
    n = y.size

    def resid(p):
        f = _filt(_model(p, t, k), cfc, fs)
        return np.append((f - y) / scale, math.sqrt(n) * (_delta_v(p, k) - dv_rec) / dv_rec)

    sol = least_squares(resid, p0, bounds=(lo, hi), x_scale="jac", max_nfev=300)
    rss = float(np.sum((sol.fun[:-1] * scale) ** 2))
    bic = n * math.log(max(rss / n, 1e-300)) + (5 + 3 * k) * math.log(n)
    return sol.x, bic


def fit_pulse(
    t: Any,
    a: Any = None,
    cfc: int = 60,
    fs: float | None = None,
    max_secondaries: int = 3,
    threshold: float = 0.02,
    prune: float = 0.05,
) -> FitResult:
    """Identify a base trapezoid and secondary half-sines in a crash record (Fig. 1).

    Parameters
    ----------
    t, a : array_like
        Time (s, equally spaced, increasing) and floor deceleration (m/s²).  ``t`` may also
        be a CSV path (``a`` omitted), or ``a`` an array with ``fs`` given and ``t=None``.
    cfc : {60, 180, 600, 1000}
        Channel frequency class of the J211 filter applied before the fit.
    fs : float, optional
        Sample rate (Hz) of an array record given without a time column.
    max_secondaries : int
        Most secondary half-sines tried by the BIC cardinality rule.
    threshold : float
        The record's active span is where the filtered deceleration exceeds this fraction
        of its peak (it places the dictionary's atoms).
    prune : float
        Secondaries whose fitted peak is below this fraction of the base peak are dropped
        from the result (they are reported in neither ``pulse`` nor the TOML).

    Returns
    -------
    FitResult
        The identified pulse, its onset in the record's time, the residual, ΔV of record
        and fit, and the record as read and as filtered.

    Raises
    ------
    ValueError
        NaN, a time column that does not increase strictly, unequal steps, too few samples
        (< 16), a sample rate below 6 × F_N of the class, or no positive pulse.

    Notes
    -----
    The fit works on the filtered record resampled (every q-th sample) to at least
    10 × F_N, ample for a CFC-filtered signal, with the model filtered at that rate.
    """
    cfc = _check_cfc(cfc)
    if a is None:
        tt, aa = read_record(t)
    elif t is None:
        tt, aa = read_record(a, fs=fs)
    else:
        tt, aa = read_record((t, a))
    # The fit works from the record's first sample as time zero (a record with pre-trigger
    # samples starts before it); the onset is then reported in the record's own time.
    origin = float(tt[0])
    tt = tt - origin
    fs_rec = 1.0 / float(np.mean(np.diff(tt)))
    _check_rate(fs_rec, cfc)
    y = cfc_filter(aa, cfc, fs=fs_rec)
    peak = float(np.max(y))
    if not peak > 0:
        raise ValueError("records: the filtered record has no positive deceleration to fit")
    if -float(np.min(y)) > peak:
        raise ValueError(
            f"records: the record is mostly negative (least {np.min(y) / G0:.3g} g, largest "
            f"{peak / G0:.3g} g): decelerations are positive in seatopt; flip its sign"
        )
    active = np.flatnonzero(y > threshold * peak)
    t_lo, t_hi = float(tt[active[0]]), float(tt[active[-1]])
    q = max(1, int(fs_rec // (10.0 * F_N[cfc])))
    td, yd, fsd = tt[::q], y[::q], fs_rec / q
    dv_rec = float(np.trapezoid(y, tt))
    params, coef, w = _sparse_fit(td, yd, fsd, cfc, t_lo, t_hi)
    base, secs = _candidates(params, coef, w, max_secondaries)
    if base is None:
        span = t_hi - t_lo
        base = [peak, t_lo, 0.2 * span, 0.6 * span, 0.2 * span]
    fits, bic = {}, {}
    for k in range(len(secs) + 1):
        fits[k], bic[k] = _refine(td, yd, fsd, cfc, base, secs[:k], dv_rec)
    k = min(bic, key=bic.__getitem__)
    fit = _result(fits[k], k, tt, aa, y, fs_rec, cfc, dv_rec, bic, prune)
    return replace(fit, t=fit.t + origin, t0=fit.t0 + origin)


def _result(p, k, t, raw, y, fs, cfc, dv_rec, bic, prune) -> FitResult:
    t0 = float(p[1])
    base = Trapezoid(float(p[0]), float(p[2]), float(p[3]), float(p[4]), "linear", 0.0)
    secs = []
    for i in range(k):
        amp, s0, wd = (float(v) for v in p[5 + 3 * i : 8 + 3 * i])
        if amp > prune * base.amplitude:
            secs.append(HalfSine(amp, wd, max(s0 - t0, 0.0)))
    secs.sort(key=lambda s: s.start)
    pulse = Composite(base, tuple(secs))
    resid = _filt(pulse(t - t0), cfc, fs) - y
    return FitResult(
        pulse=pulse,
        t0=t0,
        base=base,
        secondaries=secs,
        residual=float(np.sqrt(np.mean(resid**2))),
        delta_v_record=dv_rec,
        delta_v_fit=float(pulse.delta_v),
        bic=bic,
        t=t,
        raw=raw,
        filtered=y,
        cfc=cfc,
    )


# --------------------------------------------------------------------------- plot


def plot_fit(fit: FitResult, title: str = "", g: float = G0):
    """Raw, filtered and fitted record with the fitted components.

    Parameters
    ----------
    fit : FitResult
        A result of :func:`fit_pulse`.
    title : str
        The figure's title (default: the fit's ΔV and residual).
    g : float
        Standard gravity, m/s² per g: decelerations are plotted in g.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (Agg backend, nothing shown).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 5.5), constrained_layout=True)
    ms = fit.t * 1e3
    ax.plot(ms, fit.raw / g, color="0.75", lw=0.8, label="raw record")
    ax.plot(ms, fit.filtered / g, color="k", lw=1.6, label=f"filtered, CFC {fit.cfc}")
    ax.plot(ms, fit.model(fit.t) / g, color="C3", lw=1.8, ls="--", label="fitted pulse")
    ax.plot(ms, fit.base(fit.t - fit.t0) / g, color="C0", lw=1.2, label="base trapezoid")
    for i, s in enumerate(fit.secondaries):
        ax.plot(ms, s(fit.t - fit.t0) / g, color="C2", lw=1.2, label=f"secondary {i + 1}")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("floor deceleration (g)")
    ax.set_title(
        title
        or f"Pulse identification: ΔV {fit.delta_v_fit:.2f} m/s (record "
        f"{fit.delta_v_record:.2f} m/s), RMS residual {fit.residual / g:.2f} g"
    )
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    return fig


MAX_FIT_SECONDARIES = 8
"""The most secondary pulses a fit tries: the report's model has one or two on a base."""
