"""The command line never ends in a traceback: exit 0, or exit 2 with exactly one line on stderr.

1. Every subcommand with bad values (wrong type, non-finite, out of range, missing, unwritable
   output): exit 2, one stderr line naming the argument.
2. Hypothesis fuzzing of argument lists built from the subcommands' options with good and bad
   values (and lists of random tokens): every run ends with exit 0 or 2; on 2 exactly one stderr
   line and no traceback; on 0 something on stdout and every stderr line a one-line warning.

``main(argv)`` runs in this process (the same code path as ``python -m fsilib``, minus the
interpreter start); one subprocess run checks that path too. Valid runs are kept cheap (in vacuo
and potential flow, at most 3 modes; viscous and acoustic runs always carry a bad value), and the
sweep's process pool is replaced by a serial executor.
"""
import contextlib
import io
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import fsilib.sweeps
from fsilib.__main__ import main

ROOT = Path(__file__).resolve().parents[1]
#: a file that is neither TOML nor JSON
GARBAGE = Path(tempfile.mkdtemp(prefix="fsilib-cli-")) / "garbage.txt"
GARBAGE.write_text("not toml, not json {\n")


class _SerialPool:
    """Stand-in for fsilib.parallel.process_pool (same interface as used by fsilib.sweeps)."""

    def __init__(self, max_workers=None):
        pass

    def submit(self, fn, *args):
        return fsilib.sweeps._Serial._Done(fn(*args))

    def shutdown(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()


@pytest.fixture(autouse=True)
def _serial_sweeps(monkeypatch):
    import fsilib.parallel

    monkeypatch.setattr(fsilib.parallel, "process_pool", _SerialPool)


def run(argv):
    """(exit code, stdout, stderr lines) of main(argv); any escaping exception fails the test."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(list(argv))
        except SystemExit as exc:  # argparse --help and friends
            rc = exc.code
    return rc, out.getvalue(), err.getvalue().splitlines()


def check_outcome(argv, rc, out, err):
    assert rc in (0, 2), f"exit {rc} for {argv}: {err}"
    assert not any("Traceback" in line for line in err), (argv, err)
    if rc == 2:
        assert len(err) == 1, f"{argv}: {len(err)} stderr lines: {err}"
        assert err[0].strip(), argv
    else:
        assert out.strip(), f"exit 0 but nothing printed for {argv}"
        assert all(line.startswith("python -m fsilib: ") and "Warning" in line for line in err), (argv, err)


# ----------------------------------------------------------------------------------------------
# 1. every subcommand with bad values
# ----------------------------------------------------------------------------------------------
SOLVE = "solve --fluid potential --W 1 --M 0.125 --alpha 2 --gamma 0.2 --modes 2"
RESPONSE = "response --fluid potential --W 1 --M 0.125 --alpha 2 --gamma 0.2 --modes 2 --n 1 --t 0,1"
KERNEL = "kernel --fluid potential --alpha 2 --gamma 0.2 --name C --m 1 --n 1 --t 1"
SWEEP = "sweep --fluid vacuo --M 0.125 --param W --from 1 --to 2 --points 2 --modes 2"

BAD = [  # (argument line, a word the one stderr line must contain)
    (SOLVE.replace("--W 1", "--W nan"), "W = nan"), (SOLVE.replace("--W 1", "--W inf"), "W = inf"),
    (SOLVE.replace("--W 1", "--W -1"), "W = -1.0"), (SOLVE.replace("--W 1", "--W 0"), "W = 0.0"),
    (SOLVE.replace("--W 1", "--W abc"), "--W"), (SOLVE.replace("--W 1", "--W 1e306"), "W = 1e+306"),
    (SOLVE.replace("--W 1", "--W 1e5"), "samples"), (SOLVE.replace("--W 1 ", ""), "--W"),
    (SOLVE.replace("--M 0.125", "--M -1"), "M = -1.0"), (SOLVE.replace("--M 0.125", "--M nan"), "M = nan"),
    (SOLVE + " --alpha 1", "alpha = 1.0"), (SOLVE + " --alpha 0.5", "alpha = 0.5"),
    (SOLVE + " --alpha 1e300", "alpha = 1e+300"), (SOLVE + " --alpha 1.0000000001", "Q0"),
    (SOLVE + " --gamma 0", "gamma = 0.0"), (SOLVE + " --gamma -inf", "--gamma"), (SOLVE + " --gamma 1e-300", "Q0"),
    (SOLVE.replace("--modes 2", "--modes 0"), "N = 0"), (SOLVE.replace("--modes 2", "--modes 1.5"), "--modes"),
    (SOLVE.replace("--modes 2", "--modes 100000000000"), "N = 100000000000"),
    (SOLVE + " --fluid-modes 0", "Q = 0"), (SOLVE + " --fluid-modes 99999999999", "Q = 99999999999"),
    (SOLVE + " --digits 5", "digits = 5"), (SOLVE + " --digits 100000", "digits = 100000"),
    (SOLVE + " --t-max 0", "t_max = 0.0"), (SOLVE + " --t-max nan", "t_max = nan"),
    (SOLVE + " --history /nonexistent-dir/h.csv", "cannot write"),
    (SOLVE + " --tol 1e-3", "--tol = 0.001 applies to the automatic N only"),
    (SOLVE + " --max-modes 10", "--max-modes = 10 applies to the automatic N only"),
    (SOLVE.replace(" --modes 2", "") + " --tol 0", "--tol = 0.0 is out of range"),
    (SOLVE.replace(" --modes 2", "") + " --tol 1", "--tol = 1.0 is out of range"),
    (SOLVE.replace(" --modes 2", "") + " --tol nan", "--tol = nan is not finite"),
    (SOLVE.replace(" --modes 2", "") + " --tol abc", "--tol"),
    (SOLVE.replace(" --modes 2", "") + " --max-modes 2", "--max-modes = 2 is out of range"),
    (SOLVE.replace(" --modes 2", "") + " --max-modes 201", "--max-modes = 201 is out of range"),
    (SOLVE.replace("potential", "viscous"), "--beta is required"), (SOLVE.replace("potential", "viscous") + " --beta 0", "beta = 0.0"),
    (SOLVE.replace("potential", "viscous") + " --beta nan", "beta = nan"),
    (SOLVE.replace("potential", "acoustic"), "--Omega is required"), (SOLVE.replace("potential", "acoustic") + " --Omega 0", "Omega = 0.0"),
    (SOLVE.replace("potential", "water"), "--fluid"), ("solve", "required"),
    (RESPONSE.replace("--n 1", "--n 0"), "--n = 0"), (RESPONSE.replace("--n 1", "--n 3"), "--n = 3"),
    (RESPONSE.replace("0,1", "-1"), "t = -1.0"), (RESPONSE.replace("0,1", "nan"), "t contains non-finite"),
    (RESPONSE.replace("0,1", "inf"), "t contains non-finite"), (RESPONSE.replace("0,1", "''"), "t is empty"),
    (RESPONSE.replace("0,1", "a,b"), "--t"), (RESPONSE.replace("--W 1", "--W 0"), "W = 0.0"),
    (RESPONSE.replace("potential", "viscous") + " --beta 1000 --t-max 1", "unrecognized"),
    (RESPONSE.replace("potential", "viscous").replace("0,1", "1e300") + " --beta 1000", "t_max"),
    (KERNEL.replace("--m 1", "--m 0"), "m = 0"), (KERNEL.replace("--n 1", "--n -1"), "n = -1"),
    (KERNEL.replace("--m 1 ", ""), "--m"), (KERNEL.replace("--t 1", "--t -1"), "t = -1.0"),
    (KERNEL.replace("--t 1", "--t ''"), "--t is empty"), (KERNEL.replace("C ", "c_i "), "acoustic"),
    (KERNEL.replace("potential", "vacuo"), "no fluid kernels"), (KERNEL + " --digits 3", "digits = 3"),
    (KERNEL.replace("potential", "viscous").replace("--t 1", "--t 0") + " --beta 1000", "singular at t = 0"),
    (KERNEL + " --alpha 1", "alpha = 1.0"),
    (SWEEP.replace("--from 1", "--from 0"), "W = 0.0"), (SWEEP.replace("--to 2", "--to nan"), "non-finite"),
    (SWEEP.replace("--points 2", "--points 0"), "--points = 0"),
    (SWEEP.replace("--points 2", "--points 1000000000"), "--points = 1000000000"),
    (SWEEP.replace("--param W", "--param beta"), "--W is required"),
    (SWEEP.replace("--param W", "--param beta") + " --W 1", "not a parameter of the vacuo model"),
    (SWEEP + " --W 1", "--W is the swept parameter"), (SWEEP + " --log --from -1", "--log"),
    (SWEEP.replace("vacuo", "viscous"), "--alpha, --gamma and --beta are required"), (SWEEP.replace("--M 0.125", "--M -1"), "M = -1.0"),
    (SWEEP + " --digits 30", "--digits"), (SWEEP + " --fluid-modes 10", "--fluid-modes"),
    (SWEEP + " --out /nonexistent-dir/x.nc", "cannot write"), (SWEEP + " --quantity energy", "--quantity"),
    ("reproduce --bogus", "unrecognized"), ("reproduce extra", "unrecognized"),
    ("reference", "is required"), ("reference --case nope", "--case 'nope' is unknown"),
    ("reference --spec /nonexistent-dir/x.toml", "cannot read"), (f"reference --spec {GARBAGE}", "invalid TOML"),
    ("reference --from-sidecar /nonexistent-dir/x.json", "cannot read"),
    (f"reference --from-sidecar {GARBAGE}", "invalid JSON"), ("reference --list --case x", "not allowed"),
    ("nonsense", "invalid choice"), ("", "required"),
]


# ids without the temporary directory's random name: every test process collects the same tests
@pytest.mark.parametrize("line, word", BAD, ids=[(b[0] or "<empty>").replace(str(GARBAGE), "<garbage file>") for b in BAD])
def test_every_subcommand_rejects_bad_values_in_one_line(line, word):
    argv = shlex.split(line)
    rc, out, err = run(argv)
    check_outcome(argv, rc, out, err)
    assert rc == 2, (line, out)
    assert word in err[0], err[0]


def test_warnings_are_one_line_each_after_success():
    argv = shlex.split(KERNEL.replace("potential", "viscous") + " --beta 10")  # beta^(1/2)(alpha-1) = 3.2 < 10
    rc, out, err = run(argv)
    assert rc == 0 and not out.startswith("{") and any(line.split()[0] == "C" for line in out.splitlines())  # a table
    assert len(err) == 1 and err[0].startswith("python -m fsilib: ValidityWarning: viscous boundary-layer"), err


def test_subprocess_path_exit_2_one_line():
    proc = subprocess.run([sys.executable, "-m", "fsilib", "solve", "--fluid", "potential", "--W", "nan", "--M", "0.1",
                           "--alpha", "2", "--gamma", "0.2"],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == ["python -m fsilib: W = nan is not finite: W must be > 0 (dimensionless frequency)"]


# ----------------------------------------------------------------------------------------------
# 2. hypothesis: random argument lists
# ----------------------------------------------------------------------------------------------
BAD_FLOATS = ["nan", "inf", "-inf", "-1", "0", "1e400", "1e300", "-0", "5e-324", "abc", "", "1,2", "0x10", "1e-300"]
BAD_INTS = ["0", "-1", "1.5", "abc", "", "99999999999", "1e3", "nan"]
BAD_TIMES = ["-1", "nan", "inf", "", "1,,2", "a", "1e300", "0,-0.5", "1;2"]
# option -> (good values, bad values); valid runs stay cheap
COMMON = {
    "--alpha": (["1.5", "2", "3"], BAD_FLOATS + ["1", "0.5", "1.0000001", "1e7"]),
    "--gamma": (["0.2", "0.5", "1"], BAD_FLOATS + ["1e-9"]),
    "--beta": ([], BAD_FLOATS),  # no good value: valid runs are in vacuo or potential flow, which refuse it
    "--Omega": ([], BAD_FLOATS),
    "--modes": (["1", "2", "3"], BAD_INTS + ["201"]),
    "--fluid-modes": (["5", "40"], BAD_INTS),
}
WM = {"--W": (["0.5", "1", "2.5"], BAD_FLOATS + ["1e5"]), "--M": (["0", "0.125", "1"], BAD_FLOATS)}
COMMANDS = {
    "solve": dict(WM, **{"--t-max": (["20", "50"], BAD_FLOATS), "--digits": ([], BAD_INTS + ["14", "100000"]),
                         "--tol": ([], BAD_FLOATS + ["1", "1e-3"]), "--max-modes": ([], BAD_INTS + ["2", "201"]),
                         "--history": ([], ["/nonexistent-dir/h.csv", "/proc/forbidden/h.csv"])}),
    "response": dict(WM, **{"--n": (["1", "2"], BAD_INTS + ["7"]), "--t": (["0,1", "0.5", "0,2.5,5"], BAD_TIMES),
                            "--digits": (["20"], BAD_INTS)}),
    "kernel": {"--name": (["C", "C_i"], ["c_i", "X", ""]), "--m": (["1", "2"], BAD_INTS + ["201"]),
               "--n": (["1", "3"], BAD_INTS), "--t": (["1", "0.5,2"], BAD_TIMES), "--digits": (["20"], BAD_INTS)},
    "sweep": {"--M": (["0", "0.125"], BAD_FLOATS), "--param": (["W"], ["beta", "Omega", "x"]),
              "--from": (["0.5", "1"], BAD_FLOATS), "--to": (["2"], BAD_FLOATS), "--points": (["1", "2"], BAD_INTS + ["0"]),
              "--W": ([], BAD_FLOATS), "--digits": ([], ["30", "5"]), "--quantity": (["max_tip_displacement"], ["x"]),
              "--out": ([], ["/nonexistent-dir/x.nc"])},
}
FLAGS = {"sweep": ["--log", "--json"], "solve": ["--json"], "response": ["--json"], "kernel": ["--json"]}
FLUIDS_CHEAP, FLUIDS_COSTLY = ["vacuo", "potential"], ["viscous", "acoustic"]


# (solve with --modes: a fixed N keeps the valid solve runs cheap; the automatic N is tested in test_convergence)
REQUIRED = {"solve": ["--W", "--M", "--modes"], "response": ["--W", "--M", "--n", "--t"], "kernel": ["--name", "--m", "--n", "--t"],
            "sweep": ["--M", "--param", "--from", "--to", "--points"]}
for _required in REQUIRED.values():  # no default geometry: required for every fluid but vacuo
    _required += ["--alpha", "--gamma"]


@st.composite
def argument_lists(draw):
    """A subcommand with 0, 1 or 2 bad values among good ones (0 bad: a cheap valid run)."""
    cmd = draw(st.sampled_from(sorted(COMMANDS)))
    options = dict(COMMON, **COMMANDS[cmd])
    n_bad = draw(st.sampled_from([0, 0, 1, 1, 2]))
    fluid = draw(st.sampled_from(FLUIDS_CHEAP if n_bad == 0 else FLUIDS_CHEAP + FLUIDS_COSTLY + ["water", ""]))
    bad_opts = set(draw(st.lists(st.sampled_from(sorted(options)), min_size=n_bad, max_size=n_bad, unique=True)))
    argv = [cmd]
    if n_bad == 0 or draw(st.integers(0, 9)) > 0:
        argv += ["--fluid", fluid]
    for opt, (good, badv) in options.items():
        if opt in bad_opts:
            argv += [opt, draw(st.sampled_from(badv))]
        elif good and (opt in REQUIRED[cmd] or draw(st.booleans())):
            argv += [opt, draw(st.sampled_from(good))]
    for flag in FLAGS[cmd]:
        if draw(st.booleans()):
            argv.append(flag)
    return argv


FUZZ_EXAMPLES = 200


@settings(max_examples=FUZZ_EXAMPLES, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(argument_lists())
def test_fuzz_structured_argument_lists(argv):
    # a costly fluid must never run to the end in this test: make sure a bad value is present
    if any(f in argv for f in FLUIDS_COSTLY) and "--fluid" in argv:
        argv = argv + ["--alpha", "1"]   # refused when the fluid is built (the last --alpha wins)
    rc, out, err = run(argv)
    event(f"exit {rc}")
    check_outcome(argv, rc, out, err)


TOKENS = st.one_of(st.sampled_from(["solve", "response", "kernel", "sweep", "--fluid", "potential", "vacuo", "--W",
                                    "--M", "--t", "--n", "--modes", "--digits", "--json", "-h0", "1", "0", "-1",
                                    "nan", "--", "-", "=", "--W=1", "--M=nan"]),
                   st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=8))


@settings(max_examples=100, deadline=None, database=None)
@given(st.lists(TOKENS, max_size=10))
def test_fuzz_random_tokens(argv):
    if argv and argv[0] == "reproduce":  # the one command that would run the whole paper
        argv = ["reproduce", "--bogus"]
    rc, out, err = run(argv)
    event(f"exit {rc}")
    check_outcome(argv, rc, out, err)
