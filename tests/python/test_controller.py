"""Controller and Plant: a Python loop reproduces `hexmpc run` to 1e-12."""
import numpy as np
import pytest

import hexmpc
from conftest import TIMING_COLUMNS, config

STATE = ["x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "q0", "q1", "q2", "q3"]


def fly(scenario, sets):
    """The CLI's closed loop, written in Python with Controller and Plant: rows of (t, state,
    command, dummies, opt_error)."""
    plant = hexmpc.Plant(scenario, set=sets)
    ctrl = hexmpc.Controller(scenario, set=sets)
    rows = []
    u = ctrl.reset(plant.t, plant.measure())
    while True:
        rows.append((plant.t, plant.state, u, ctrl.dummies, ctrl.opt_error))
        if plant.done:
            break
        plant.step(u)
        u = ctrl.update(plant.t, plant.measure())
    return rows


@pytest.mark.parametrize("scenario, sets", [
    (config("recommended/case1.json"), {"/simulation/duration": 3}),
    # The Sec. 5 experiment: a nominal controller, rotor 6 stopping in flight, a switch, the
    # paper's sensor rates and delays.
    (config("experiment/fto.json"), {"/simulation/duration": 6.5}),
    # A vehicle that is not the model: rotor lag, a heavier airframe, a gusty disturbance.
    (config("recommended/case3.json"), {"/simulation/duration": 2, "/plant/rotor_time_constant": 0.02,
                                        "/plant/mass_scale": 1.05, "/plant/disturbance/force_noise_std": 0.2,
                                        "/plant/disturbance/correlation_time": 0.1}),
])
def test_a_python_loop_reproduces_hexmpc_run(scenario, sets):
    reference = hexmpc.run(scenario, set=sets)
    assert reference.status != "diverged"
    tr = reference.trace
    rows = fly(scenario, sets)
    assert len(rows) == len(tr["t"])
    t = np.array([r[0] for r in rows])
    x = np.array([r[1] for r in rows])
    u = np.array([r[2] for r in rows])
    np.testing.assert_allclose(t, tr["t"], rtol=0, atol=1e-12)
    for i, c in enumerate(STATE):
        np.testing.assert_allclose(x[:, i], tr[c], rtol=0, atol=1e-12, err_msg=c)
    for i in range(6):
        np.testing.assert_allclose(u[:, i], tr[f"u{i + 1}_cmd"], rtol=0, atol=1e-12)
    dummies = np.array([r[3] for r in rows])
    opt = np.array([r[4] for r in rows])
    np.testing.assert_allclose(dummies[:, 0], tr["u1_dummy"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(opt, tr["opt_error"], rtol=0, atol=1e-12)


def test_controller_reports_its_update():
    c = hexmpc.Controller(config("recommended/case1.json"))
    assert c.status == "not_started" and c.opt_error is None
    x0 = np.array(c.scenario["initial_state"]["position"] + c.scenario["initial_state"]["velocity"]
                  + c.scenario["initial_state"]["angular_velocity"] + c.scenario["initial_state"]["quaternion"])
    u = c.reset(0.0, x0)
    assert u.shape == (6,) and c.status == "ok" and c.name == "cgmres-quaternion"
    assert c.opt_error >= 0 and c.update_us > 0 and c.dummies.shape == (6,)
    assert np.isfinite(u).all()
    assert set(c.extras) >= {"opt_error", "update_us", "u1_dummy"}
    with pytest.raises(ValueError, match="not after"):
        c.update(0.0, x0)
    with pytest.raises(TypeError):
        c.update(c.dt, x0[:12])  # pybind11's Eigen conversion: 13 numbers or nothing
    c.update(c.dt, list(x0))    # any sequence of 13 numbers


def test_update_before_reset_and_a_diverging_update():
    c = hexmpc.Controller(config("recommended/case1.json"), set={"/controller/residual_limit": 1e-9})
    with pytest.raises(ValueError, match="reset"):
        c.update(0.0, np.zeros(13))
    plant = hexmpc.Plant(config("recommended/case1.json"))
    with pytest.raises(hexmpc.NumericalError, match="residual_limit") as e:
        u = c.reset(0.0, plant.measure())
        for _ in range(500):
            plant.step(u)
            u = c.update(plant.t, plant.measure())
    assert e.value.result is None and c.status == "diverged" and "residual_limit" in c.message


def test_plant_steps_and_ends():
    p = hexmpc.Plant(config("recommended/case1.json"), set={"/simulation/duration": 0.003})
    x = p.reset()
    while not p.done:
        x = p.step(np.full(6, 2.0))
    assert p.k == 3 and p.t == 0.003
    assert p.applied[5] == 0.0 and p.applied[0] == 2.0  # case 1: rotor 6 stopped
    with pytest.raises(ValueError, match="over"):
        p.step(np.zeros(6))
    assert x[2] != 0.0
    p.reset()
    with pytest.raises(ValueError, match="non-finite command \\(u2_cmd\\)"):
        p.step(np.array([1.0, np.nan, 1, 1, 1, 1]))


def test_one_controller_in_two_threads_is_refused_not_a_crash():
    import threading
    c = hexmpc.Controller(config("recommended/case1.json"))
    plant = hexmpc.Plant(config("recommended/case1.json"))
    c.reset(0.0, plant.measure())
    outcomes = []

    def hammer(offset):
        for k in range(1, 300):
            try:
                c.update(k * 1e-3 + offset, plant.state)
                outcomes.append("ok")
            except hexmpc.NumericalError:
                outcomes.append("diverged")  # a frozen state at jumping times may; not the point here
            except RuntimeError as e:
                outcomes.append("busy" if "in use by another thread" in str(e) else repr(e))
            except ValueError:
                outcomes.append("late")  # the other thread's t was already later

    threads = [threading.Thread(target=hammer, args=(o,)) for o in (0.0, 1e-4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert set(outcomes) <= {"ok", "busy", "late", "diverged"}, set(outcomes)
    assert "ok" in outcomes


@pytest.mark.parametrize("delay", [0.0, 0.01])
def test_a_python_loop_with_the_detector_reproduces_hexmpc_run(delay):
    """Issue 27: the detector is fed step by step (Plant.accelerometer into Controller.update) and
    reconfigures as `hexmpc run` does: the same isolation, the same trace and detector statistic
    to 1e-12. With a sensor delay the accelerometer reads its t = 0 value until its first delayed
    sample: the rotors spun up to the first command in both (the Plant read them stopped before,
    a statistic of 13.9 against the run's 0.57 in the first 10 ms)."""
    scenario = config("detection/fto.json")
    sets = {"/simulation/duration": 5.6, "/sensors/delay": delay}
    reference = hexmpc.run(scenario, set=sets)
    plant = hexmpc.Plant(scenario, set=sets)
    ctrl = hexmpc.Controller(scenario, set=sets)
    with pytest.raises(ValueError, match="specific_force=plant.accelerometer"):
        ctrl.reset(plant.t, plant.state)
    states, statistic = [], []
    u = ctrl.reset(plant.t, plant.measure(), specific_force=plant.accelerometer)
    while True:
        states.append(plant.state)
        statistic.append(ctrl.extras["det_statistic"])
        if plant.done:
            break
        plant.step(u)
        u = ctrl.update(plant.t, plant.measure(), specific_force=plant.accelerometer)
    isolations = ctrl.isolations
    expected = reference.summary["detection"]["isolations"]
    if delay == 0.0:  # (with 10 ms the detector, which models no delay, isolates more: the run's too)
        assert [i["stopped_rotors"] for i in isolations] == [[6]]
    assert [i["stopped_rotors"] for i in isolations] == [i["stopped_rotors"] for i in expected]
    assert 5.0 < isolations[0]["t"] <= 5.05
    for got, want in zip(isolations, expected):
        for key in ("t", "residual_left", "runner_up_left", "ambiguous_for"):
            assert got[key] == pytest.approx(want[key], abs=1e-12), key
        assert got["runner_up_stopped_rotors"] == want["runner_up_stopped_rotors"]
    tr = reference.trace
    np.testing.assert_allclose(np.array(states), np.column_stack([tr[c] for c in STATE]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.array(statistic), tr["det_statistic"], rtol=0, atol=1e-12)
    assert max(statistic[: int(0.02 / ctrl.dt)]) < 1.0  # no start-up residual


def test_a_standalone_detector_isolates_as_the_controllers_own():
    """Issue 27: hexmpc.Detector, fed what the Controller's detector is fed (the reading, the
    accelerometer, the command of the sample that ended), isolates rotor 6 as it does, at the same
    time and with the same figures, and its trace columns are the controller's."""
    scenario = config("detection/fto.json")
    sets = {"/simulation/duration": 5.6}
    plant = hexmpc.Plant(scenario, set=sets)
    ctrl = hexmpc.Controller(scenario, set=sets)
    det = hexmpc.Detector(scenario, set=sets)
    assert det.name == "wrench" and det.dt == ctrl.dt
    x, f = plant.measure(), plant.accelerometer
    assert not det.observe(plant.t, x, f, np.zeros(6))
    u = ctrl.reset(plant.t, x, specific_force=f)
    isolated_at = []
    while not plant.done:
        plant.step(u)
        x, f = plant.measure(), plant.accelerometer
        if det.observe(plant.t, x, f, u):
            isolated_at.append(plant.t)
        u = ctrl.update(plant.t, x, specific_force=f)
        assert det.values["det_statistic"] == ctrl.extras["det_statistic"]
    assert det.isolations == ctrl.isolations
    assert [i["stopped_rotors"] for i in det.isolations] == [[6]]
    assert isolated_at == [det.isolations[0]["t"]]
    assert det.figures["threshold"] == 5.0 and det.figures["max_statistic"] > 5.0
    with pytest.raises(ValueError, match="not after"):
        det.observe(plant.t, x, f, u)
    with pytest.raises(ValueError, match="specific_force"):
        det.observe(plant.t + 1.0, x, None, u)
    det.reset()
    assert det.isolations == [] and det.alarms == []
    with pytest.raises(ValueError, match="/detector"):
        hexmpc.Detector(config("paper/case1.json"))


def test_a_python_loop_with_the_esc_detector_reproduces_hexmpc_run():
    """Issue 27: Plant.rotor_speeds (the ESC telemetry) into Controller.update reconfigures as
    `hexmpc run` does with the ESC detector: the same isolation, the same trace to 1e-12, and a
    standalone Detector of the same scenario isolates at the same time."""
    scenario = config("detection/fto.json")
    sets = {"/simulation/duration": 5.3, "/sensors/esc": {"rate": 1000, "noise_std": 5},
            "/detector/type": "esc"}
    reference = hexmpc.run(scenario, set=sets)
    plant = hexmpc.Plant(scenario, set=sets)
    ctrl = hexmpc.Controller(scenario, set=sets)
    det = hexmpc.Detector(scenario, set=sets)
    assert det.name == "esc"
    with pytest.raises(ValueError, match="rotor_speeds=plant.rotor_speeds"):
        ctrl.reset(plant.t, plant.state)
    x = plant.measure()
    assert np.all(plant.rotor_speeds == 0.0)  # at t = 0 the ESC reads with the first set-points
    u = ctrl.reset(plant.t, x, rotor_speeds=plant.rotor_speeds)
    det.observe(plant.t, x, command=np.zeros(6), rotor_speeds=plant.rotor_speeds)
    states, speeds, isolated_at = [], [], []
    while True:
        states.append(plant.state)
        if plant.done:
            break
        plant.step(u)
        if plant.k == 1:
            speeds.append(plant.rotor_speeds)  # the t = 0 reading, after the first step
        x = plant.measure()
        speeds.append(plant.rotor_speeds)
        if det.observe(plant.t, x, command=u, rotor_speeds=plant.rotor_speeds):
            isolated_at.append(plant.t)
        u = ctrl.update(plant.t, x, rotor_speeds=plant.rotor_speeds)
    isolations = ctrl.isolations
    assert [i["stopped_rotors"] for i in isolations] == [[6]]
    assert 5.0 < isolations[0]["t"] <= 5.02
    expected = reference.summary["detection"]["isolations"]
    assert isolations[0]["t"] == pytest.approx(expected[0]["t"], abs=1e-12)
    assert isolated_at == [isolations[0]["t"]]
    tr = reference.trace
    np.testing.assert_allclose(np.array(states), np.column_stack([tr[c] for c in STATE]), rtol=0, atol=1e-12)
    esc = np.column_stack([tr["esc_w%d" % i] for i in range(1, 7)])
    np.testing.assert_allclose(np.array(speeds)[: len(esc)], esc, rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="rotor_speeds"):
        det.observe(plant.t + 1.0, x, command=u)
