"""RehabController at its nominal parameters, never told the leg's truth, coupled to the OpenSim
musculoskeletal leg (examples/opensim-leg/, built by its build.sh into
target/fmu/examples/OpenSimLeg.fmu): Gauss-Seidel at 1 ms as in examples/cosim_fmpy.py, and a
Jacobi master (both FMUs stepped on the previous point's values).

The leg runs OpenSim in Python at 2-3 times real time, so every run is made once, all of them
at once on a process per core (opensim_cosim.run_all), and the tests read what they need: the
weak patient for 120 s, the strong one for 120 s, the passive one for 60 s and the shove for
30 s under Gauss-Seidel; under Jacobi the same patients for 30 s each, which covers the initial
stop, its exit, two cycles of assistance and the shove with its recovery; 2 s with
adapt = false. Rows every 10 ms.

Each figure the README's section gives is a test here, at the limit the section states.
"""

import math
import sys

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import opensim_cosim as oc
from conftest import built

sys.path.insert(0, str(oc.SOURCES))

A = math.pi / 12  # a of Table 1: a stop begins at ||e|| >= a
B = math.pi / 18  # b: a supervisor stop ends at ||e|| <= b
EXIT, EXIT_TOL = 4.435, 0.05
SHOVE_START, SHOVE_END = 7.5, 9.5  # examples/opensim-leg/scenarios/shove.toml

JOBS = {
    "weak": ("cosim", dict(scenario="weak", stop=120.0)),
    "strong": ("cosim", dict(scenario="strong", stop=120.0)),
    "passive": ("cosim", dict(scenario="passive", stop=60.0)),
    "shove": ("cosim", dict(scenario="shove", stop=30.0)),
    "jacobi weak": ("cosim", dict(scenario="weak", stop=30.0, jacobi=True)),
    "jacobi strong": ("cosim", dict(scenario="strong", stop=30.0, jacobi=True)),
    "jacobi passive": ("cosim", dict(scenario="passive", stop=30.0, jacobi=True)),
    "jacobi shove": ("cosim", dict(scenario="shove", stop=30.0, jacobi=True)),
    "adapt false": ("cosim", dict(scenario="weak", stop=2.0, controller={"adapt": False})),
    "twins": ("twins", dict(stop=1.0)),
    "rehab-cosim": ("rehab-cosim", dict(stop=6.0)),
}
MASTERS = ["gauss-seidel", "jacobi"]


def name(master, scenario):
    return scenario if master == "gauss-seidel" else f"jacobi {scenario}"


@pytest.fixture(scope="module")
def runs():
    why = oc.problem()
    if why:
        pytest.fail(why)
    built("RehabController.fmu")
    jobs = dict(JOBS)
    if oc.python_library() is None:  # test_rehab_cosim_runs_the_leg says so
        del jobs["rehab-cosim"]
    out = oc.run_all(jobs)
    for n, r in out.items():
        if "wall" in r:
            print(f"{n}: {r['time'][-1] + oc.STEP * oc.EVERY:.0f} s in {r['wall']:.1f} s")
    return out


def exit_time(r):
    below = np.nonzero(r["beta"] < 1.0)[0]
    assert below.size, "the controller never leaves the initial stop"
    return float(r["time"][below[0]])


def stops_after(r, t0):
    """Times at which a stop begins after t0."""
    t, stopped = r["time"], r["mode"] == 0
    starts = np.nonzero(stopped[1:] & ~stopped[:-1])[0] + 1
    return [float(t[i]) for i in starts if t[i] > t0]


def last_cycle_rms(r):
    t = r["time"]
    end = t[-1] + oc.STEP * oc.EVERY
    cycle = t >= end - 10.0 - 1e-9
    return float(np.sqrt(np.mean(r["e_norm"][cycle] ** 2)))


def excursion(r):
    """The leg's largest distance from q0 before the exit, rad."""
    t = r["time"]
    q = np.stack([r["q1"], r["q2"]], axis=1)
    before = t < exit_time(r)
    return float(np.linalg.norm(q[before] - q[0], axis=1).max())


# --- the FMU ---------------------------------------------------------------------------------


def test_the_fmu_has_leg2dofs_interface():
    why = oc.problem()
    if why:
        pytest.fail(why)
    ours = {v.name: v for v in read_model_description(str(oc.LEG_FMU)).modelVariables}
    theirs = {v.name: v for v in read_model_description(str(built("Leg2Dof.fmu"))).modelVariables}
    contract = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2",
                "q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y", "x", "y"]
    for n in contract:
        assert ours[n].causality == theirs[n].causality, n
        assert ours[n].type == theirs[n].type == "Real", n
        assert ours[n].unit == theirs[n].unit, (n, ours[n].unit, theirs[n].unit)
    s = ours["scenario"]
    assert (s.type, s.causality, s.variability) == ("String", "parameter", "fixed")
    assert validate_fmu(str(oc.LEG_FMU)) == []
    md = read_model_description(str(oc.LEG_FMU))
    assert md.generationTool.startswith("PythonFMU")
    # its inputs start at the torque that holds q0 against this leg's gravity and muscles
    # (Leg2Dof's: the nominal model's 78.6 and 27.2 N.m)
    assert 30.0 < float(ours["tau1"].start) < 45.0
    assert 5.0 < float(ours["tau2"].start) < 15.0


def test_the_scenario_is_found_by_name_or_path_and_refused_otherwise(tmp_path):
    import cosim_fmpy

    why = oc.problem()
    if why:
        pytest.fail(why)

    def fh(scenario):
        leg = cosim_fmpy.Slave(str(oc.LEG_FMU), params={"scenario": scenario})
        out = leg.fmu.getReal(leg.vrs(["Fh_x", "Fh_y"]))
        leg.close()
        return math.hypot(*out)

    # the weak patient's 3 N along and 0.3 N across the path at t = 0, from its muscles
    assert fh("weak") == pytest.approx(math.hypot(3.0, 0.3), rel=0.02)
    assert fh("passive") == 0.0
    text = (oc.ROOT / "scenarios" / "weak.toml").read_text().replace("f_par = -3.0", "f_par = -6.0")
    path = tmp_path / "weaker.toml"
    path.write_text(text)
    assert fh(str(path)) == pytest.approx(math.hypot(6.0, 0.3), rel=0.02)
    with pytest.raises(Exception):
        fh("nonexistent")


def test_the_moment_arm_table_is_opensims():
    import leg_model

    lm = leg_model.LegModel()
    arms = leg_model.MomentArms(lm)
    rng = np.random.default_rng(3)
    errors = []
    for _ in range(60):
        q = (rng.uniform(-0.17, 2.09), rng.uniform(-2.44, 0.0))
        table = arms.at(q)
        errors += [abs(table[i] - lm.moment_arm(q, i)) for i in range(len(leg_model.MUSCLES))]
    # within 1e-6 m but next to where a path starts or stops wrapping (a kink of the arm)
    assert np.median(errors) < 1e-6 and max(errors) < 3e-5, (np.median(errors), max(errors))
    # and the arms are the physiological ones of the model's docstring at q0
    r = [abs(x) for x in arms.at(leg_model.Q0)]
    assert r == pytest.approx([0.035, 0.06, 0.03, 0.045], abs=0.006)


def test_inputs_written_between_steps_reach_the_integrator():
    """The torque set after a step changes the next one exactly as a new Manager started from
    the same state with that torque does (the documented way to change controls)."""
    import leg_model

    def run(new_manager):
        leg = leg_model.Leg("weak", scenario_dirs=[oc.SOURCES / "scenarios",
                                                   oc.ROOT / "scenarios"])
        leg.tau = leg.holding_torque()
        for k in range(20):
            leg.step(k * 1e-3, 1e-3)
        leg.tau = [leg.tau[0] + 5.0, leg.tau[1] - 3.0]
        if new_manager:
            leg.restart()
        for k in range(20, 30):
            leg.step(k * 1e-3, 1e-3)
        return np.array(leg.qv + leg.dqv)

    same, fresh = run(False), run(True)
    assert np.abs(same - fresh).max() < 1e-12, same - fresh
    # the change did reach the leg: 5 N.m over 10 ms moves it by more than that tolerance
    leg = leg_model.Leg("weak", scenario_dirs=[oc.ROOT / "scenarios"])
    leg.tau = leg.holding_torque()
    for k in range(30):
        leg.step(k * 1e-3, 1e-3)
    assert np.abs(np.array(leg.qv + leg.dqv) - same).max() > 1e-4


def test_rehab_cosim_runs_the_leg(runs):
    """The leg drops into the project's own master unchanged (a Rust host: Python preloaded)."""
    if "rehab-cosim" not in runs:
        pytest.skip("this Python has no shared libpython to preload into rehab-cosim")
    r = runs["rehab-cosim"]
    assert r["returncode"] == 0, r["stderr"]
    s = r["summary"]
    assert s["leg"] == "OpenSimLeg" and s["safety_stop_count"] == 0
    assert abs(s["initial_stop_s"] - EXIT) <= EXIT_TOL


def test_two_instances_in_one_process_agree(runs):
    tw = runs["twins"]
    assert np.array_equal(tw["a"], tw["b"])
    assert np.ptp(tw["a"][:, 4:6]) > 0.1  # the weak patient's force varies: the runs did move


# --- the weak patient: the initial stop, its exit, assistance --------------------------------

@pytest.mark.parametrize("master", MASTERS)
def test_the_initial_stop_holds_the_leg_within_a_milliradian(runs, master):
    assert excursion(runs[name(master, "weak")]) <= 1e-3


@pytest.mark.parametrize("master", MASTERS)
def test_the_initial_stop_learns_what_it_cancels_before_the_exit(runs, master):
    """The controller starts from its nominal robot, whose holding torque at q0 is some 41 N.m
    more than this leg needs at the hip. The stop a run starts in cancels the observer's
    estimate of that torque (the hold alone gave way by 1.5 mrad) and learns it into the
    estimated model, so that by the exit the observer finds almost nothing left: what was
    cancelled does not vanish from the command when the stop lets go."""
    r = runs[name(master, "weak")]
    t = r["time"]
    dist = np.hypot(r["tau_dist1"], r["tau_dist2"])
    before = t < exit_time(r)
    peak = dist[before].max()
    assert peak > 20.0  # the nominal model misses this leg by tens of N.m at first
    assert dist[before][-1] <= 0.1 * peak


@pytest.mark.parametrize("master", MASTERS)
def test_the_initial_stop_ends_at_4_435_s(runs, master):
    assert abs(exit_time(runs[name(master, "weak")]) - EXIT) <= EXIT_TOL


@pytest.mark.parametrize("master", MASTERS)
def test_weak_no_stop_after_the_exit_and_the_last_cycle_tracks(runs, master):
    r = runs[name(master, "weak")]
    assert stops_after(r, exit_time(r)) == []
    assert np.all(r["mode"][r["time"] > exit_time(r)] == 1)  # robot-dominant throughout
    assert last_cycle_rms(r) <= 0.02


def test_the_weak_patient_lags_as_leg2dofs_does(runs):
    """The muscles make the intended force: r_par of every full cycle is near the scenario's
    f_par = -3 N (the controller reads the cuff force with its own, nominal kinematics)."""
    r = runs["weak"]
    for c in range(3, 13):
        r_par = r["r_par"][np.nonzero(r["cycle"] == c)[0][0]]
        assert -3.5 < r_par < -2.5, (c, r_par)


# --- the strong and the passive patients ----------------------------------------------------


@pytest.mark.parametrize("master", MASTERS)
def test_strong_reaches_patient_dominant_mode_with_the_error_below_a(runs, master):
    r = runs[name(master, "strong")]
    t = r["time"]
    patient = np.nonzero(r["mode"] == 2)[0]
    assert patient.size, "never patient-dominant"
    after = t >= t[patient[0]]
    assert r["e_norm"][after].max() < A
    assert stops_after(r, exit_time(r)) == []


@pytest.mark.parametrize("master", MASTERS)
def test_passive_no_stop_after_the_exit(runs, master):
    r = runs[name(master, "passive")]
    assert stops_after(r, exit_time(r)) == []


@pytest.mark.parametrize("master", MASTERS)
def test_passive_tracks_as_the_weak_patient_does(runs, master):
    assert last_cycle_rms(runs[name(master, "passive")]) <= 0.02


@pytest.mark.parametrize("master", MASTERS)
def test_passive_tracking_in_patient_dominant_mode(runs, master):
    """How it tracks: a passive patient reads as able (r_par = 0 > c), so the controller is
    patient-dominant from the first evaluation, with no position feedback; the observer
    cancels the muscles' passive moments (up to 8 N.m at the knee) 17 ms behind them, and each
    cycle's RMS error stays between 0.01 and 0.02 rad (0.0144 in the first, up by about
    0.5 mrad a cycle)."""
    r = runs[name(master, "passive")]
    t = r["time"]
    assert np.all(r["mode"][t > 12.6] == 2)
    for c in range(1, int(round(t[-1] / 10.0)) + 1):
        cycle = (t >= 10.0 * c) & (t < 10.0 * (c + 1))
        if cycle.any():
            rms = float(np.sqrt(np.mean(r["e_norm"][cycle] ** 2)))
            assert 0.01 < rms <= 0.02, (c, rms)


def test_a_passive_patient_sends_no_force_though_its_muscles_pull(runs):
    r = runs["passive"]
    assert np.abs(r["Fh_x"]).max() == 0.0 and np.abs(r["Fh_y"]).max() == 0.0
    # the relaxed vasti, stretched at 80 deg of knee flexion, pull all the same
    assert r["F_vasti"].max() > 100.0


# --- the shove -------------------------------------------------------------------------------


@pytest.mark.parametrize("master", MASTERS)
def test_the_shove_stops_the_robot_holds_the_leg_and_the_run_resumes(runs, master):
    r = runs[name(master, "shove")]
    t = r["time"]
    dq = np.hypot(r["dq1"], r["dq2"])
    q = np.stack([r["q1"], r["q2"]], axis=1)
    stops = stops_after(r, SHOVE_START)
    # a stop within 0.5 s of the push
    assert stops and stops[0] - SHOVE_START <= 0.5, stops
    stop = stops[0]
    # the leg at rest within 2 s, and held there while the push lasts
    rest = np.nonzero((t > stop) & (dq < 5e-3))[0]
    assert rest.size and t[rest[0]] - stop <= 2.0
    held = (t >= t[rest[0]]) & (t <= SHOVE_END)
    assert np.all(r["mode"][held] == 0)
    # (within 10 mrad: the 250 N thrust is beyond the sensor's Fh_max, so the controller does
    # not neutralise a force it cannot trust; the observer finds what the leg really feels and
    # the stop cancels that, 1/K_o = 17 ms behind it, most of all as the thrust ends)
    assert np.linalg.norm(q[held] - q[rest[0]], axis=1).max() <= 0.010
    # the run resumes: the stop ends after the push, and the run ends moving on the path again,
    # robot-dominant and tracking
    assert np.any((t > SHOVE_END) & (r["mode"] != 0))
    end = t >= t[-1] - 0.5
    assert np.all(r["mode"][end] == 1)
    assert r["e_norm"][end].max() <= 0.02


# --- adapt = false -----------------------------------------------------------------------------


def test_without_adaptation_the_initial_stop_throws_the_leg_up(runs):
    """The paper's law: the stop only damps, on the nominal robot's gravity, which is twice
    this leg's. The 41 N.m too much lifts the leg out of q0 at once; the supervisor stops on
    its speed within 0.4 s, the knee runs into its extension limit and the hip past 75 deg, and
    the controller stays stopped."""
    r = runs["adapt false"]
    t = r["time"]
    q = np.stack([r["q1"], r["q2"]], axis=1)
    assert np.linalg.norm(q[t <= 0.2] - q[0], axis=1).max() > 0.1
    first = np.nonzero(r["supervisor_stop"] > 0)[0]
    assert first.size and t[first[0]] <= 0.4
    assert np.all(r["mode"] == 0)
    assert r["q2"].max() > 0.0  # past full extension: only the joint-limit force stops it
    assert r["q2"].max() < math.radians(20.0)  # 13 deg measured
    assert r["q1"].max() > math.radians(75.0)


# --- what the controller learned about the leg ------------------------------------------------


def test_what_the_controller_learned_about_the_leg(runs):
    """The weak run's estimated model at 120 s against OpenSim's leg (deliverable 3, README).
    Written to target/fmu/examples/opensim_leg_estimate.txt."""
    import leg_model

    r = runs["weak"]
    th = [float(r[f"theta_hat{i}"][-1]) for i in range(1, 12)]
    lm = leg_model.LegModel()
    s = lm.seg
    m1, m2 = s["thigh"]["mass"], s["shank_foot"]["mass"]
    l1, lc1, lc2 = s["thigh"]["length"], s["thigh"]["com"], s["shank_foot"]["com"]
    i1, i2 = s["thigh"]["inertia"], s["shank_foot"]["inertia"]
    g = leg_model.G
    truth = [i1 + m1 * lc1**2 + i2 + m2 * (l1**2 + lc2**2), m2 * l1 * lc2,
             i2 + m2 * lc2**2, (m1 * lc1 + m2 * l1) * g, m2 * lc2 * g]
    # the controller's nominal robot (Table 1): its starting estimate
    nominal = [0.72 + 8 * (0.25 + 0.16), 1.6, 1.28, 6.4 * 9.81, 3.2 * 9.81]
    lines = ["theta  estimate  nominal  OpenSim leg"]
    for i in range(5):
        lines.append(f"{i + 1:5d}  {th[i]:8.3f}  {nominal[i]:7.3f}  {truth[i]:8.3f}")
    for i in range(5, 11):
        lines.append(f"{i + 1:5d}  {th[i]:8.3f}  (friction, stiffness, offsets)")

    def est_gravity(q):
        c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
        return [th[3] * c1 + th[4] * c12, th[4] * c12]

    def est_passive(q):
        return [th[7] * q[0] + th[9], th[8] * q[1] + th[10]]

    w = 0.2 * math.pi
    postures = [("q0", leg_model.Q0)] + [
        (f"path, t = {tt} s", (math.pi / 6 - math.pi / 12 * math.cos(w * tt),
                               -math.pi / 3 + math.pi / 9 * math.sin(w * tt)))
        for tt in (0.0, 2.5, 5.0, 7.5)
    ] + [("off the path", (math.radians(60.0), math.radians(-20.0)))]
    lines.append("posture (deg)  gravity: estimate | OpenSim   stiffness+offsets: estimate | "
                 "OpenSim passive   total: estimate | OpenSim   (hip, knee; N.m)")
    worst_on_path = 0.0
    for label, q in postures:
        ge, pe = est_gravity(q), est_passive(q)
        gt, pt = lm.gravity_torque(q), lm.passive_torque(q)
        te = [ge[k] + pe[k] for k in range(2)]
        tt_ = [gt[k] + pt[k] for k in range(2)]
        if label != "off the path":
            worst_on_path = max(worst_on_path, *(abs(te[k] - tt_[k]) for k in range(2)))
        lines.append(
            f"{label:14s} ({math.degrees(q[0]):3.0f},{math.degrees(q[1]):4.0f})  "
            f"{ge[0]:6.2f} {ge[1]:6.2f} | {gt[0]:6.2f} {gt[1]:6.2f}   "
            f"{pe[0]:6.2f} {pe[1]:6.2f} | {pt[0]:6.2f} {pt[1]:6.2f}   "
            f"{te[0]:6.2f} {te[1]:6.2f} | {tt_[0]:6.2f} {tt_[1]:6.2f}")
    m_true = lm.mass_matrix(leg_model.Q0)
    c2 = math.cos(leg_model.Q0[1])
    m_est = [[th[0] + 2 * th[1] * c2, th[2] + th[1] * c2], [th[2] + th[1] * c2, th[2]]]
    lines.append(f"M(q0) estimate {np.round(m_est, 3).tolist()}  OpenSim {np.round(m_true, 3).tolist()}")
    last = r["time"] >= 110.0
    dist = [float(np.sqrt(np.mean(r[f"tau_dist{k}"][last] ** 2))) for k in (1, 2)]
    lines.append(f"unexplained torque (observer), RMS over the last cycle: {dist[0]:.2f} {dist[1]:.2f} N.m")
    out = oc.FMU_DIR / "examples" / "opensim_leg_estimate.txt"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    # The path is slow (|q_dd| <= 0.1 rad/s2): the inertial parameters are not excited and
    # stay the nominal robot's, which makes M(q0) 2.5 times this leg's.
    for i in range(3):
        assert abs(th[i] / nominal[i] - 1.0) < 0.03, (i + 1, th[i])
    assert all(m_est[i][j] > 2.0 * m_true[i][j] for i in range(2) for j in range(2))
    # theta4 would be 0.52 of the nominal: it stops on the 0.5 bound, within 5 % of the truth;
    # theta5 (0.37 of the nominal) cannot come near it: the offsets and the stiffness (and
    # theta5 itself, which rises) carry the difference over the path's narrow range
    assert th[3] == pytest.approx(0.5 * nominal[3], rel=1e-6)
    assert abs(th[3] / truth[3] - 1.0) < 0.05
    assert th[4] > 1.5 * truth[4]
    # what the robot needs to hold the leg on the path, it has: the estimate's static torque
    # there is within 9 N.m of OpenSim's gravity and passive torque (the rest is the weak
    # patient's effort and Eq 16's learned torques, which the estimate absorbs or leaves)
    assert worst_on_path < 9.0, worst_on_path


# --- the example's own script ------------------------------------------------------------------


def test_the_example_plots_a_run(runs, tmp_path):
    import simulate as example

    r = runs["shove"]
    png = tmp_path / "shove.png"
    example.plot(png, r, "shove")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
