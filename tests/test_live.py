"""Live figures: the declaration, its two renderers, and its models against the package.

Three independent routes meet here:

- the package's own numeric functions (``active_response``, ``stack_constants``,
  ``feedback_stiffness``, ``feasibility.demand``, ``control.spectral_abscissa``), which
  do not go through :mod:`piezoavc.live.models`;
- :func:`piezoavc.live.evaluate`: the figure's SymPy model lambdified for NumPy (what the
  kernel renderer draws), held against those functions to 1e-9 relative;
- the generated JavaScript run by Node (what the book's reader sees), held against the
  same functions at random slider values (hypothesis).

Browser-side behaviour (the glue, the sliders, the read-outs) is in ``tests_browser/``.
"""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import piezoavc
from piezoavc import control, feasibility, live
from piezoavc.live import codegen, spec
from piezoavc.live.bokeh_figure import js_model, render
from piezoavc.live.kernel import KernelFigure

RTOL = 1e-9
NODE = shutil.which("node")
needs_node = pytest.mark.skipif(NODE is None, reason="node is not installed (needed to run the generated JavaScript)")
FUZZ = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def run_js(function: codegen.JsFunction, calls: list[list]) -> list[dict[str, np.ndarray]]:
    """Evaluate ``function`` in Node for each argument list of ``calls`` (arrays as lists)."""
    script = (
        function.source + "\nconst calls = JSON.parse(require('fs').readFileSync(0, 'utf8'));\n"
        f"const results = calls.map(args => {{ const out = {function.name}(...args);\n"
        "  const plain = {}; for (const k in out) plain[k] = Array.from(out[k], v => Number.isFinite(v) ? v : null);\n"
        "  return plain; });\nprocess.stdout.write(JSON.stringify(results));\n"
    )
    completed = subprocess.run(
        [NODE, "-e", script], input=json.dumps(calls), capture_output=True, text=True, check=True, timeout=60
    )
    return [
        {k: np.array([np.nan if v is None else v for v in values], dtype=float) for k, values in result.items()}
        for result in json.loads(completed.stdout)
    ]


def assert_complex_close(js, reference, names=("a1", "a2")):
    """Complex outputs agree to RTOL of their magnitude; log10 |a| to RTOL of |a|."""
    for name in names:
        z_js = js[f"{name}_re"] + 1j * js[f"{name}_im"]
        z_np = reference[f"{name}_re"] + 1j * reference[f"{name}_im"]
        np.testing.assert_array_less(np.abs(z_js - z_np), RTOL * np.abs(z_np) + 1e-300)
        # 10**log10|a| against |a|: log10 values that differ by d give a relative error ~2.3 d.
        np.testing.assert_allclose(10.0 ** js[f"log10_{name}"], np.abs(z_np), rtol=RTOL, atol=0)


# ----------------------------------------------------------------------- code generation


@pytest.mark.parametrize("chapter", sorted(live.FIGURES))
def test_generated_code_is_real_and_self_contained(chapter):
    function = js_model(live.FIGURES[chapter]().model)
    # no imaginary unit: neither the bare name I nor a complex literal survives
    assert not re.search(r"(?<![A-Za-z0-9_.$])I(?![A-Za-z0-9_$])", function.source)
    assert "Not supported" not in function.source
    assert function.source.startswith(f"function {function.name}(")
    # the names that the figures pass are exactly the declared arguments
    header = function.source.splitlines()[0]
    assert header == f"function {function.name}({', '.join(function.arguments)}) {{"


def test_split_complex_reconstructs_the_expression():
    z = sp.Symbol("z")
    x, y, w = sp.symbols("x y w", real=True)
    expression = (z**2 + 3 * sp.I * w) / (1 - z * w + sp.I)
    re_part, im_part = codegen.split_complex(expression, {z: (x, y)})
    assert not re_part.has(sp.I) and not im_part.has(sp.I)
    point = {x: 0.7, y: -1.3, w: 2.1}
    exact = complex(expression.subs(z, 0.7 - 1.3j).subs(w, 2.1))
    assert complex(re_part.subs(point)) + 1j * complex(im_part.subs(point)) == pytest.approx(exact, rel=1e-14)


def test_split_complex_refuses_symbols_of_unknown_realness():
    z, q = sp.symbols("z q")  # q: no assumption
    x, y = sp.symbols("x y", real=True)
    with pytest.raises(ValueError, match="not known to be real"):
        codegen.split_complex(z * q, {z: (x, y)})


def test_js_function_refuses_complex_or_foreign_outputs():
    x = sp.Symbol("x", real=True)
    other = sp.Symbol("other", real=True)
    with pytest.raises(ValueError, match="not real"):
        codegen.js_function("f", (x,), {"y": sp.I * x}, vector_arguments=(x,))
    with pytest.raises(ValueError, match="depends on"):
        codegen.js_function("f", (x,), {"y": x * other}, vector_arguments=(x,))
    with pytest.raises(ValueError, match="JavaScript identifier"):
        codegen.js_function("function", (x,), {"y": x}, vector_arguments=(x,))


@needs_node
def test_small_powers_are_products_and_exact():
    x = sp.Symbol("x", real=True)
    function = codegen.js_function("f", (x,), {"y": x**3 + x**-2 + sp.sqrt(x)}, vector_arguments=(x,))
    assert "Math.pow" not in function.source
    (result,) = run_js(function, [[[0.5, 2.0, 7.25]]])
    xs = np.array([0.5, 2.0, 7.25])
    np.testing.assert_allclose(result["y"], xs**3 + xs**-2 + np.sqrt(xs), rtol=1e-15)


# --------------------------------------------------------------- models against the package

HELICOPTER = piezoavc.Helicopter()
FEEDBACK = piezoavc.PAPER_FEEDBACK


@pytest.fixture(scope="module")
def figures():
    return {chapter: factory() for chapter, factory in live.FIGURES.items()}


def relative_error(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b)) / np.abs(np.asarray(b)))


@FUZZ
@given(st.floats(0.0, 60.0), st.floats(0.0, 360.0))
def test_active_model_is_active_response(gain, phase):
    figure = live.active_figure()
    out = live.evaluate(figure, gain=gain, phase_deg=phase)
    response = piezoavc.active_response(figure.grid(), gain, phase, constants=FEEDBACK)
    assert relative_error(10.0 ** out["log10_a1"], np.abs(response.a1)) < RTOL
    assert relative_error(10.0 ** out["log10_a2"], np.abs(response.a2)) < RTOL
    margin = HELICOPTER.K + piezoavc.added_stiffness(gain, phase, constants=FEEDBACK).real
    assert out["static_margin"][0] == pytest.approx(margin, rel=1e-9, abs=1e-6 * HELICOPTER.K)


def test_divergence_gain_is_the_optimum_gain():
    out = live.evaluate(live.active_figure(), [3.0], phase_deg=180.0)
    assert out["divergence_gain"][0] == pytest.approx(piezoavc.optimum_gain(), rel=1e-12)
    assert np.isnan(live.evaluate(live.active_figure(), [3.0], phase_deg=0.0)["divergence_gain"][0])


@FUZZ
@given(st.floats(0.0, 3.0), st.floats(1.0, 25.0))
def test_passive_model_is_passive_response(mass, lever):
    figure = live.passive_figure()
    out = live.evaluate(figure, absorber_mass=mass, lever_ratio=lever)
    response = piezoavc.passive_response(figure.grid(), mass, lever)
    assert relative_error(10.0 ** out["log10_a1"], np.abs(response.a1)) < RTOL
    assert relative_error(10.0 ** out["log10_a2"], np.abs(response.a2)) < RTOL


@FUZZ
@given(st.integers(2, 201), st.floats(0.05, 3.0), st.floats(0.05, 3.0))
def test_stack_model_is_stack_constants(n_layers, t_metal_mm, t_piezo_mm):
    figure = live.stack_figure()
    out = live.evaluate(figure, [t_piezo_mm], n_layers=n_layers, t_metal_mm=t_metal_mm)
    stack = piezoavc.Stack(n_layers=n_layers, t_metal=t_metal_mm * 1e-3, t_piezo=t_piezo_mm * 1e-3)
    expected = piezoavc.stack_constants(stack)
    reference = piezoavc.stack_constants()
    for name in expected._fields:
        assert out[name][0] == pytest.approx(getattr(expected, name), rel=RTOL)
        assert out[f"{name}_rel"][0] == pytest.approx(getattr(expected, name) / getattr(reference, name), rel=RTOL)
    assert (out["n_metal"][0], out["n_piezo"][0]) == (stack.n_metal, stack.n_piezo)


@pytest.mark.parametrize("first_layer", ["metal", "piezo"])
def test_layer_counts_symbolic_is_the_alternation(first_layer):
    import sympy as sp

    n = sp.Symbol("n", positive=True)
    counts = piezoavc.stack.layer_counts_symbolic(n, first_layer)
    for layers in range(1, 202):
        stack = piezoavc.Stack(n_layers=layers, first_layer=first_layer)
        assert tuple(int(c.subs(n, layers)) for c in counts) == (stack.n_metal, stack.n_piezo)


@FUZZ
@given(st.floats(51.0, 120.0))
def test_mechanism_model_is_feedback_stiffness(a_mm):
    constants = piezoavc.stack_constants()
    figure = live.mechanism_figure(constants)
    out = live.evaluate(figure, a_mm=a_mm)
    b = figure.grid()
    inside = b < 2 * a_mm
    for i in np.flatnonzero(inside)[::29]:
        expected = piezoavc.feedback_stiffness(constants, piezoavc.Mechanism(a=a_mm * 1e-3, b=b[i] * 1e-3))
        for name in ("Fs", "F0", "F1"):
            assert out[name][i] == pytest.approx(getattr(expected, name), rel=RTOL)
    assert np.all(np.isnan(out["Fs"][~inside])) and np.all(np.isnan(out["F1"][~inside]))


@FUZZ
@given(st.floats(0.0, 60.0), st.floats(0.0, 360.0), st.floats(0.0, 3.0))
def test_comparison_model_is_active_and_passive_response(gain, phase, mass):
    figure = live.comparison_figure()
    out = live.evaluate(figure, gain=gain, phase_deg=phase, absorber_mass=mass)
    r = figure.grid()
    active = piezoavc.active_response(r, gain, phase, constants=FEEDBACK).a2
    passive = piezoavc.passive_response(r, mass).a2
    assert relative_error(10.0 ** out["active_log10_a2"], np.abs(active)) < RTOL
    assert relative_error(10.0 ** out["passive_log10_a2"], np.abs(passive)) < RTOL


@FUZZ
@given(st.floats(0.0, 360.0))
def test_stability_model_is_the_response_at_the_forcing(phase):
    figure = live.stability_figure()
    out = live.evaluate(figure, phase_deg=phase)
    response = piezoavc.active_response(piezoavc.excitation_ratio(), figure.grid(), phase, constants=FEEDBACK)
    assert relative_error(10.0 ** out["log10_a2"], np.abs(response.a2)) < RTOL


@FUZZ
@given(st.floats(0.0, 60.0), st.floats(0.0, 360.0))
def test_field_model_is_feasibility_demand(gain, phase):
    figure = live.field_figure()
    loads = figure.grid()
    out = live.evaluate(figure, gain=gain, phase_deg=phase)
    demand = feasibility.demand(loads, gain, phase)
    assert relative_error(out["sensor_field"], demand.sensor_field / 1e6) < RTOL
    if gain > 1e-300:  # below, |G| |phi| underflows differently in the two routes
        assert relative_error(out["actuator_field"], demand.actuator_field / 1e6) < RTOL


# ------------------------------------------------------------------ limits against control


@pytest.mark.parametrize("phase", [0.0, 45.0, 90.0, 135.0, 180.0, 200.0, 270.0, 315.0])
@pytest.mark.parametrize("gain", [0.5, 5.0, 20.0, 24.0, 26.0, 45.0])
def test_limit_status_agrees_with_the_closed_loop_poles(phase, gain):
    """Shaded exactly where the causal loop of chapter 7 has a pole with Re s >= 0."""
    figure = live.active_figure()
    message, text = spec.limit_status(figure, gain=gain, phase_deg=phase)
    abscissa = control.spectral_abscissa(gain, phase)
    assert (message is not None) == (abscissa >= 0.0), (message, abscissa)
    static = HELICOPTER.K + piezoavc.added_stiffness(gain, phase).real <= 0.0
    if static:
        assert message == "statically divergent" and "boundary |G| = " in text
    elif message:
        assert message.startswith("oscillatory unstable")


def test_static_divergence_boundary_is_the_optimum_gain():
    figure = live.active_figure()
    optimum = piezoavc.optimum_gain()
    assert spec.limit_status(figure, gain=optimum * (1 - 1e-6), phase_deg=180.0)[0] is None
    message, text = spec.limit_status(figure, gain=optimum * (1 + 1e-6), phase_deg=180.0)
    assert message == "statically divergent" and f"{optimum:.4g}" in text


def test_field_beyond_the_coercive_field_is_marked():
    figure = live.field_figure()
    load = 1000.0
    gain = 5.0
    demand = feasibility.demand(load, gain, 180.0)
    field, sensor = demand.actuator_field / 1e6, demand.sensor_field / 1e6
    coercive = feasibility.COERCIVE_FIELD / 1e6
    message, _ = spec.limit_status(figure, gain=gain, phase_deg=180.0, P_0=load)
    assert (message == "actuator beyond the coercive field") == (field >= coercive)
    if field < coercive:
        assert (message == "sensor beyond the coercive field") == (sensor >= coercive)
    # |G| = 0 at 1 kN: no actuator field, but the sensor's own field exceeds E_c: not "within limits".
    sensor0 = feasibility.demand(load, 0.0, 180.0).sensor_field / 1e6
    assert sensor0 > coercive
    assert spec.limit_status(figure, gain=0.0, phase_deg=180.0, P_0=load)[0] == "sensor beyond the coercive field"
    assert spec.limit_status(figure, gain=0.1, phase_deg=180.0, P_0=10.0)[0] is None


# ------------------------------------------------------------------------ the declaration


def test_parameters_are_checked():
    figure = live.active_figure()
    with pytest.raises(ValueError, match=r"gain must be a number in \[0, 60\], in V/V"):
        figure.values(gain=-1.0)
    with pytest.raises(ValueError, match="phase_deg"):
        figure.values(phase_deg=float("nan"))
    with pytest.raises(ValueError, match="gain"):
        figure.values(gain="3")
    with pytest.raises(ValueError, match="has no parameter"):
        figure.values(absorber_mass=1.0)
    with pytest.raises(ValueError, match="whole number"):
        live.stack_figure().values(n_layers=10.5)
    with pytest.raises(ValueError, match="low < high"):
        live.Parameter("x", "x", "x", "m", 1.0, 0.0, 0.1, 0.5)


def test_readout_text_names_the_values():
    text = spec.readout_text(live.mechanism_figure(), b_mm=101.0)
    assert text.startswith("At b = 101.0 mm: tan Ψ = ") and "Fˢ = 8.462 × 10⁵ N/m" in text


@pytest.mark.parametrize("chapter", sorted(live.FIGURES))
def test_every_chapter_figure_renders_with_stable_names(figures, chapter):
    figure = figures[chapter]
    layout = render(figure)
    names = {model.name for model in layout.references() if getattr(model, "name", None)}
    expected = {f"{figure.key}-{suffix}" for suffix in ("figure", "curves", "readout", "status", "shade")}
    expected |= {f"{figure.key}-{p.name}" for p in figure.parameters}
    assert expected <= names, expected - names
    source = layout.select_one({"name": f"{figure.key}-curves"})
    out = live.evaluate(figure)
    for curve in figure.curves:
        np.testing.assert_array_equal(source.data[curve.output], out[curve.output])
    html = live.to_html(layout)
    assert "data-piezoavc-live=" in html and len(html) < 600_000
    assert not re.search(r"https?://|//cdn", html.replace("http://www.w3.org", ""))


@pytest.mark.parametrize("chapter", sorted(live.FIGURES))
def test_kernel_figure_draws_the_model(figures, chapter):
    figure = figures[chapter]
    kernel = KernelFigure(figure)
    parameter = figure.parameters[0]
    value = parameter.low + 0.37 * (parameter.high - parameter.low)
    value = round(value) if parameter.integer else value
    out = kernel.update(**{parameter.name: value})
    expected = live.evaluate(figure, **{**figure.values(), parameter.name: value})
    for curve in figure.curves:
        np.testing.assert_array_equal(kernel.lines[curve.output].get_ydata(), expected[curve.output])
        np.testing.assert_array_equal(out[curve.output], expected[curve.output])
    assert kernel.status == spec.limit_status(figure, **kernel.values)
    assert kernel.png()[:8] == b"\x89PNG\r\n\x1a\n"
    before = dict(kernel.values)
    with pytest.raises(ValueError, match=parameter.name):
        kernel.update(**{parameter.name: parameter.high + 10 * parameter.step})
    assert kernel.values == before


def test_kernel_figure_shades_the_unstable_gains():
    kernel = KernelFigure(live.stability_figure(), phase_deg=180.0)
    band = kernel.bands[0]
    assert band.get_visible() and band.get_x() == pytest.approx(piezoavc.optimum_gain(), rel=1e-9)
    kernel.update(phase_deg=0.0)
    assert not any(b.get_visible() for b in kernel.bands)


def test_kernel_sliders_drive_the_image_without_an_echo():
    widgets = pytest.importorskip("ipywidgets")
    kernel = KernelFigure(live.active_figure())
    box = kernel.widget()
    gain = next(w for w in box.children if isinstance(w, widgets.FloatSlider))
    sent = []
    gain._send = lambda msg, buffers=None: sent.append(msg)
    before = bytes(kernel._image.value)
    gain.set_state({"value": 30.0})  # what a message of the page does
    assert kernel.values["gain"] == 30.0
    # the image is the PNG of the new canvas, as a data: URL (the page decodes it itself)
    prefix = b"data:image/png;base64,"
    assert kernel._image.format == "url"
    assert bytes(kernel._image.value) != before and bytes(kernel._image.value).startswith(prefix)
    assert base64.b64decode(bytes(kernel._image.value)[len(prefix) :], validate=True) == kernel.png()
    assert sent == [], "the page already shows the value it sent: no echo_update"
    gain.value = 1e9  # set from Python: clamped and sent as an update
    assert gain.value == gain.max and sent[-1] == {"method": "update", "state": {"value": gain.max}, "buffer_paths": []}
    # ipywidgets' own slider would have echoed: the check above can fail
    plain, echoed = widgets.FloatSlider(), []
    plain._send = lambda msg, buffers=None: echoed.append(msg)
    plain.set_state({"value": 2.0})
    assert [m["method"] for m in echoed] == ["echo_update"]


# --------------------------------------------------------------- JavaScript against NumPy


def _call_js(figure, values, xs):
    model = figure.model()
    arguments = [list(xs)] + [values[name] for name in model.parameters] + [figure.fixed[n] for n in model.fixed]
    return arguments


@needs_node
@pytest.mark.parametrize("chapter", sorted(live.FIGURES))
def test_generated_javascript_equals_the_numpy_model(figures, chapter):
    figure = figures[chapter]
    rng = np.random.default_rng(chapter)
    cases = [figure.values()]
    for _ in range(4):
        cases.append(
            figure.values(
                **{
                    p.name: (float(rng.integers(p.low, p.high + 1)) if p.integer else float(rng.uniform(p.low, p.high)))
                    for p in figure.parameters
                }
            )
        )
    xs = figure.grid()[::7]
    results = run_js(js_model(figure.model), [_call_js(figure, values, xs) for values in cases])
    for values, js in zip(cases, results):
        expected = live.evaluate(figure, xs, **values)
        for name, column in expected.items():
            got = js[name]
            if figure.valid and name in {c.output for c in figure.curves}:
                got = np.where(js[figure.valid] > 0, got, np.nan)
            np.testing.assert_array_equal(np.isnan(got), np.isnan(column), err_msg=name)
            finite = np.isfinite(column)
            np.testing.assert_allclose(got[finite], column[finite], rtol=RTOL, atol=1e-300, err_msg=name)


def test_show_outside_a_kernel_says_what_to_use():
    with pytest.raises(RuntimeError, match="to_html"):
        live.show(live.passive_figure())


def test_bokehjs_files_exist():
    files = live.bokehjs_files()
    assert len(files) == 2 and all(path.is_file() and path.stat().st_size > 100_000 for path in files.values())


def test_power_of_ten_readout_is_the_same_in_python_and_javascript():
    """The "p" read-out style (no e-notation): four significant digits, a typeset power of ten
    outside 0.001-10 000, the same text from spec.format_number and the page's JavaScript."""
    from piezoavc.live.bokeh_figure import _HELPERS

    values = [8.4616e5, -1.6e-8, 0.25, 1234.56, 12345.6, 9.99996e-9, 1e-3, -0.000999, 0.0, 7.9]
    expected = [
        "8.462 × 10⁵",
        "-1.600 × 10⁻⁸",
        "0.2500",
        "1235",
        "12346",
        "1.000 × 10⁻⁸",
        "0.001000",
        "-9.990 × 10⁻⁴",
        "0",
        "7.900",
    ]
    assert [spec.format_number(v, "p4") for v in values] == expected
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed (needed to run the generated JavaScript)")
    script = _HELPERS + f"process.stdout.write(JSON.stringify({values!r}.map(v => fmt(v, 'p4'))));"
    out = subprocess.run([node, "-e", script], capture_output=True, text=True, check=True, timeout=60).stdout
    assert json.loads(out) == expected
