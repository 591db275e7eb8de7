"""The shock response spectrum of a sampled record (fsilib.spectra, sweep(excitation=...), sweep --excitation).

Each expectation has its own reason:

* the sine shock of Eq. (63) sampled with step h ≤ 0.01 must give the sine-shock curves of today's
  sweep, and the difference must be the interpolation error the record predicts (the leading h² term
  of linear interpolation of a smooth signal: a second theory, not the record's own output);
* in vacuo, the spectrum of a measured-like record must agree with an independent time integration
  of the base-excited modal equations q_n'' + ω_n² q_n = −φ_n⁰ ẍ_i(t) (scipy solve_ivp, DOP853,
  rtol 1e-11), with λ_n from the characteristic equation and φ_n⁰ = ∫φ_n by quadrature;
* bad records end the command line with exit code 2 and one line naming the file and line.
"""
import json
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

from fsilib import beam, cases, fluids
from fsilib.__main__ import main
from fsilib.records import make_record, read_record
from fsilib.spectra import record_shock, record_window
from fsilib.sweeps import sweep

ROOT = Path(__file__).resolve().parents[1]
P = cases.FIG2
QUANTITIES = ("max_tip_acceleration_ratio", "max_tip_displacement")


def sampled_sine(h):
    """½ sin t on [0, 2π] sampled with a step ≤ h, the last sample at 2π (Eq. 63)."""
    K = int(np.ceil(2 * np.pi / h))
    t = np.linspace(0.0, 2 * np.pi, K + 1)
    return make_record(t, 0.5 * np.sin(t), name="sampled sine shock")


def _agrees_to_prediction(record_value, sine_value, predicted, errors):
    """|Δ| is the predicted interpolation error to its O(h⁴) rest (5 %), beyond the numerical estimates."""
    diff = abs(record_value - sine_value)
    assert abs(diff - predicted) <= 0.05 * predicted + errors, (record_value, sine_value, predicted, errors)


@pytest.mark.parametrize("fluid", ["vacuo", "potential"])
@pytest.mark.parametrize("quantity", QUANTITIES)
def test_sampled_sine_reproduces_the_sine_curve_to_its_predicted_interpolation_error(fluid, quantity):
    W = np.array([0.1, 0.3, 1.0, 3.0])
    kw = dict(M=P["M"], alpha=P["alpha"], gamma=P["gamma"], quantity=quantity, executor="serial", progress=False)
    sine = sweep(fluid, "W", W, **kw)
    rec = sweep(fluid, "W", W, excitation=sampled_sine(0.01), **kw)
    for i in range(W.size):
        errors = float(rec.error_estimate[i] + sine.error_estimate[i])
        _agrees_to_prediction(float(rec[i]), float(sine[i]), float(rec.interpolation_estimate[i]), errors)
        # the prediction is the h² effect, far above the numerical estimates
        assert rec.interpolation_estimate[i] > 1e3 * errors


def test_interpolation_error_falls_like_h_squared():
    fluid = fluids.Potential(P["alpha"], P["gamma"])
    a, b = (record_shock(fluid, 0.3, P["M"], sampled_sine(h)) for h in (0.02, 0.01))
    for q in QUANTITIES:
        ratio = a.interpolation_estimate[q] / b.interpolation_estimate[q]
        h_ratio = (2 * np.pi / np.ceil(2 * np.pi / 0.02)) / (2 * np.pi / np.ceil(2 * np.pi / 0.01))
        assert abs(ratio / h_ratio**2 - 1) < 0.05


@pytest.mark.parametrize("fluid,kw,N", [("viscous", {"beta": 1000.0}, 6), ("acoustic", {"Omega": 1.0}, 4)])
def test_sampled_sine_with_memory(fluid, kw, N):
    from fsilib.responses import solve_shock

    model = fluids.from_name(fluid, alpha=P["alpha"], gamma=P["gamma"], **kw)
    res = record_shock(model, 1.0, P["M"], sampled_sine(0.01), N=N)
    ref = solve_shock(model, 1.0, P["M"], N=N)
    for q in QUANTITIES:
        _agrees_to_prediction(getattr(res, q), getattr(ref, q), res.interpolation_estimate[q],
                              res.error_estimate[q] + ref.error_estimate[q])


# ---------------------------------------------------------------------------------------------
# in vacuo: an independent time integration of the modal equations
# ---------------------------------------------------------------------------------------------
def _lambda(n):
    """n-th root of 1 + cos λ cosh λ = 0 (Eq. 5), bracketed around (n − ½)π."""
    g = lambda x: np.cos(x) + 1 / np.cosh(x)
    return scipy.optimize.brentq(g, (n - 0.5) * np.pi - 0.5, (n - 0.5) * np.pi + 0.5, xtol=1e-15, rtol=1e-15)


def _integrated_maxima(record, W, N):
    """(max|x(1,t)|, max|ẍ_a(1,t)|) over the record's window by solve_ivp of the in vacuo modal ODEs."""
    lam = np.array([_lambda(n) for n in range(1, N + 1)])
    omega = W * lam**2
    phi1 = np.array([beam.mode_shape(n, 1.0) for n in range(1, N + 1)])
    phi0 = np.array([scipy.integrate.quad(lambda z, n=n: beam.mode_shape(n, z), 0, 1, epsabs=1e-14, epsrel=1e-13)[0]
                     for n in range(1, N + 1)])
    t_end = record_window(W, record.end)

    def rhs(t, y):
        q, v = y[:N], y[N:]
        return np.concatenate([v, -omega**2 * q - phi0 * record.acceleration(np.array([t]))[0]])

    breaks = np.concatenate([record.t[record.t < t_end], [t_end]])
    y = np.zeros(2 * N)
    pieces = []  # (dense solution, sampled times) of each interval between knots
    for a, b in zip(breaks[:-1], breaks[1:]):
        # one integration per interval: the forcing is linear inside, its kinks fall on the ends
        sol = scipy.integrate.solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-11, atol=1e-14,
                                        dense_output=True, max_step=np.pi / omega[-1])
        y = sol.y[:, -1]
        pieces.append((sol.sol, np.linspace(a, b, max(3, int(60 * omega[-1] * (b - a) / (2 * np.pi)) + 2))))

    x = lambda f, s: phi1 @ f(s)[:N]
    acc = lambda f, s: phi1 @ (-omega[:, None] ** 2 * f(s)[:N].reshape(N, -1) - np.outer(phi0, record.acceleration(np.atleast_1d(s)))) \
        + record.acceleration(np.atleast_1d(s))

    def maximum(value):  # the largest sample of each interval, refined by Brent's method on the dense output
        best = 0.0
        for f, tt in pieces:
            vals = np.abs(np.ravel(value(f, tt)))
            i = int(np.argmax(vals))
            lo, hi = tt[max(i - 1, 0)], tt[min(i + 1, tt.size - 1)]
            r = scipy.optimize.minimize_scalar(lambda s: -abs(float(np.ravel(value(f, s))[0])), bounds=(lo, hi),
                                               method="bounded", options={"xatol": 1e-13})
            best = max(best, vals[i], -r.fun)
        return best

    return maximum(x), maximum(acc)


@pytest.mark.parametrize("W", [0.3, 2.0])
def test_in_vacuo_spectrum_agrees_with_time_integration(W):
    record = read_record(ROOT / "examples" / "measured_shock.csv")
    N = 4
    res = record_shock(fluids.InVacuo(), W, 0.125, record, N=N)
    x_ref, a_ref = _integrated_maxima(record, W, N)
    assert abs(res.max_tip_displacement - x_ref) <= 1e-8 * x_ref
    assert abs(res.max_tip_acceleration_ratio - a_ref / record.peak) <= 1e-8 * a_ref / record.peak


# ---------------------------------------------------------------------------------------------
# the sweep's other parameters and the command line
# ---------------------------------------------------------------------------------------------
def test_a_beta_sweep_of_a_record_is_the_points_solved_one_by_one():
    record = read_record(ROOT / "examples" / "measured_shock.csv")
    betas = [300.0, 3000.0]
    curve = sweep("viscous", "beta", betas, W=1.0, M=P["M"], alpha=P["alpha"], gamma=P["gamma"], N=3,
                  quantity="max_tip_displacement", excitation=record, executor="serial", progress=False)
    for beta, value in zip(betas, curve.values):
        one = record_shock(fluids.Viscous(P["alpha"], P["gamma"], beta), 1.0, P["M"], record, N=3)
        assert value == one.max_tip_displacement
    assert "interpolation_estimate" in curve.coords and curve.attrs["knots"] == record.t.size


def test_excitation_must_be_a_record():
    with pytest.raises(ValueError, match="excitation"):
        sweep("vacuo", "W", [1.0], M=0.1, excitation="examples/measured_shock.csv", executor="serial")


SWEEP = ["sweep", "--fluid", "potential", "--M", "0.125", "--alpha", "2", "--gamma", "0.2", "--param", "W",
         "--from", "0.5", "--to", "1", "--points", "2"]


@pytest.mark.parametrize("text,line,what", [
    ("t,a\n0,0\n0.1,nan\n0.2,0\n", "line 3", "finite"),
    ("t,a\n0,0\n0.2,1\n0.1,0\n", "line 4", "increase"),
    ("# nothing here\n", "no data line", "at least 2"),
    ("t,a\n0,0\n0.1,1,2\n", "line 3", "fields"),
])
def test_bad_records_exit_2_naming_the_file_and_line(tmp_path, capsys, text, line, what):
    path = tmp_path / "shock.csv"
    path.write_text(text)
    rc = main(SWEEP + ["--excitation", str(path)])
    err = capsys.readouterr().err.splitlines()
    assert rc == 2 and len(err) == 1
    assert str(path) in err[0] and line in err[0] and what in err[0]


def test_cli_sweep_of_a_record_matches_the_api(capsys):
    path = ROOT / "examples" / "measured_shock.csv"
    rc = main(SWEEP + ["--excitation", str(path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    api = sweep("potential", "W", np.linspace(0.5, 1, 2), M=0.125, alpha=2.0, gamma=0.2, executor="serial",
                excitation=read_record(path), progress=False)
    assert out["results"] == [float(v) for v in api.values]
    assert out["interpolation_estimates"] == [float(v) for v in api.interpolation_estimate.values]
    assert out["excitation"] == str(path) and "record's peak" in out["units"]["results"]


# ---------------------------------------------------------------------------------------------
# SI input: a record in s and m/s², the natural frequency in Hz or rad/s
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fluid,unit", [("potential", "Hz"), ("viscous", "rad/s")])
def test_si_sine_shock_is_the_dimensionless_sine_curve_in_si_units(fluid, unit):
    """A 1 ms sine pulse of peak 50 g0 in SI: W = ω₁/(λ₁² ω) and, for the shock of Eq. (63), U_i = 2 a_peak/ω
    (Table 1a), so x_SI = x̃ U_i/ω and the peak acceleration is ratio × a_peak (fsilib.parameters)."""
    from fsilib.responses import solve_shock
    from fsilib.spectra import dimensional_spectrum

    omega, a_peak, R1, nu = 2 * np.pi * 1000.0, 50 * 9.80665, 5e-3, 1e-6
    t = np.linspace(0.0, 2 * np.pi / omega, 630)
    rec = make_record(t, a_peak * np.sin(omega * t), name="1 ms sine pulse")
    f1 = np.array([300.0, 1500.0]) if fluid == "potential" else np.array([2 * np.pi * 1000.0])
    N = 6 if fluid == "potential" else 3
    beta = R1**2 * omega / nu
    model = fluids.Potential(P["alpha"], P["gamma"]) if fluid == "potential" else fluids.Viscous(P["alpha"], P["gamma"], beta)
    factor = 2 * np.pi if unit == "Hz" else 1.0
    for quantity, scale in (("max_tip_displacement", 2 * a_peak / omega**2), ("max_tip_acceleration_ratio", a_peak)):
        curve = dimensional_spectrum(fluid, rec, f1, unit=unit, M=P["M"], alpha=P["alpha"], gamma=P["gamma"], R1=R1,
                                     nu=nu, N=N, quantity=quantity, executor="serial", progress=False)
        assert curve.name == ("max_tip_displacement_m" if quantity == "max_tip_displacement" else "max_tip_acceleration_m_s2")
        for i, f in enumerate(f1):
            ref = solve_shock(model, f * factor / (omega * beam.eigenvalue(1) ** 2), P["M"], N=N)
            _agrees_to_prediction(float(curve[i]), getattr(ref, quantity) * scale,
                                  float(curve.interpolation_estimate[i]),
                                  float(curve.error_estimate[i]) + ref.error_estimate[quantity] * scale)


# ---------------------------------------------------------------------------------------------
# the classical spectrum and the figure
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("omega", [0.4, 2.5, 7.0])
def test_classical_spectrum_of_the_sine_shock_is_the_oscillators_closed_form(omega):
    """z'' + ω² z = −½ sin t on [0, 2π], free after: z = −½ (sin t − sin(ωt)/ω)/(ω² − 1) during the pulse;
    |z̈ + ẍ_i| = ω²|z| maximised on a fine grid of the closed form (the free vibration continued
    exactly from the state at 2π); the record sampled with h = 2π/4000 errs by ~h²/12 ≈ 2e-7."""
    from fsilib.spectra import classical_spectrum

    def z(t):
        inside = t <= 2 * np.pi
        zp = -0.5 * (np.sin(t) - np.sin(omega * t) / omega) / (omega**2 - 1)
        T = 2 * np.pi
        z0 = -0.5 * (np.sin(T) - np.sin(omega * T) / omega) / (omega**2 - 1)
        v0 = -0.5 * (np.cos(T) - np.cos(omega * T)) / (omega**2 - 1)
        free = z0 * np.cos(omega * (t - T)) + v0 / omega * np.sin(omega * (t - T))
        return np.where(inside, zp, free)

    t = np.linspace(0, 2 * np.pi + 3 * 2 * np.pi / omega, 400001)
    a = omega**2 * np.abs(z(t))
    i = int(np.argmax(a))
    r = scipy.optimize.minimize_scalar(lambda s: -omega**2 * abs(float(z(np.array([s]))[0])),
                                       bounds=(t[max(i - 1, 0)], t[min(i + 1, t.size - 1)]), method="bounded",
                                       options={"xatol": 1e-12})
    exact = max(a[i], -r.fun) / 0.5
    rec = sampled_sine(2 * np.pi / 4000)
    value = classical_spectrum(rec, omega)[0] * rec.peak / 0.5  # max|z̈ + ẍ_i| over the sine shock's peak ½
    assert abs(value - exact) <= 1e-6 * exact


def test_record_spectrum_figure_returns_its_curves():
    from fsilib.figures import record_spectrum
    from fsilib.spectra import decaying_burst

    rec = decaying_burst(step=0.1)
    fig, data = record_spectrum(rec, points=2, N=2, W_range=(1.0, 3.0), models=(("vacuo", {}), ("potential", {})))
    curve = sweep("potential", "W", data["W_dimensionless"], M=P["M"], alpha=P["alpha"], gamma=P["gamma"], N=2,
                  excitation=rec, executor="serial", progress=False)
    assert np.array_equal(data["max_acc_ratio_potential_dimensionless"], curve.values)
    assert data["max_acc_ratio_classical_dimensionless"].shape == (2,) and len(fig.axes) == 2


def test_si_record_cli_is_the_dimensionless_spectrum_at_another_time_scale(capsys):
    """examples/measured_shock_si.csv is measured_shock.csv at ω_i = 1000 rad/s, U_i = 1 m/s; the SI sweep
    scales by ω_i = 2π/t_K internally, so agreement checks that the result does not depend on the scale."""
    f1 = [50.0, 400.0]
    rc = main(["sweep", "--fluid", "potential", "--M", "0.125", "--alpha", "2", "--gamma", "0.2", "--param",
               "natural_frequency", "--from", "50", "--to", "400", "--points", "2", "--excitation",
               str(ROOT / "examples" / "measured_shock_si.csv"), "--excitation-units", "SI", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["units"]["results"] == "m/s^2" and out["results_name"] == "max_tip_acceleration_m_s2"
    record = read_record(ROOT / "examples" / "measured_shock.csv")
    W = 2 * np.pi * np.array(f1) / (1000.0 * beam.eigenvalue(1) ** 2)
    ref = sweep("potential", "W", W, M=0.125, alpha=2.0, gamma=0.2, excitation=record, executor="serial", progress=False)
    expected = ref.values * record.peak * 1000.0  # ratio × peak, the peak in m/s² (U_i ω_i = 1000 m/s²)
    assert np.allclose(out["results"], expected, rtol=1e-10, atol=0)
    # the W reported are those of the internal scale ω_i (in attrs), 2π/t_K with t_K = 8 ms
    omega_i = float(out["attrs"]["omega_i"])
    assert omega_i == pytest.approx(2 * np.pi / 0.008, rel=1e-14)
    assert np.allclose(out["W_values"], 2 * np.pi * np.array(f1) / (omega_i * beam.eigenvalue(1) ** 2), rtol=1e-14)


@pytest.mark.parametrize("extra,needle", [
    (["--fluid", "viscous", "--nu", "1e-6"], "--R1 is required"),
    (["--fluid", "potential", "--c-f", "1500"], "--c-f"),
    (["--fluid", "viscous", "--R1", "0.005", "--nu", "1e-6", "--beta", "100"], "--beta"),
])
def test_si_record_options_are_checked(capsys, extra, needle):
    argv = ["sweep", "--M", "0.125", "--alpha", "2", "--gamma", "0.2", "--param", "natural_frequency", "--from", "50",
            "--to", "400", "--points", "2", "--excitation", str(ROOT / "examples" / "measured_shock_si.csv"),
            "--excitation-units", "SI"] + extra
    rc = main(argv)
    err = capsys.readouterr().err.splitlines()
    assert rc == 2 and len(err) == 1 and needle in err[0]


@pytest.mark.parametrize("uniform", [True, False])
def test_viscous_maxima_are_values_of_the_record_response_history(uniform):
    """The reported maxima are |x(1, t)|, |ẍ_a(1, t)| of fsilib.records.record_response (its own inversion on
    the delays) at the reported times, on the FFT lattice (uniform record) and by direct sums (not)."""
    from fsilib.records import record_response

    t = np.linspace(0.0, 3.0, 16)
    if not uniform:
        t = t + 0.05 * np.sin(7 * t) * (t > 0) * (t < 3)
    rec = make_record(t, np.sin(2.1 * t) * np.exp(-t / 2))
    model = fluids.Viscous(P["alpha"], P["gamma"], 1000.0)
    res = record_shock(model, 1.0, P["M"], rec, N=3)
    hist = record_response(model, 3, 1.0, P["M"], rec, [res.time_of_max_displacement, res.time_of_max_acceleration])
    x, xe = hist.tip_displacement()
    a, ae = hist.tip_acceleration()
    assert abs(abs(x[0]) - res.max_tip_displacement) <= xe[0] + res.error_estimate["max_tip_displacement"]
    assert abs(abs(a[1]) / rec.peak - res.max_tip_acceleration_ratio) <= (ae[1] / rec.peak
                                                                          + res.error_estimate["max_tip_acceleration_ratio"])
