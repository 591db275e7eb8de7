"""The command line's consistency: required physics, exact inputs at --digits, error estimates,
units, histories for every fluid model, help texts and the table output.

Runs ``fsilib.__main__.main(argv)`` in this process (the code path of ``python -m fsilib`` minus the
interpreter start). Each numeric expectation comes from a second route (the Python API, a higher
precision, a wider frequency coverage) or from a limit, not from the command line's own output.
"""
import argparse
import json
import re
import shlex
from pathlib import Path

import mpmath
import numpy as np
import pytest

import fsilib
import fsilib.responses
import fsilib.sweeps
from fsilib import beam, fluids
from fsilib.__main__ import EXACT_DPS, HISTORY_COLUMNS, build_parser, main
from fsilib.responses import response_functions, solve_shock, tip_history
from fsilib.warnings import PrecisionWarning

ROOT = Path(__file__).resolve().parents[1]
GEOMETRY = ["--alpha", "2", "--gamma", "0.2"]
OWN = {"vacuo": [], "potential": [], "viscous": ["--beta", "1000"], "acoustic": ["--Omega", "1"]}


def cli(capsys, *argv):
    """(exit code, stdout, stderr lines) of main(argv)."""
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:  # --version, --help
        rc = exc.code
    cap = capsys.readouterr()
    return rc, cap.out, cap.err.splitlines()


def cli_json(capsys, *argv):
    rc, out, err = cli(capsys, *argv, "--json")
    assert rc == 0, err
    return json.loads(out)


def refused(capsys, *argv):
    """The one stderr line of a run that must exit 2 (nothing on stdout, no traceback)."""
    rc, out, err = cli(capsys, *argv)
    assert rc == 2 and out == "" and len(err) == 1 and "Traceback" not in err[0], (argv, rc, out, err)
    return err[0]


#: the library's sweep (the tests' own calls go to it; the command line's calls are made serial)
SWEEP = fsilib.sweeps.sweep


@pytest.fixture(autouse=True)
def _serial_sweeps(monkeypatch):
    """The command line's sweeps run serially (same results, no process pool start-up)."""
    monkeypatch.setattr(fsilib.sweeps, "sweep", lambda *a, **k: SWEEP(*a, executor="serial", **k))


def command_line(command, fluid, geometry=True):
    """A cheap valid argument list of a subcommand for a fluid (without --json)."""
    base = {"solve": ["--W", "1", "--M", "0.125", "--modes", "2"],
            "response": ["--W", "1", "--M", "0.125", "--modes", "2", "--n", "1", "--t", "0.5,1"],
            "kernel": ["--name", "C", "--m", "1", "--n", "1", "--t", "1"],
            "sweep": ["--M", "0.125", "--param", "W", "--from", "1", "--to", "2", "--points", "2", "--modes", "2"]}
    return [command, "--fluid", fluid] + base[command] + (GEOMETRY if geometry else []) + OWN[fluid]


# ----------------------------------------------------------------------------------------------
# 1. no silent defaults for the physics
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["solve", "response", "kernel", "sweep"])
@pytest.mark.parametrize("fluid", ["potential", "viscous", "acoustic"])
@pytest.mark.parametrize("option", ["--alpha", "--gamma"])
def test_geometry_is_required_for_fluid_models(capsys, monkeypatch, command, fluid, option):
    argv = command_line(command, fluid)
    i = argv.index(option)
    del argv[i:i + 2]
    # refused before anything is computed
    for name in ("solve_shock", "response_functions_estimated"):
        monkeypatch.setattr(fsilib.responses, name, lambda *a, **k: pytest.fail("computed before refusing"))
    line = refused(capsys, *argv)
    assert f"{option} is required for --fluid {fluid}" in line and "(" in line, line
    assert (">" in line) and ("R2/R1" in line if option == "--alpha" else "R1/L" in line), line  # the range, the meaning


@pytest.mark.parametrize("fluid, option", [("potential", "--beta"), ("acoustic", "--beta"), ("vacuo", "--beta"),
                                           ("potential", "--Omega"), ("viscous", "--Omega"), ("vacuo", "--Omega")])
@pytest.mark.parametrize("command", ["solve", "response", "kernel", "sweep"])
def test_a_parameter_of_another_model_is_refused(capsys, command, fluid, option):
    line = refused(capsys, *command_line(command, fluid), option, "3")
    assert line.startswith(f"python -m fsilib: {option} = 3 is not a parameter of --fluid {fluid}"), line
    assert ("viscous" if option == "--beta" else "acoustic") in line and "> 0" in line


def test_a_swept_parameter_is_not_also_fixed(capsys):
    argv = ["sweep", "--fluid", "viscous", "--W", "1", "--M", "0.125", "--param", "beta", "--from", "100", "--to", "1000",
            "--points", "2"] + GEOMETRY
    assert "--beta is the swept parameter" in refused(capsys, *argv, "--beta", "10")
    # and sweeping it needs no fixed value: the physics checks pass (the sweep itself is not run here)
    from fsilib.__main__ import _prepare

    assert _prepare(build_parser().parse_args(argv), swept="beta") == []


@pytest.mark.parametrize("command", ["solve", "response", "sweep"])
def test_M_stays_required(capsys, command):
    argv = command_line(command, "potential")
    i = argv.index("--M")
    del argv[i:i + 2]
    assert "--M" in refused(capsys, *argv)


def test_vacuo_needs_no_geometry_and_reports_what_it_does_not_use(capsys):
    bare = cli_json(capsys, *command_line("solve", "vacuo", geometry=False))
    assert bare["not_used"] == ["M"]  # M is required, and has no effect in vacuo
    given = cli_json(capsys, *command_line("solve", "vacuo"))
    assert given["not_used"] == ["alpha", "gamma", "M"]
    # "not used" is true: other values of alpha, gamma, M change nothing
    other = cli_json(capsys, "solve", "--fluid", "vacuo", "--W", "1", "--M", "3", "--alpha", "7", "--gamma", "0.9",
                     "--modes", "2")
    for q in ("max_tip_displacement", "max_tip_acceleration_ratio", "t_max"):
        assert other[q] == bare[q] == given[q], q
    # and a fluid model does use them (the check above can fail)
    assert cli_json(capsys, *command_line("solve", "potential"))["max_tip_displacement"] != bare["max_tip_displacement"]
    assert cli_json(capsys, *command_line("solve", "potential"))["not_used"] == []
    rc, out, _ = cli(capsys, *command_line("solve", "vacuo"))
    row = next(line for line in out.splitlines() if line.startswith("not_used"))
    assert row.split(None, 1)[1].strip() == "alpha, gamma, M"
    assert cli_json(capsys, *command_line("response", "vacuo"))["not_used"] == ["alpha", "gamma", "M"]
    assert cli_json(capsys, *command_line("sweep", "vacuo"))["not_used"] == ["alpha", "gamma", "M"]


# ----------------------------------------------------------------------------------------------
# 2. --history for the four models
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fluid", ["vacuo", "potential", "viscous", "acoustic"])
def test_history_for_every_model(capsys, tmp_path, fluid):
    path = tmp_path / "h.csv"
    argv = ["solve", "--fluid", fluid, "--W", "0.3", "--M", "0.125", "--modes", "3", "--history", path] + GEOMETRY + OWN[fluid]
    d = cli_json(capsys, *argv)
    assert [p.name for p in tmp_path.iterdir()] == ["h.csv"]  # no temporary file left
    assert path.read_text().splitlines()[0] == ",".join(HISTORY_COLUMNS)
    assert d["history"]["columns"] == HISTORY_COLUMNS and all(u.startswith("dimensionless (unit ") for u in HISTORY_COLUMNS.values())
    data = np.genfromtxt(path, delimiter=",", names=True)
    assert data.size == 2001 and data["t_dimensionless"][-1] == pytest.approx(d["t_max"], rel=1e-15)
    x, a = data["tip_displacement_dimensionless"], data["tip_absolute_acceleration_dimensionless"]
    ex, ea = data["tip_displacement_error_estimate_dimensionless"], data["tip_absolute_acceleration_error_estimate_dimensionless"]
    assert np.all(np.isfinite(ex)) and np.all(ex >= 0) and np.all(np.isfinite(ea)) and np.all(ea >= 0)
    assert x[0] == 0 and a[0] == 0  # the beam starts from rest under a sine whose acceleration starts at 0
    # the sampled history peaks just below the refined maxima of the solve: a smooth peak sampled with
    # step dt is missed by at most (omega dt)^2/8 relative, omega the highest coupled frequency
    omega = max(0.3 * float(beam.eigenvalue(3)) ** 2, 1.0)
    dt = d["t_max"] / 2000
    for sampled, err, q in ((np.max(np.abs(x)), np.max(ex), "max_tip_displacement"),
                            (np.max(np.abs(a)) / 0.5, np.max(ea) / 0.5, "max_tip_acceleration_ratio")):
        slack = err + d["error_estimate"][q]
        assert sampled <= d[q] + slack, q
        assert sampled >= d[q] * (1 - (omega * dt) ** 2 / 8) - slack, q
    if fluid in ("viscous", "acoustic"):
        # the error estimate bounds the change against an inversion covering twice the frequencies
        fluid_model = (fluids.Viscous(2.0, 0.2, 1000.0) if fluid == "viscous" else fluids.Acoustic(2.0, 0.2, 1.0))
        wide = tip_history(fluid_model, 3, 0.3, 0.125, data["t_dimensionless"], d["t_max"],
                           max_frequency=2 * d["max_frequency"])
        assert np.all(np.abs(wide["tip_displacement"] - x) <= ex + 1e-14)
        assert np.all(np.abs(wide["tip_absolute_acceleration"] - a) <= ea + 1e-13)


def test_modal_history_estimate_bounds_the_double_precision_error(capsys, tmp_path):
    from fsilib.excitations import SineShock
    from fsilib.modal import ModalSolution

    path = tmp_path / "h.csv"
    d = cli_json(capsys, "solve", "--fluid", "potential", "--W", "0.3", "--M", "0.125", "--modes", "3", "--history", path,
                 *GEOMETRY)
    data = np.genfromtxt(path, delimiter=",", names=True)[::100]
    sol = ModalSolution(fluids.Potential(2, 0.2), 3, mpmath.mpf("0.3"), mpmath.mpf("0.125"), digits=30)
    with mpmath.workdps(30):
        t = np.array([mpmath.mpf(float(x)) for x in data["t_dimensionless"]], dtype=object)  # the CSV's own times
        exact = sol.tip(sol.modal_response(SineShock(30), t, 0))
        err = np.array([float(abs(a - b)) for a, b in zip(data["tip_displacement_dimensionless"], exact)])
    assert np.all(err <= data["tip_displacement_error_estimate_dimensionless"]), err
    assert d["history"]["precision"] == "double"


def test_history_uses_the_solves_frequency_coverage(capsys, monkeypatch, tmp_path):
    # a solve whose inversion covered twice the default frequencies (as converged_shock's doubling
    # does): the history must be inverted with that coverage, not the default one
    real = fsilib.responses.solve_shock
    wide = {}

    def doubled(fluid, W, M, **kw):
        default = real(fluid, W, M, **kw).settings["max_frequency"]
        wide["max_frequency"] = 2 * default
        return real(fluid, W, M, max_frequency=2 * default, **kw)

    monkeypatch.setattr(fsilib.responses, "solve_shock", doubled)
    path = tmp_path / "h.csv"
    d = cli_json(capsys, "solve", "--fluid", "viscous", "--W", "0.3", "--M", "0.125", "--modes", "3", "--history", path,
                 *GEOMETRY, *OWN["viscous"])
    assert d["max_frequency"] == wide["max_frequency"]
    data = np.genfromtxt(path, delimiter=",", names=True)
    fluid = fluids.Viscous(2.0, 0.2, 1000.0)
    t = data["t_dimensionless"]
    same = tip_history(fluid, 3, 0.3, 0.125, t, d["t_max"], max_frequency=wide["max_frequency"])
    default = tip_history(fluid, 3, 0.3, 0.125, t, d["t_max"])
    assert np.array_equal(same["tip_displacement"], data["tip_displacement_dimensionless"])
    assert not np.array_equal(default["tip_displacement"], data["tip_displacement_dimensionless"])


# ----------------------------------------------------------------------------------------------
# 3. error estimates, units, frequency coverage
# ----------------------------------------------------------------------------------------------
def test_sweep_json_carries_each_points_error_estimate(capsys):
    d = cli_json(capsys, "sweep", "--fluid", "potential", "--M", "0.125", "--param", "W", "--from", "0.2", "--to", "0.6",
                 "--points", "3", "--modes", "3", *GEOMETRY)
    api = SWEEP("potential", "W", np.linspace(0.2, 0.6, 3), M=0.125, alpha=2.0, gamma=0.2, N=3,
                              executor="serial")
    assert d["error_estimates"] == [float(e) for e in api.coords["error_estimate"].values]
    assert d["results"] == [float(v) for v in api.values]
    assert all(0 < e < 1e-6 * r for e, r in zip(d["error_estimates"], d["results"]))
    assert d["units"]["results"].startswith("dimensionless") and "U_i*omega_i" in d["units"]["results"]
    assert d["parameters"]["from"] == "0.2" and d["parameters"]["to"] == "0.6"


def test_response_error_estimate_bounds_the_double_precision_error(capsys):
    t = "0,0.5,1,2,5"
    argv = ["response", "--fluid", "potential", "--W", "1", "--M", "0.125", "--modes", "3", "--n", "2", "--t", t] + GEOMETRY
    double = cli_json(capsys, *argv)
    exact = cli_json(capsys, *argv, "--digits", "30")
    assert len(double["error_estimate"]) == len(double["H"]) == 5
    err = [abs(h - float(mpmath.mpf(r))) for h, r in zip(double["H"], exact["H"])]
    assert all(e <= est for e, est in zip(err, double["error_estimate"])), (err, double["error_estimate"])
    assert all(est < 1e-12 for est in double["error_estimate"])
    assert all(float(est) < 1e-25 for est in exact["error_estimate"])
    assert double["units"]["H"].startswith("dimensionless (unit 1/omega_i")


def test_response_error_estimate_of_the_inversion(capsys):
    argv = ["response", "--fluid", "viscous", "--W", "1", "--M", "0.125", "--modes", "2", "--n", "1", "--t", "0.5,1"] \
        + GEOMETRY + OWN["viscous"]
    double = cli_json(capsys, *argv)
    exact = cli_json(capsys, *argv, "--digits", "20")  # an inversion at 20 digits: a second route
    err = [abs(h - float(mpmath.mpf(r))) for h, r in zip(double["H"], exact["H"])]
    assert all(e <= est < 1e-8 for e, est in zip(err, double["error_estimate"])), (err, double["error_estimate"])


@pytest.mark.parametrize("fluid", ["potential", "viscous"])
def test_solve_reports_the_frequency_coverage(capsys, fluid):
    d = cli_json(capsys, "solve", "--fluid", fluid, "--W", "0.3", "--M", "0.125", "--modes", "3", *GEOMETRY, *OWN[fluid])
    if fluid == "potential":
        assert d["method"] == "modal" and d["max_frequency"] is None
    else:
        res = solve_shock(fluids.Viscous(2.0, 0.2, 1000.0), 0.3, 0.125, N=3)
        assert d["max_frequency"] == res.settings["max_frequency"] >= 0.3 * float(beam.eigenvalue(3)) ** 2
    assert d["units"]["max_frequency"] == "dimensionless (unit omega_i, Table 1a)"


@pytest.mark.parametrize("command", ["solve", "response", "kernel", "sweep"])
def test_every_json_output_carries_units(capsys, command):
    d = cli_json(capsys, *command_line(command, "potential"))
    units = d["units"]
    quantities = {"solve": ["max_tip_displacement", "time_of_max_tip_displacement", "max_tip_acceleration_ratio",
                            "time_of_max_tip_acceleration", "t_max", "max_frequency", "error_estimate"],
                  "response": ["t", "H", "error_estimate"], "kernel": ["t", "C", "delta_coefficient", "error_estimate"],
                  "sweep": ["values", "results", "error_estimates"]}[command]
    for q in quantities:
        assert q in d and q in units, q
    for q in quantities + [k for k, v in d["parameters"].items() if v is not None]:
        assert units[q].startswith(("dimensionless", "absolute, in the unit")), (q, units[q])
    if "t" in d:
        assert units["t"] == "dimensionless (unit 1/omega_i, Table 1a)"


# ----------------------------------------------------------------------------------------------
# 4. help texts and version
# ----------------------------------------------------------------------------------------------
def test_every_option_has_help_text():
    def walk(parser, where):
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            assert action.help and action.help.strip(), f"{where}: {action.option_strings or action.dest} has no help"
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, f"{where} {name}")
                n_checked.append(len(action.choices))

    n_checked = []
    walk(build_parser(), "python -m fsilib")
    assert n_checked == [8]  # the walk reached the eight subcommands (design and compare included)


def test_version(capsys):
    rc, out, err = cli(capsys, "--version")
    assert rc == 0 and out == f"fsilib {fsilib.__version__}\n" and err == []


# ----------------------------------------------------------------------------------------------
# 5. the human output is an aligned table
# ----------------------------------------------------------------------------------------------
def test_human_output_is_an_aligned_table(capsys):
    rc, out, err = cli(capsys, "response", "--fluid", "potential", "--W", "1", "--M", "0.125", "--modes", "2", "--n", "1",
                       "--t", ",".join(str(k) for k in range(10)), *GEOMETRY)
    assert rc == 0 and not out.lstrip().startswith("{") and "{'" not in out
    lines = out.splitlines()
    names = [line.split()[0] for line in lines]
    # the value column starts at the same place in every row (the names padded to one width)
    starts = {len(line) - len(line[len(name):].lstrip()) for line, name in zip(lines, names) if line[len(name):].strip()}
    assert len(starts) == 1, starts
    assert "error_estimate" in names and "parameters.W" in names and "units" not in names
    row = dict(zip(names, lines))
    assert "(10 values)" in row["t"] and "..." in row["H"]  # long lists compact
    assert row["t"].rstrip().endswith("dimensionless (unit 1/omega_i, Table 1a)")  # the unit column
    assert "unit 1/omega_i" in row["H"] and "Eq. 42" in row["H"]


# ----------------------------------------------------------------------------------------------
# 6. the acoustic model at --digits: refused with the reason unless --allow-slow
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["solve", "response"])
def test_acoustic_digits_refused_with_the_reason(capsys, monkeypatch, command):
    monkeypatch.setattr(fsilib.responses, "solve_shock", lambda *a, **k: pytest.fail("computed before refusing"))
    monkeypatch.setattr(fsilib.responses, "response_functions_estimated", lambda *a, **k: pytest.fail("computed"))
    line = refused(capsys, *command_line(command, "acoustic"), "--digits", "20")
    for piece in ("--digits 20 with --fluid acoustic", "frequency coverage", "2e-8", "coverage^-5", "costs very long"
                  if command == "response" else "takes very long",
                  "double precision", "error_estimate", "kernel --digits", "--allow-slow"):
        assert piece in line, piece
    assert ("run it anyway" in line) == (command == "response")  # solve has no --allow-slow


def test_acoustic_digits_runs_with_allow_slow(capsys, monkeypatch):
    calls = []

    def stub(fluid, W, M, t, **kw):
        calls.append((fluid.name, kw["digits"]))
        raise ValueError("stub: the computation was reached")

    monkeypatch.setattr(fsilib.responses, "response_functions_estimated", stub)
    line = refused(capsys, *command_line("response", "acoustic"), "--digits", "20", "--allow-slow")
    assert calls == [("acoustic", 20)] and "stub: the computation was reached" in line


def test_viscous_solve_at_digits_takes_exact_inputs(capsys):
    """The Laplace-inverted viscous maxima at --digits: equal to the API with decimal strings, and the
    double-precision solve within its own error estimate of them."""
    argv = command_line("solve", "viscous")
    high = cli_json(capsys, *argv, "--digits", "20")
    double = cli_json(capsys, *argv)
    p = {k: high["parameters"][k] for k in ("W", "M", "alpha", "gamma", "beta")}
    api = solve_shock(fluids.Viscous(p["alpha"], p["gamma"], p["beta"]), p["W"], p["M"], N=2, digits=20)
    with mpmath.workdps(30):
        x = mpmath.mpf(high["max_tip_displacement"])
        assert abs(x - api.max_tip_displacement) <= 1e-18 * abs(x)
    assert abs(double["max_tip_displacement"] - float(x)) <= double["error_estimate"]["max_tip_displacement"]


def test_acoustic_sweep_refuses_digits(capsys):
    assert "--digits = 20 is not supported by sweep" in refused(capsys, *command_line("sweep", "acoustic"), "--digits", "20")


def test_acoustic_kernel_at_digits_is_not_refused(capsys):
    argv = ["kernel", "--fluid", "acoustic", "--Omega", "1", *GEOMETRY, "--name", "c_i", "--t", "0.5,1.5"]
    double = cli_json(capsys, *argv)
    high = cli_json(capsys, *argv, "--digits", "20")
    assert high["digits"] == 20 and all(isinstance(v, str) for v in high["c_i"])
    err = [abs(a - float(mpmath.mpf(b))) for a, b in zip(double["c_i"], high["c_i"])]
    assert all(e <= est for e, est in zip(err, double["error_estimate"])), (err, double["error_estimate"])


# ----------------------------------------------------------------------------------------------
# 7. exact inputs at --digits
# ----------------------------------------------------------------------------------------------
PAPER_CASE = dict(W="0.45", M="0.3", alpha="1.4", gamma="0.15")


def _api_max_displacement(make):
    W, M, a, g = (make(PAPER_CASE[k]) for k in ("W", "M", "alpha", "gamma"))
    if make is not float:
        return solve_shock(fluids.Potential(a, g), W, M, N=6, digits=30).max_tip_displacement
    with pytest.warns(PrecisionWarning) as said:  # floats at digits are their binary values, and say so
        x = solve_shock(fluids.Potential(a, g), W, M, N=6, digits=30).max_tip_displacement
    assert {str(w.message).split(" = ")[0] for w in said} == {"W", "M", "alpha", "gamma"}
    return x


def test_digits_take_the_inputs_exactly(capsys):
    argv = ["solve", "--fluid", "potential", "--modes", "6", "--digits", "30"]
    for k, v in PAPER_CASE.items():
        argv += [f"--{k}", v]
    d = cli_json(capsys, *argv)
    with mpmath.workdps(30):
        exact = _api_max_displacement(mpmath.mpf)   # the decimal inputs, at the working precision
    floats = _api_max_displacement(float)           # the same inputs through doubles
    with mpmath.workdps(40):
        cli_value = mpmath.mpf(d["max_tip_displacement"])
        assert abs(cli_value - exact) <= mpmath.mpf("1e-28") * abs(exact), (d["max_tip_displacement"], exact)
        # the check can fail: rounding the inputs to doubles moves the answer by far more than 1e-20
        assert abs(floats - exact) > mpmath.mpf("1e-20") * abs(exact)
        assert len(re.sub(r"\D", "", d["max_tip_displacement"]).lstrip("0")) >= 29  # the digits printed
    assert d["parameters"] == dict(PAPER_CASE, beta=None, Omega=None)  # echoed as the strings given


def test_digits_take_times_exactly(capsys):
    d = cli_json(capsys, "solve", "--fluid", "potential", "--W", "1", "--M", "0.125", "--modes", "2", "--t-max", "20.1",
                 "--digits", "30", *GEOMETRY)
    with mpmath.workdps(30):
        assert mpmath.mpf(d["t_max"]) == mpmath.mpf("20.1")
        assert mpmath.mpf(float("20.1")) != mpmath.mpf("20.1")  # a float would show (the test can fail)
    r = cli_json(capsys, "response", "--fluid", "potential", "--W", "1", "--M", "0.125", "--modes", "2", "--n", "1",
                 "--t", "0.1,2.3", "--digits", "30", *GEOMETRY)
    assert r["t"] == ["0.1", "2.3"]
    with mpmath.workdps(30):
        t = np.array([mpmath.mpf("0.1"), mpmath.mpf("2.3")], dtype=object)
        api = response_functions(fluids.Potential(mpmath.mpf(2), mpmath.mpf("0.2")), mpmath.mpf(1),
                                 mpmath.mpf("0.125"), t, N=2, digits=30)[:, 0]
        with pytest.warns(PrecisionWarning, match="gamma = 0.2 is a float"):  # the float inputs, said so
            through_float = response_functions(fluids.Potential(2.0, 0.2), 1.0, 0.125,
                                               np.array([mpmath.mpf(0.1), mpmath.mpf(2.3)], dtype=object), N=2,
                                               digits=30)[:, 0]
        for got, want, other in zip(r["H"], api, through_float):
            assert abs(mpmath.mpf(got) - want) <= mpmath.mpf("1e-28") * abs(want)
            assert abs(other - want) > mpmath.mpf("1e-20") * abs(want)


def test_exact_conversion_keeps_more_digits_than_any_working_precision():
    from fsilib.validation import MAX_DIGITS

    assert EXACT_DPS > MAX_DIGITS


@pytest.mark.parametrize("option, value", [("--W", "0x10"), ("--M", "1/8"), ("--alpha", "2,5"), ("--gamma", "1_0"),
                                           ("--t-max", "twenty"), ("--W", "")])
def test_numeric_options_must_be_decimal(capsys, option, value):
    argv = command_line("solve", "potential") + [option, value]
    line = refused(capsys, *argv)
    assert line.startswith(f"python -m fsilib: {option} = {value!r} is not a decimal number: {option} must be "), line


@pytest.mark.parametrize("command", ["solve", "response", "kernel"])
def test_a_geometry_refused_at_digits_gives_the_librarys_message(capsys, command):
    # gamma (alpha - 1) so small that the added-mass series needs too many directly summed modes
    argv = command_line(command, "potential") + ["--gamma", "1e-300", "--digits", "20"]
    line = refused(capsys, *argv)
    assert line.startswith("python -m fsilib: alpha = 2.0, gamma = 1e-300 need Q0 = ") and "at digits = 20" in line, line


def test_time_lists_must_be_decimal(capsys):
    line = refused(capsys, *command_line("response", "potential"), "--t", "1,x")
    assert line == "python -m fsilib: --t = '1,x' is not a comma-separated list of decimal numbers: --t must be times >= 0"


# ----------------------------------------------------------------------------------------------
# 8. the README's command lines still parse and pass the physics checks
# ----------------------------------------------------------------------------------------------
def test_readme_command_lines_are_accepted():
    from fsilib.__main__ import _prepare

    text = (ROOT / "README.md").read_text() + (ROOT / "docs" / "cli.md").read_text()
    lines = [line.split("#")[0].strip() for line in text.splitlines() if line.strip().startswith("python -m fsilib ")]
    checked = 0
    for line in lines:
        argv = shlex.split(line)[3:]
        args = build_parser().parse_args(argv)
        if argv[0] in ("solve", "response", "kernel", "sweep"):
            _prepare(args, swept=getattr(args, "param", None))
            checked += 1
    assert checked >= 4, lines
