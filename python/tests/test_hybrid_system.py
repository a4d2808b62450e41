"""vibrocoat.HybridSystem: a hybrid automaton from Python callables, run by the library's event
layer on CVODE; the bouncing ball against its closed form."""
import math
import signal
import threading

import numpy as np
import pytest

import vibrocoat
from conftest import near

G, E, H, CAPTURE = 9.81, 0.5, 1.0, 1e-3


def bouncing_ball(with_rates=True, capture=CAPTURE):
    def impact(t, x, p):
        v = -E * x[1]
        return ("rest", []) if v < capture else ("flight", [0.0, v])

    guard = vibrocoat.Guard("impact", value=lambda t, x, p: x[0], reset=impact,
                            direction="falling",
                            rate=(lambda t, x, p: x[1]) if with_rates else None)
    flight = vibrocoat.Mode("flight", 2, field=lambda t, x, p: np.array([x[1], -G]),
                            guards=[guard], max_step=0.05)
    return vibrocoat.HybridSystem([flight, vibrocoat.Mode("rest", 0)])


def closed_form_impacts(n):
    """t_k = t_1 (1 + 2 e (1 - e^(k-1)) / (1 - e)), t_1 = sqrt(2 h / g)."""
    t1 = math.sqrt(2 * H / G)
    return [t1 * (1 + 2 * E * (1 - E ** (k - 1)) / (1 - E)) for k in range(1, n + 1)]


def test_bouncing_ball_impact_times_match_the_closed_form_and_it_comes_to_rest():
    r = bouncing_ball().run("flight", [H, 0.0], t_end=3.0, rtol=1e-11, atol=1e-13)
    ev = r["events"]
    impacts = ev["t"][np.array(ev["name"]) == "impact"]
    expected = closed_form_impacts(len(impacts))
    # The flight is a parabola: CVODE at rtol 1e-11 and event roots to round-off; errors add up
    # over the bounces (each start carries the previous impact's error).
    for got, want in zip(impacts, expected):
        assert near(got, want, 1e-9, 1e-10), (got, want)
    # The capture: the first rebound slower than CAPTURE (e^k v_1 < capture) ends in rest.
    v1 = math.sqrt(2 * G * H)
    k_capture = math.ceil(math.log(CAPTURE / (E * v1)) / math.log(E)) + 1
    assert len(impacts) == k_capture
    assert r["modes"][ev["mode_after"][-2]] == "rest" and r["final"]["mode"] == 1
    # Rebound speeds: e^k sqrt(2 g h) just after impact k (x_after is (y, v)); absolute error
    # g times the impact-time error (1e-10 s above), relative the integration's.
    after = ev["x_after"][np.array(ev["name"]) == "impact"]
    for k in range(len(impacts) - 1):
        assert near(after[k, 1], E ** (k + 1) * v1, 1e-8, G * 1e-10)
    assert r["stats"]["python_callbacks"] > 0 and r["stats"]["steps"] > 0


def test_without_rates_the_same_impacts_are_found_by_the_sign_changes_of_the_samples():
    # Up to t = 1.2 s every flight lasts over two sample steps (0.05 s): sign changes suffice.
    a = bouncing_ball(with_rates=True).run("flight", [H, 0.0], t_end=1.2)
    b = bouncing_ball(with_rates=False).run("flight", [H, 0.0], t_end=1.2)
    assert len(a["events"]["t"]) == len(b["events"]["t"])
    assert np.allclose(a["events"]["t"], b["events"]["t"], rtol=1e-9, atol=1e-12)


def test_dense_samples_follow_the_parabola_of_the_first_flight():
    r = bouncing_ball().run("flight", [H, 0.0], t_end=0.4, sample_dt=0.01)
    s = r["samples"]
    assert len(s["t"]) == 40
    t = s["t"]
    first = t < math.sqrt(2 * H / G)
    assert np.allclose(s["x"][first, 0], H - 0.5 * G * t[first] ** 2, rtol=0, atol=1e-9)


def test_terminal_guard_without_reset_stops_the_run_at_the_event():
    apex = vibrocoat.Guard("apex", value=lambda t, x, p: x[1], direction="falling")
    up = vibrocoat.Mode("up", 2, field=lambda t, x, p: [x[1], -G], guards=[apex], max_step=0.1)
    r = vibrocoat.HybridSystem([up]).run("up", [0.0, 5.0], t_end=10.0)
    assert r["events"]["name"][1] == "apex"
    assert near(r["events"]["t"][1], 5.0 / G, 1e-9, 1e-12)
    assert near(r["final"]["x"][0], 25.0 / (2 * G), 1e-9, 1e-12)


def test_errors_of_callbacks_propagate_with_their_python_type():
    def bad_field(t, x, p):
        raise ZeroDivisionError("from the field")

    m = vibrocoat.Mode("m", 1, field=bad_field)
    with pytest.raises(ZeroDivisionError, match="from the field"):
        vibrocoat.HybridSystem([m]).run("m", [0.0], t_end=1.0)
    m = vibrocoat.Mode("m", 1, field=lambda t, x, p: [1.0, 2.0])
    with pytest.raises(ValueError, match="must return 1 numbers"):
        vibrocoat.HybridSystem([m]).run("m", [0.0], t_end=1.0)


def test_ctrl_c_during_a_run_raises_keyboard_interrupt_from_the_next_callback():
    calls = []

    def field(t, x, p):
        calls.append(t)
        if len(calls) == 50:
            signal.raise_signal(signal.SIGINT)
        return [1.0]

    m = vibrocoat.Mode("m", 1, field=field, max_step=1e-3)
    with pytest.raises(KeyboardInterrupt):
        vibrocoat.HybridSystem([m]).run("m", [0.0], t_end=100.0)
    assert 50 <= len(calls) <= 51


def test_events_accumulating_faster_than_the_zeno_window_are_a_runtime_error_saying_when():
    # x' = 1 and a reset that puts x 1e-9 below the guard: an event every 1e-9 s from t = 0.5.
    tick = vibrocoat.Guard("tick", value=lambda t, x, p: x[0] - 0.5, direction="rising",
                           reset=lambda t, x, p: ("m", [0.5 - 1e-9]))
    m = vibrocoat.Mode("m", 1, field=lambda t, x, p: [1.0], guards=[tick], max_step=0.1)
    with pytest.raises(RuntimeError, match=r"numerical failure at t = 0.5000000.* s: Zeno behaviour: "
                                           r"50 events within"):
        vibrocoat.HybridSystem([m]).run("m", [0.0], t_end=1.0, zeno_events=50, zeno_window=1e-6)


def test_runs_in_threads_release_the_gil_and_give_the_serial_results():
    serial = [bouncing_ball().run("flight", [h, 0.0], t_end=2.0)["events"]["t"] for h in (0.5, 1.0, 1.5)]
    out = [None] * 3

    def work(i, h):
        out[i] = bouncing_ball().run("flight", [h, 0.0], t_end=2.0)["events"]["t"]

    threads = [threading.Thread(target=work, args=(i, h)) for i, h in enumerate((0.5, 1.0, 1.5))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, out):
        assert np.array_equal(a, b)


def test_bad_construction_is_a_value_error():
    with pytest.raises(ValueError, match="dimension 9"):
        vibrocoat.HybridSystem([vibrocoat.Mode("big", 9, field=lambda t, x, p: x)])
    with pytest.raises(ValueError, match="needs a field"):
        vibrocoat.HybridSystem([vibrocoat.Mode("m", 1)])
    with pytest.raises(ValueError, match="allowed: falling, rising, either"):
        vibrocoat.Guard("g", value=lambda t, x, p: 0.0, direction="down")
    with pytest.raises(ValueError, match="no mode named 'nope'"):
        bouncing_ball().run("nope", [1.0, 0.0], t_end=1.0)
