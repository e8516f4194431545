r"""Numerical time responses of Eq. (7) and, independently, of Eq. (3) of [1]_.

Both integrate with `scipy.integrate.solve_ivp` (DOP853 by default, with tight
tolerances) and return a frozen `TimeResponse` in physical units.  Parameters
may be arrays: the oscillators are then integrated together as one system and
the response has the broadcast shape of the parameters followed by the time axis;
the tolerances hold for each oscillator as if it were integrated alone.

References
----------
.. [1] B. Kalita and S. K. Dwivedy, Eqs. (3) and (7).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from pamdyn import _timegrid, _validate
from pamdyn.oscillator import NondimensionalOscillator
from pamdyn.pressure import HarmonicPressure
from pamdyn.system import PAMSystem

__all__ = ["DEFAULT_ATOL", "DEFAULT_RTOL", "TimeResponse", "simulate", "simulate_physical"]

#: Default relative tolerance of the integrations.
DEFAULT_RTOL = 1e-11
#: Default absolute tolerance, in metres (scaled to the length unit for Eq. 7).
DEFAULT_ATOL = 1e-14

#: How the motion starts: ``"equilibrium"`` (at rest at the mean position
#: :math:`\varepsilon f_1`, the default), ``"rest"`` (at rest at the unstressed
#: position x = 0) or an explicit ``(x0, v0)`` in m and m/s.
InitialState = Literal["equilibrium", "rest"] | tuple[float, float]

_FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class TimeResponse:
    r"""A numerical time response in physical units.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time in s; shape (..., n) for a family of oscillators with different
        time scales :math:`\omega_0` integrated in τ.
    tau : ndarray, shape (n,)
        Nondimensional time :math:`\tau = \omega_0 t`; shape (..., n) for a
        family with different :math:`\omega_0` integrated in t.
    x : ndarray, shape (..., n)
        Displacement from the unstressed position, in m.
    v : ndarray, shape (..., n)
        Velocity in m/s.
    oscillator : NondimensionalOscillator
        The Eq. (7) coefficients and scales of the run.
    equation : {"Eq. (7)", "Eq. (3)"}
        The equation that was integrated.
    initial : str
        How the motion started (see `InitialState`).
    method, rtol, atol : str, float, float
        Integrator options; `atol` in m.
    status : int
        0 on success, otherwise the `solve_ivp` status.
    message : str
        The integrator's message.
    system, pressure : PAMSystem or None, HarmonicPressure or None
        The physical inputs, when the run was built from them.
    """

    t: _FloatArray
    tau: _FloatArray
    x: _FloatArray
    v: _FloatArray
    oscillator: NondimensionalOscillator
    equation: Literal["Eq. (7)", "Eq. (3)"]
    initial: str
    method: str
    rtol: float
    atol: float
    status: int
    message: str
    system: PAMSystem | None = field(default=None)
    pressure: HarmonicPressure | None = field(default=None)

    @property
    def success(self) -> bool:
        """True if the integration reached the end of the time span."""
        return self.status == 0

    @property
    def x_nd(self) -> _FloatArray:
        """Displacement in units of the length scale (the x of Eq. 7)."""
        return np.asarray(self.x / np.asarray(self.oscillator.length)[..., None])

    @property
    def v_nd(self) -> _FloatArray:
        r"""Velocity :math:`dx/d\tau` in units of the length scale."""
        osc = self.oscillator
        return np.asarray(self.v / (np.asarray(osc.length) * np.asarray(osc.omega0))[..., None])


def _tolerances(rtol: float, atol: float) -> tuple[float, float]:
    """Return validated ``(rtol, atol)``; `atol` in m (0 or NaN would hang `solve_ivp`)."""
    return float(_validate.positive("rtol", rtol)), float(_validate.positive("atol", atol, "m"))


def _integrate(
    accel: Callable[[float, _FloatArray, _FloatArray], _FloatArray],
    x0: _FloatArray,
    v0: _FloatArray,
    t_eval: _FloatArray,
    *,
    method: str,
    rtol: float,
    atol_x: float,
    atol_v: float,
) -> tuple[_FloatArray, _FloatArray, _FloatArray, int, str]:
    """Integrate x'' = accel(t, x, v) for all broadcast oscillators together.

    The tolerances hold for each oscillator as if it were integrated alone
    (see `pamdyn._timegrid.family_tolerances`).
    """
    from scipy.integrate import solve_ivp

    shape = x0.shape
    n = int(np.prod(shape, dtype=np.int64))

    def rhs(t: float, y: _FloatArray) -> _FloatArray:
        x = y[:n].reshape(shape)
        v = y[n:].reshape(shape)
        a = np.broadcast_to(accel(t, x, v), shape)
        return np.concatenate((v.reshape(-1), a.reshape(-1)))

    y0 = np.concatenate((x0.reshape(-1), v0.reshape(-1))).astype(np.float64)
    r, atol = _timegrid.family_tolerances(
        rtol, np.concatenate((np.full(n, atol_x), np.full(n, atol_v))), n
    )
    span = (0.0, float(t_eval[-1]))
    sol = solve_ivp(rhs, span, y0, method=method, t_eval=t_eval, rtol=r, atol=atol)
    nt = sol.t.size
    x = sol.y[:n].reshape((*shape, nt))
    v = sol.y[n:].reshape((*shape, nt))
    return sol.t, x, v, int(sol.status), str(sol.message)


def _response(
    osc: NondimensionalOscillator,
    *,
    t: _FloatArray,
    tau: _FloatArray,
    x: _FloatArray,
    v: _FloatArray,
    equation: Literal["Eq. (7)", "Eq. (3)"],
    run: tuple[str, str, float, float, int, str],
    raise_on_failure: bool,
    system: PAMSystem | None = None,
    pressure: HarmonicPressure | None = None,
) -> TimeResponse:
    """Build the read-only `TimeResponse`; raise if asked and the run failed.

    `run` is ``(initial label, method, rtol, atol [m], status, message)``.
    """
    label, method, rtol, atol, status, message = run
    result = TimeResponse(
        t=t,
        tau=tau,
        x=x,
        v=v,
        oscillator=osc,
        equation=equation,
        initial=label,
        method=method,
        rtol=float(rtol),
        atol=float(atol),
        status=status,
        message=message,
        system=system,
        pressure=pressure,
    )
    for arr in (result.t, result.tau, result.x, result.v):
        arr.setflags(write=False)
    if raise_on_failure and not result.success:
        raise RuntimeError(
            f"integration of {result.equation} failed (status {result.status}): "
            f"{result.message}. Loosen `rtol`/`atol` or shorten the span."
        )
    return result


def _eq7_response(
    osc: NondimensionalOscillator,
    tau: _FloatArray,
    x: _FloatArray,
    v: _FloatArray,
    run: tuple[str, str, float, float, int, str],
    raise_on_failure: bool,
) -> TimeResponse:
    """`_response` of an Eq. (7) run: x, dx/dτ in units of L scaled to m, m/s, t in s."""
    L = np.asarray(osc.length)
    w0 = np.asarray(osc.omega0)
    return _response(
        osc,
        t=_timegrid.rescale_time(tau, 1.0 / w0),
        tau=tau,
        x=x * L[..., None],
        v=v * (L * w0)[..., None],
        equation="Eq. (7)",
        run=run,
        raise_on_failure=raise_on_failure,
    )


def simulate(
    oscillator: NondimensionalOscillator,
    *,
    tau_end: float | None = None,
    periods: float | None = None,
    samples_per_period: int = 64,
    initial: InitialState = "equilibrium",
    method: str = "DOP853",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    raise_on_failure: bool = True,
) -> TimeResponse:
    r"""Integrate Eq. (7) of [1]_ numerically.

    .. math::

        \ddot x = \varepsilon(f_1 + f_2\sin\Omega\tau) - 2\varepsilon\mu\dot x
        - \left[1 + \varepsilon(p_1\sin\Omega\tau + p_2\cos 2\Omega\tau)\right]x

    Parameters
    ----------
    oscillator : NondimensionalOscillator
        Coefficients and scales; array coefficients are integrated together.
    tau_end : float, optional
        End of the span in τ.  Give this or `periods`.
    periods : float, optional
        Length of the span in excitation periods :math:`2\pi/\Omega`.
    samples_per_period : int, optional
        Output samples per (shortest) excitation period; default 64.
    initial : {"equilibrium", "rest"} or (float, float), optional
        Start at rest at the mean position :math:`\varepsilon f_1 L` (default),
        at rest at the unstressed position, or at ``(x0 [m], v0 [m/s])``.
    method : str, optional
        `solve_ivp` method; default ``"DOP853"``.  ``"monodromy"`` integrates one
        period only (fundamental matrix and particular solution, DOP853 at
        `rtol`) and assembles every later time from powers of the monodromy
        matrix: exact for this linear periodic equation and much faster over long
        spans (see `pamdyn.propagate`).
    rtol : float, optional
        Relative tolerance; default `DEFAULT_RTOL`.
    atol : float, optional
        Absolute tolerance on displacement in m (and on velocity in m/s scaled by
        :math:`\omega_0`); default `DEFAULT_ATOL`.
    raise_on_failure : bool, optional
        Raise `RuntimeError` if the integrator fails (default); otherwise return
        the partial result with its `status` and `message`.

    Returns
    -------
    TimeResponse
        Time in s and τ, displacement in m, velocity in m/s.

    Examples
    --------
    >>> from pamdyn import PAMSystem, NondimensionalOscillator
    >>> system = PAMSystem.from_paper()
    >>> p = system.tuned_pressure(mean=30e3, amplitude=7e3, frequency_ratio=1.0)
    >>> r = simulate(NondimensionalOscillator.from_system(system, p), periods=5)
    >>> r.x.shape, r.success
    ((321,), True)
    """
    if method == "monodromy":  # one period + powers of the monodromy (pamdyn.propagate)
        from pamdyn.propagate import simulate_monodromy

        return simulate_monodromy(
            oscillator,
            tau_end=tau_end,
            periods=periods,
            samples_per_period=samples_per_period,
            initial=initial,
            rtol=rtol,
            atol=atol,
            raise_on_failure=raise_on_failure,
        )
    osc = oscillator
    r_tol, a_tol = _tolerances(rtol, atol)
    tau_stop = _timegrid.end_time(tau_end, periods, osc.period, "tau_end")
    grid = _timegrid.sample_grid(tau_stop, osc.period, samples_per_period)
    label, x0, v0 = _timegrid.eq7_initial_state(osc, initial)
    e = np.asarray(osc.eps)
    mu, p1, p2 = np.asarray(osc.mu), np.asarray(osc.p1), np.asarray(osc.p2)
    f1, f2, W = np.asarray(osc.f1), np.asarray(osc.f2), np.asarray(osc.Omega)

    def accel(tau: float, x: _FloatArray, v: _FloatArray) -> _FloatArray:
        s = np.sin(W * tau)
        k = 1.0 + e * (p1 * s + p2 * np.cos(2.0 * W * tau))
        return np.asarray(e * (f1 + f2 * s) - 2.0 * e * mu * v - k * x)  # Eq. (7)

    atol_nd = float(np.min(a_tol / np.asarray(osc.length)))
    tau, x, v, status, message = _integrate(
        accel, x0, v0, grid, method=method, rtol=r_tol, atol_x=atol_nd, atol_v=atol_nd
    )
    run = (label, method, r_tol, a_tol, status, message)
    return _eq7_response(osc, tau, x, v, run, raise_on_failure)


def simulate_physical(
    system: PAMSystem,
    pressure: HarmonicPressure,
    *,
    t_end: float | None = None,
    periods: float | None = None,
    samples_per_period: int = 64,
    initial: InitialState = "equilibrium",
    method: str = "DOP853",
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    eps: float | None = None,
    raise_on_failure: bool = True,
) -> TimeResponse:
    """Integrate the dimensional Eq. (3) of [1]_ with the muscle force of Eq. (2).

    The muscle force is evaluated at the instantaneous pressure (see
    `PAMSystem.acceleration`), independently of the harmonic expansion that
    leads to Eq. (7); `simulate` and `simulate_physical` agree to the
    integration tolerance, which is a check of that expansion.

    Parameters
    ----------
    system, pressure : PAMSystem, HarmonicPressure
        The physical system and its pressure input (arrays broadcast).
    t_end : float, optional
        End of the span in s.  Give this or `periods`.
    periods : float, optional
        Length of the span in excitation periods.
    samples_per_period, initial, method, rtol, atol, raise_on_failure
        As in `simulate`.
    eps : float, optional
        Bookkeeping parameter of the `oscillator` attached to the result
        (see `NondimensionalOscillator.from_system`).

    Returns
    -------
    TimeResponse
        Time in s and τ, displacement in m, velocity in m/s.
    """
    if method == "monodromy":
        raise ValueError(
            "`method='monodromy'` integrates Eq. (7) only; use `simulate` with "
            "`NondimensionalOscillator.from_system(system, pressure)`, or a `solve_ivp` "
            "method here."
        )
    r_tol, a_tol = _tolerances(rtol, atol)
    osc = NondimensionalOscillator.from_system(system, pressure, eps=eps)
    t_stop = _timegrid.end_time(t_end, periods, pressure.period, "t_end")
    grid = _timegrid.sample_grid(t_stop, pressure.period, samples_per_period)
    shape = np.broadcast_shapes(osc.shape, np.shape(system.mass), np.shape(system.stiffness))
    x_eq = np.broadcast_to(np.asarray(system.static_equilibrium(pressure)), shape)
    label, x0, v0 = _timegrid.initial_state(initial, x_eq.astype(np.float64))
    w0 = np.asarray(osc.omega0)

    def accel(t: float, x: _FloatArray, v: _FloatArray) -> _FloatArray:
        return np.asarray(system.acceleration(t, x, v, pressure))  # Eq. (3)

    t, x, v, status, message = _integrate(
        accel,
        np.asarray(x0, dtype=np.float64),
        np.asarray(v0, dtype=np.float64),
        grid,
        method=method,
        rtol=r_tol,
        atol_x=a_tol,
        atol_v=float(a_tol * np.min(w0)),
    )
    return _response(
        osc,
        t=t,
        tau=_timegrid.rescale_time(t, w0),
        x=x,
        v=v,
        equation="Eq. (3)",
        run=(label, method, r_tol, a_tol, status, message),
        raise_on_failure=raise_on_failure,
        system=system,
        pressure=pressure,
    )
