"""Design curves (§5.2–5.4): a sine-shock quantity swept over W, β, Ω or the dimensional ω_i.

* The fluid kernels do not depend on W or M. For fluids without memory a W sweep computes them
  once and ships the same arrays to every point. For fluids with memory (Laplace inversion) the
  s-grid depends on the window t_max(W) and the frequency coverage max(ω_N(W), 1): the W values
  are grouped into chunks sharing one s-grid (:func:`chunk_W`: the chunk's largest window and
  highest frequency, its sample count within ``ratio`` of every member's own; ``CHUNK_RATIO``:
  2 for the acoustic model, 1 — no sharing — for the viscous one, whose kernels are cheap), and the
  kernels are computed once per chunk (:class:`fsilib.inverted.SharedKernels`), in the worker
  that solves the chunk's points (one task per chunk; kernels are never pickled).
* Each worker process keeps one fluid instance per parameter set (the potential added mass, ~1 s
  per instance, is cached on the instance).
* Points run on an executor: a process pool by default (:func:`fsilib.parallel.process_pool`: one
  worker per core, one BLAS thread per worker), or anything with ``submit(fn, *args) -> future`` whose futures have
  ``result()`` — any :class:`concurrent.futures.Executor`, or a ``dask.distributed.Client`` — with no
  code change. ``executor="serial"`` runs in this process.
* Each point carries its own error estimate (the coordinate ``error_estimate``). A point of a fluid
  with memory whose relative estimate is ≥ ``POINT_TOL`` (1e-3) is solved again with its frequency
  coverage doubled until the estimate and the change are both below it (the acoustic model at
  small W; see ``POINT_TOL``).
* A tqdm progress bar shows on a terminal and stays quiet elsewhere (``progress=None``).
* The result is a labelled :class:`xarray.DataArray` (saves to NetCDF with ``.to_netcdf``), whose
  attributes record the fixed parameters, N, the time window rule and the method.

Fig. 10's dimensional sweep over ω_i keeps W fixed and converts through Eqs. (16)–(17):
β = R₁² ω_i / ν and Ω = R₁ ω_i / c_f.
"""
from __future__ import annotations

import sys

import numpy as np

from . import fluids
from .parameters import compressibility_number, stokes_number  # noqa: F401  (Eqs. 16-17 over omega_i arrays)

from .validation import check_modes, check_array, check_choice, check_real

#: the fluid models by their CLI names (the registry :data:`fsilib.fluids.NAMES`); the parameters
#: each one may sweep besides W are its ``swept_parameters``
FLUIDS = fluids.NAMES

__all__ = ["sweep", "design_curve_W", "chunk_W", "inversion_samples", "stokes_number",
           "compressibility_number", "QUANTITIES"]

QUANTITIES = ("max_tip_acceleration_ratio", "max_tip_displacement")
#: chunk ratio of :func:`chunk_W` per fluid with memory (each model's ``chunk_ratio``, measured there):
#: sharing one s-grid pays only where the fluid kernels cost more than the coupled solves
CHUNK_RATIO = fluids.Attribute("chunk_ratio", memory=True)
#: largest number of points of one sweep
MAX_POINTS = 10**5


def _make_fluid(name, params):
    return fluids.from_values(name, params)


#: fluid instances of this process, by (name, parameters): reused by every task a worker runs
_FLUID_CACHE = {}


def _cached_fluid(name, params):
    key = (name, tuple(sorted((k, v) for k, v in params.items() if v is not None)))
    if key not in _FLUID_CACHE:
        _FLUID_CACHE[key] = _make_fluid(name, params)
    return _FLUID_CACHE[key]


#: a point of a design curve whose relative error estimate is at or above POINT_TOL is solved again
#: with the frequency coverage doubled (a chunk's window and twice its coverage: the chunk's points share
#: the kernels of each doubling), until its estimate *and* the change from
#: the previous coverage are below POINT_TOL (at most convergence.COVERAGE_DOUBLINGS times); the
#: error reported is then the larger of the two. The claims compare values ≥ 0.5 % apart.
#: Measured (Fig. 8, acoustic, 200 W in [0.003, 10]): at the default coverage 72 of the 400
#: acoustic points were at or above 1e-3, up to 1.9e-2 (W = 0.0034, Ω = 0.4). The change is needed
#: because the estimate alone is not always a bound there: W = 0.0065, Ω = 0.4, acceleration,
#: against a 32x-coverage reference — coverage 1x: error 1.7e-3, estimate 6.8e-3; 2x: 1.7e-3 and
#: 2.2e-4 (an under-estimate); 4x: 1.8e-3, 3.9e-3; 8x: 2.1e-4, 3.2e-4; 16x: 4.8e-5, 9.7e-5
POINT_TOL = 1e-3


def _value_and_error(res, quantity):
    """(quantity, its error estimate) of a ShockResult, as floats."""
    return float(getattr(res, quantity)), float(res.error_estimate[quantity])


def _solve_point(fluid, W, M, N, quantity, kernels):
    """(value, error) of one point: solve_shock, then, for a fluid with memory whose relative estimate
    is ≥ POINT_TOL, the coverage doubled until the estimate and the change are below it
    (:func:`fsilib.convergence._widen_coverage`, as the automatic N does); error = the larger of the two."""
    from .convergence import _relative_error, _widen_coverage
    from .responses import solve_shock

    res = solve_shock(fluid, W, M, N=N, kernels=kernels)
    rel = _relative_error(res, quantity)
    if res.method == "modal" or rel < POINT_TOL:
        return _value_and_error(res, quantity)
    res, errors, _ = _widen_coverage(res, {quantity: rel}, POINT_TOL, (quantity,), [], fluid, W, M, N,
                                     None, None, None, None, kernels=kernels)
    value = float(getattr(res, quantity))
    return value, errors[quantity] * abs(value)


def _point(fluid_name, params, W, M, N, quantity, kernels):
    """One design-curve point, (value, error estimate) (module-level so that process pools can pickle it)."""
    return _solve_point(_cached_fluid(fluid_name, params), W, M, N, quantity, kernels)


def inversion_samples(omega_max, t_max):
    """Number of transform samples a prepared de Hoog inversion of the window draws (double precision).

    :func:`fsilib.laplace.sample_count` with ``max_frequency=omega_max``: both series of the midpoint
    error estimate over the bands j = 0 .. DEFAULT_BANDS.
    """
    from . import laplace

    return laplace.sample_count(t_max, max_frequency=omega_max)


def _window_and_coverage(W, N, t_end=None):
    from . import beam
    from .responses import default_window
    from .spectra import record_window

    window = float(default_window(float(W))) if t_end is None else record_window(float(W), t_end)
    return window, max(float(W) * float(beam.eigenvalue(N)) ** 2, 1.0)


def chunk_W(W_values, N, ratio=2.0, t_end=None):
    """Group W values into chunks that share one inversion s-grid.

    A chunk uses the largest window t_max(W) and the highest coverage max(ω_N(W), 1) of its members;
    W values are taken in ascending order and a chunk grows while its sample count
    (:func:`inversion_samples`) stays ≤ ``ratio`` × the smallest own count of its members, i.e.
    within ``ratio`` of the per-W optimum for every member.

    ``t_end``: the windows of a record ending at t_end (:func:`fsilib.spectra.record_window`; None: the sine shock).

    Returns
    -------
    list of (indices into W_values, t_max, max_frequency)
    """
    W_values = np.asarray(W_values, dtype=float)
    ratio = check_real("ratio", ratio, lo=1, what="largest chunk/own sample-count ratio")
    N = check_modes(N)
    order = np.argsort(W_values, kind="stable")
    props = [_window_and_coverage(W_values[i], N, t_end) for i in order]
    own = [inversion_samples(w, t) for t, w in props]
    chunks = []
    start = 0
    while start < len(order):
        end = start + 1
        t_c, w_c, best = props[start][0], props[start][1], own[start]
        while end < len(order):
            t_n, w_n = max(t_c, props[end][0]), max(w_c, props[end][1])
            if inversion_samples(w_n, t_n) > ratio * min(best, own[end]):
                break
            t_c, w_c, best = t_n, w_n, min(best, own[end])
            end += 1
        chunks.append((order[start:end], t_c, w_c))
        start = end
    return chunks


def _chunk(fluid_name, params, W_list, M, N, quantity, t_max, max_frequency):
    """The points of one chunk of a W sweep, on one shared s-grid (kernels computed once)."""
    from .inverted import SharedKernels

    fluid = _cached_fluid(fluid_name, params)
    shared = SharedKernels(fluid, N, t_max, max_frequency)
    return [_solve_point(fluid, float(W), M, N, quantity, shared) for W in W_list]


def _record_point(fluid, W, M, N, quantity, record, kernels):
    """(value, error estimate, interpolation estimate, and that of the maximum alone: for the ratio,
    without the change of the record's peak) of one point of a record's spectrum."""
    from .spectra import record_shock

    res = record_shock(fluid, W, M, record, N=N, kernels=kernels)
    response = res.interpolation_estimate["max_tip_acceleration"] / res.peak if quantity != "max_tip_displacement" \
        else res.interpolation_estimate[quantity]
    return (float(getattr(res, quantity)), float(res.error_estimate[quantity]), float(res.interpolation_estimate[quantity]),
            float(response))


def _record_points(fluid_name, params, W_list, M, N, quantity, kernels, record):
    """Several points of a record's spectrum in one task (fluids without memory, or β / Ω sweeps)."""
    return [_record_point(_cached_fluid(fluid_name, p), W, M, N, quantity, record, kernels)
            for p, W in zip(params, W_list)]


def _record_chunk(fluid_name, params, W_list, M, N, quantity, t_max, max_frequency, record):
    """The points of one chunk of a record's W sweep, on one shared s-grid."""
    from .inverted import SharedKernels

    fluid = _cached_fluid(fluid_name, params)
    shared = SharedKernels(fluid, N, t_max, max_frequency)
    return [_record_point(fluid, float(W), M, N, quantity, record, shared) for W in W_list]


def _points(fluid_name, params, W_list, M, N, quantity, kernels):
    """Several points of a sweep in one task (fluids without memory, or β / Ω sweeps)."""
    return [_point(fluid_name, p, W, M, N, quantity, kernels) for p, W in zip(params, W_list)]


def design_curve_W(fluid, W_values, M, N=6, quantity="max_tip_acceleration_ratio", ratio=None, progress=None):
    """A W design curve for one fluid instance, in this process (chunked s-grids for fluids with memory).

    ``ratio`` — the chunk ratio of :func:`chunk_W` (None: ``CHUNK_RATIO`` of the fluid);
    ``progress`` — anything with ``update(n)`` (a tqdm bar), or None. Each point as in :func:`sweep`
    (refined when its estimate is ≥ POINT_TOL); the estimates themselves: :func:`sweep`.
    """
    from .modal import instantaneous_kernels
    from .inverted import SharedKernels

    W_values = np.asarray(W_values, dtype=float)
    out = np.empty(W_values.size)
    if fluid.instantaneous:
        kernels = instantaneous_kernels(fluid, N)
        groups = [(range(W_values.size), kernels)]
    else:
        if ratio is None:
            ratio = fluid.chunk_ratio
        groups = [(idx, SharedKernels(fluid, N, t_max, wmax)) for idx, t_max, wmax in chunk_W(W_values, N, ratio)]
    for idx, kernels in groups:
        for i in idx:
            out[i] = _solve_point(fluid, float(W_values[i]), M, N, quantity, kernels)[0]
            if progress is not None:
                progress.update(1)
    return out


class _Serial:
    """The trivial executor: run at submission."""

    class _Done:
        def __init__(self, value):
            self._value = value

        def result(self):
            return self._value

    def submit(self, fn, *args):
        return self._Done(fn(*args))


def sweep(fluid, param, values, *, W=None, M, alpha=2.0, gamma=0.2, beta=None, Omega=None, N=6,
          quantity="max_tip_acceleration_ratio", executor=None, progress=None, closure=None, excitation=None):
    """A design curve: ``quantity`` of the sine-shock response (or of a record's) for each value of ``param``.

    Parameters
    ----------
    fluid : a name of :data:`fsilib.fluids.NAMES`: "vacuo", "potential", "viscous" or "acoustic"
    param : "W" or one of the model's ``swept_parameters`` ("beta" viscous, "Omega" acoustic)
    values : the swept values
    W, M, alpha, gamma, beta, Omega : the fixed parameters (the swept one is ignored)
    N : beam modes
    quantity : "max_tip_acceleration_ratio" (max_t |ẍ_a(1,t)| / ½) or "max_tip_displacement"
    executor : None (process pool, one worker per core), "serial", or an Executor / dask Client
    progress : None (a bar on a terminal only), True or False
    closure : viscous model only: "paper" (None: the default) or "two-wall" (:class:`fsilib.fluids.Viscous`)
    excitation : None (the sine shock of Eq. 63) or a :class:`fsilib.records.Record`: the record's
        shock response spectrum (:func:`fsilib.spectra.record_shock`: the ratio is to the record's
        peak max|a_k|, the window 0 <= t <= t_K + 3 (2 pi/omega_1)), with the further coordinate
        ``interpolation_estimate`` (what a smooth signal behind the samples would change) and
        ``interpolation_estimate_response`` (the same for the maximum alone, the ratio's numerator)

    Returns
    -------
    xarray.DataArray over ``param``, with the coordinate ``error_estimate`` (each point's own error
    estimate of ``quantity``, :class:`fsilib.responses.ShockResult`)
    """
    from .records import Record
    import xarray as xr

    from .modal import instantaneous_kernels

    check_choice("fluid", fluid, FLUIDS)
    if param not in ("W", "beta", "Omega"):
        raise ValueError(f"param = {param!r} is not sweepable: param must be 'W', 'beta' or 'Omega'")
    own = fluids.REGISTRY[fluid].swept_parameters
    if param != "W" and param not in own:
        raise ValueError(f"param = {param!r} is not a parameter of the {fluid} model: param must be one of "
                         f"{', '.join(map(repr, ('W',) + own))} for fluid = {fluid!r}")
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity = {quantity!r} is unknown: quantity must be one of {', '.join(QUANTITIES)}")
    values = check_array(param, values, lo=0, lo_open=True)
    if values.ndim != 1 or not 1 <= values.size <= MAX_POINTS:
        raise ValueError(f"{param} has {values.size} values (shape {values.shape}): a sweep takes a 1-d array of "
                         f"1 to {MAX_POINTS} values")
    N = check_modes(N)
    M = check_real("M", M, lo=0, what="density ratio")
    if param != "W":
        W = check_real("W", W, lo=0, lo_open=True, what="dimensionless frequency")
    fixed = dict(alpha=alpha, gamma=gamma, beta=beta, Omega=Omega)
    if closure is not None:
        if "closure" not in fluids.OPTIONS[fluid]:
            raise ValueError(f"closure = {closure!r} is an option of the viscous model, not of fluid = {fluid!r}")
        fixed["closure"] = closure
    if excitation is not None and not isinstance(excitation, Record):
        raise ValueError(f"excitation = {excitation!r} is not a record: excitation must be None (the sine shock) "
                         "or a fsilib.records.Record (fsilib.records.read_record, make_record)")
    tasks = []  # (function, arguments, indices of the values it computes)
    if excitation is not None:
        tasks = _record_tasks(fluid, fixed, param, values, W, M, N, quantity, excitation)
    elif param == "W" and not _cached_fluid(fluid, fixed).instantaneous:
        # fluids with memory: one task per chunk of W sharing an s-grid (kernels once per chunk)
        chunks = chunk_W(values, N, _cached_fluid(fluid, fixed).chunk_ratio)
        # the costliest chunks first (samples × points): the pool's last tasks are then short ones,
        # instead of one worker finishing a large chunk alone (Fig. 8: the chunks at W > 2 hold 2-4x
        # the samples per point of the others)
        chunks.sort(key=lambda c: -inversion_samples(c[2], c[1]) * len(c[0]))
        for idx, t_max, wmax in chunks:
            tasks.append((_chunk, (fluid, fixed, [float(values[i]) for i in idx], M, N, quantity, t_max, wmax), idx))
    else:
        shared_kernels = None
        if param == "W":  # one added-mass computation for the whole sweep
            shared_kernels = instantaneous_kernels(_cached_fluid(fluid, fixed), N)
        params = [dict(fixed, **({param: float(v)} if param != "W" else {})) for v in values]
        Ws = [float(v) if param == "W" else W for v in values]
        # cheap points (exact modal solutions) in blocks, to amortise the per-task overhead
        block = 16 if param == "W" else 1
        for b in range(0, len(values), block):
            idx = np.arange(b, min(len(values), b + block))
            tasks.append((_points, (fluid, [params[i] for i in idx], [Ws[i] for i in idx], M, N, quantity,
                                    shared_kernels), idx))

    own_pool = executor is None
    if executor == "serial":
        executor = _Serial()
    elif own_pool:
        from .parallel import cores, process_pool

        executor = process_pool(max_workers=min(len(tasks), cores()))
    from tqdm import tqdm

    show = sys.stderr.isatty() if progress is None else bool(progress)
    width = 2 if excitation is None else 4  # (value, error) or with the two interpolation estimates
    out = np.empty((len(values), width))
    try:
        futures = [(executor.submit(fn, *args), idx) for fn, args, idx in tasks]
        with tqdm(total=len(values), desc=f"{fluid} sweep over {param}", disable=not show, leave=False) as bar:
            for f, idx in futures:
                out[idx] = np.asarray(f.result(), dtype=float).reshape(-1, width)
                bar.update(len(idx))
    finally:
        if own_pool:
            executor.shutdown()
    attrs = {k: v for k, v in dict(fixed, W=W, M=M, N=N, fluid=fluid).items() if v is not None and k != param}
    coords = {param: values, "error_estimate": (param, out[:, 1])}
    if excitation is None:
        attrs["window"] = "0 <= t <= 2 pi + 3 (2 pi / omega_1), omega_1 = W lambda_1^2"
    else:
        coords["interpolation_estimate"] = (param, out[:, 2])
        coords["interpolation_estimate_response"] = (param, out[:, 3])
        attrs.update(window=f"0 <= t <= t_K + 3 (2 pi / omega_1), t_K = {excitation.end!r}, omega_1 = W lambda_1^2",
                     excitation=excitation.name, knots=int(excitation.t.size), peak_acceleration=excitation.peak,
                     interpolation="piecewise linear between the samples, zero after the last: the input, exact; "
                                   "interpolation_estimate: the change if the samples are of a smooth signal")
    return xr.DataArray(out[:, 0], coords=coords, dims=(param,), name=quantity, attrs=attrs)


def _record_tasks(fluid, fixed, param, values, W, M, N, quantity, record):
    """The tasks of a record's sweep: chunks sharing an s-grid for a W sweep of a fluid with memory,
    blocks of points otherwise (the added mass computed once for a W sweep without memory)."""
    from .modal import instantaneous_kernels

    tasks = []
    if param == "W" and not _cached_fluid(fluid, fixed).instantaneous:
        chunks = chunk_W(values, N, CHUNK_RATIO.get(fluid, 2.0), t_end=record.end)
        chunks.sort(key=lambda c: -inversion_samples(c[2], c[1]) * len(c[0]))
        for idx, t_max, wmax in chunks:
            tasks.append((_record_chunk, (fluid, fixed, [float(values[i]) for i in idx], M, N, quantity, t_max, wmax,
                                          record), idx))
        return tasks
    kernels = instantaneous_kernels(_cached_fluid(fluid, fixed), N) if param == "W" else None
    params = [dict(fixed, **({param: float(v)} if param != "W" else {})) for v in values]
    Ws = [float(v) if param == "W" else W for v in values]
    block = 16 if param == "W" and kernels is not None else 1
    for b in range(0, len(values), block):
        idx = np.arange(b, min(len(values), b + block))
        tasks.append((_record_points, (fluid, [params[i] for i in idx], [Ws[i] for i in idx], M, N, quantity,
                                       kernels, record), idx))
    return tasks
