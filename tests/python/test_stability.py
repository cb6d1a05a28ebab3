"""capsule.stability against the program's --json on the same cases (the same library calls, so
equal to the last digit: exact equality unless said otherwise) and against closed forms."""
import csv
import math

import numpy as np
import pytest

import capsule
import capsule.stability as st
from conftest import run_cli

SHAPE = ("--shape", "gemini", "--segments", "48", "--case", "gemini")
MODEL = "reattachment:turn_deg=25,q_ratio=0.156297"  # the calibrated Gemini of `capsule calibrate`


@pytest.fixture(scope="module")
def body():
    return st.SplitBody(capsule.shape("gemini", segments=48), name="gemini")


def program(*args):
    """The program's JSON without the keys that describe the run rather than the result."""
    j = run_cli(*args)
    j.pop("threads", None)
    j.pop("warnings", None)
    return j


def test_afterbody_model_round_trip():
    m = st.AfterbodyModel(MODEL)
    assert (m.kind, m.turn_deg, m.q_ratio) == ("reattachment", 25.0, 0.156297)
    assert str(m) == MODEL and str(st.parse_afterbody_model("newtonian")) == "newtonian"
    assert st.AfterbodyModel().kind == "newtonian" and st.AfterbodyModel().q_ratio is None
    with pytest.raises(capsule.InputError, match="afterbody"):
        st.AfterbodyModel("sideways")


def test_derivatives_equal_the_program(body):
    cli = program("derivs", *SHAPE, "--alpha0-deg", "10", "--afterbody", MODEL, "--q-Pa", "20000", "--rho", "0.01",
                  "--mass", "3000", "--Iy", "2845", "--json")
    py = body.derivatives(10, afterbody=MODEL, case="gemini", q_Pa=20000, rho_kg_m3=0.01, mass_kg=3000, Iy_kg_m2=2845)
    assert py == cli  # every key, nested dicts included, to the last digit
    assert py["Cmq_plus_Cmalphadot_cV"] != 0  # the reattaching afterbody does contribute


def test_derivatives_at_trim_equal_the_program(body):
    cli = program("derivs", *SHAPE, "--at-trim", "--afterbody", MODEL, "--step-deg", "1", "--vbar-ratio", "0.8",
                  "--diameter", "2.5", "--json")
    py = body.derivatives(at_trim=True, afterbody=st.AfterbodyModel(MODEL), step_deg=1, vbar_ratio=0.8,
                          diameter_m=2.5, case="gemini")
    assert py.pop("D_source") == "diameter_m" and cli.pop("D_source") == "--diameter"  # the flag's own name
    assert py == cli


def test_rate_conventions_closed_form():
    # docs/dynamic_stability.md: C_mq[2V/D] = C_mq[c/V] 2 c^2 / D^2 (= 1/2 for D = 2c); forces 2 c / D.
    assert st.cmq_2VD_from_cV(-0.4, 1.0, 2.0) == -0.2
    assert st.cmq_2VD_from_cV(-0.4, 0.9, 2.286) == pytest.approx(-0.4 * 2 * 0.81 / 2.286**2, rel=1e-15)
    assert st.force_rate_2VD_from_cV(1.5, 0.9, 2.286) == pytest.approx(1.5 * 1.8 / 2.286, rel=1e-15)
    with pytest.raises(capsule.InputError):
        st.cmq_2VD_from_cV(-0.4, 1.0, 0.0)


def test_rate_derivatives_convert_to_2VD(body):
    r = body.rate_derivatives(10, case="gemini")
    c = capsule.aero.case("gemini")["ref_length_m"]
    D = body.diameter_m
    # The same body's forebody term as `capsule derivs` reports it at beta 0 (heat shield + shoulder).
    cli = program("derivs", *SHAPE, "--alpha0-deg", "10", "--json")
    fore = sum(p["Cm_q_cV"] for name, p in r["parts"].items() if name in ("heat_shield", "shoulder"))
    assert fore == pytest.approx(cli["forebody_Cmq_cV"], rel=1e-12, abs=1e-15)  # a sum of the same parts, reordered
    assert r["Cm_q_2VD"] == pytest.approx(r["Cm_q_cV"] * 2 * c * c / D**2, rel=1e-15)
    assert r["D_m"] == cli["D_m"] and r["CF_B_q_cV"].shape == (3,)


def test_ericsson_closed_form():
    a, b, xs, xn, vb = 0.3, -0.1, -0.6, 0.2, 0.8
    e = st.ericsson(a, b, xs, xn, alpha0_deg=14, CLbar_alpha=1.2, Cmbar_alpha=-0.1, vbar_ratio=vb)
    lag = (xn - xs) / vb
    assert e["CS_alpha"] == pytest.approx(a + b, rel=1e-15)
    assert e["CS_q_cV"] == pytest.approx(-(xs * a + xn * b), rel=1e-15)
    assert e["lag_V_dt_over_c"] == pytest.approx(lag, rel=1e-15)
    assert e["CS_alphadot_cV"] == pytest.approx(-lag * b, rel=1e-15)
    assert e["CL_alpha_per_rad"] == pytest.approx(1.2 + (a + b) * math.cos(math.radians(14)), rel=1e-15)
    assert e["Cm_alpha_per_rad"] == pytest.approx(-0.1 + (a + b) * xs, rel=1e-15)
    l = st.lagged(a, b, xs, xn, vb)
    assert (l["alpha"], l["q_cV"]) == pytest.approx((a + b, -(xs * a + xn * b)), rel=1e-15)
    assert l["alphadot_cV"] == pytest.approx(-lag * b, rel=1e-15)
    with pytest.raises(capsule.InputError, match="vbar_ratio"):
        st.lagged(a, b, xs, xn, 0.0)


def test_flight_stability_closed_form():
    S, c, q, rho, m, I = 3.0, 2.0, 20000.0, 0.01, 3000.0, 2845.0
    CLa, Cma, Cmq, Cmad = -1.4, -0.2, -0.4, -0.05
    p = st.flight_stability(q_Pa=q, rho_kg_m3=rho, mass_kg=m, Iy_kg_m2=I, ref_area_m2=S, ref_length_m=c, CL_alpha=CLa, Cm_alpha=Cma,
                            Cmq_cV=Cmq, Cmalphadot_cV=Cmad)
    V = math.sqrt(2 * q / rho)
    a = S * q / (m * V) * CLa
    k1 = S * q * c / I * Cma
    k3 = c / V * S * q * c / I * Cmq
    # (6.13) and the corrected (6.14) of rate derivatives' header
    assert p["V_mps"] == pytest.approx(V, rel=1e-15)
    assert p["omega_n_rad_s"] == pytest.approx(math.sqrt(-(k1 + a * k3)), rel=1e-12)
    assert p["two_zeta_omega_n_per_s"] == pytest.approx(S * q / (m * V) * (CLa - m * c * c / I * (Cmq + Cmad)), rel=1e-12)
    assert p["static_stable"] is True


def test_prandtl_meyer_closed_form():
    g, M = 1.4, 2.0
    r = math.sqrt((g + 1) / (g - 1))
    nu = r * math.atan(math.sqrt((M * M - 1) / r / r)) - math.atan(math.sqrt(M * M - 1))
    assert st.prandtl_meyer_deg(M) == pytest.approx(math.degrees(nu), rel=1e-13)
    assert st.prandtl_meyer_mach(math.degrees(nu)) == pytest.approx(M, rel=1e-10)  # root-finding tolerance
    with pytest.raises(capsule.InputError, match="mach"):
        st.prandtl_meyer_deg(0.5)


def test_coefficients_equal_aero_afterbody(body):
    cli = program("aero", *SHAPE, "--alpha-deg", "0,10,20", "--afterbody", MODEL, "--json")
    r = body.coefficients([0, 10, 20], afterbody=MODEL, case="gemini")
    assert r["Cm"].shape == (3,) and r["Cm"].dtype == np.float64 and r["CF_B"].shape == (3, 3)
    for i, case in enumerate(cli["cases"]):
        for k in ("CA", "CN", "Cm", "CL", "CD", "L_over_D", "wetted_fraction", "cp_max", "alpha_deg"):
            assert r[k][i] == case[k], k
        assert set(r.parts) == set(case["parts"])
        for part, values in case["parts"].items():
            for k in ("CA", "CN", "Cm"):
                assert r.parts[part][k][i] == values[k], (part, k)


def test_trim_and_calibrate_equal_the_program(body):
    cli = program("calibrate", *SHAPE, "--json")
    assert body.calibrate(case="gemini") == cli
    assert body.trim(case="gemini") == cli["newtonian"]
    # the trim under a model is the one `capsule derivs --at-trim` expands about
    trim = program("derivs", *SHAPE, "--at-trim", "--afterbody", MODEL, "--json")["trim"]
    mine = body.trim(afterbody=MODEL, case="gemini")
    assert {k: mine[k] for k in trim} == trim
    with pytest.raises(capsule.InputError, match="turn_deg"):
        body.calibrate(case="gemini", turn_deg=95)


def test_split_table_equals_the_program_csv(body, tmp_path):
    out = tmp_path / "split.csv"
    run_cli("derivs", *SHAPE, "--alpha0-deg", "10", "--afterbody", MODEL, "--split-table", out,
            "--split-range-deg", "-2:2:1", "--json")
    rows = [r for r in csv.reader(l for l in out.read_text().splitlines() if not l.startswith("#"))][1:]
    t = body.split_table(np.arange(8, 13), afterbody=MODEL, case="gemini")
    assert t.CS.shape == (5, 5) and t.xS_m.shape == (5, 5)
    mine = tmp_path / "mine.csv"
    t.write(str(mine))
    assert mine.read_text() == out.read_text()  # the same writer on the same numbers
    for row in rows:
        i, j = int(float(row[0])) - 8, int(float(row[1])) - 8
        assert t.CS[i, j] == pytest.approx(float(row[2]), rel=1e-11, abs=0)  # the CSV has 12 significant digits


def test_damping_table_equals_the_program(body, tmp_path):
    out = tmp_path / "damping.csv"
    run_cli("derivs", *SHAPE, "--alpha0-deg", "10", "--afterbody", MODEL, "--damping-table", out,
            "--table-mach", "6,10", "--json")
    t = body.damping_table([10, 6], afterbody=MODEL, case="gemini")
    mine = tmp_path / "mine.csv"
    t.write(str(mine))
    assert mine.read_text() == out.read_text()
    back = st.DampingTable.read(str(out))
    assert np.array_equal(back.rows["Cmq_cV"], t.rows["Cmq_cV"]) and t.rows["mach"].tolist() == [6.0, 10.0]
    mid = t.at(8)
    assert mid["Cmq_cV"] == pytest.approx(0.5 * (t.rows["Cmq_cV"][0] + t.rows["Cmq_cV"][1]), rel=1e-14)
    assert mid["clamped"] is False and t.at(20)["clamped"] is True
    with pytest.raises(capsule.InputError, match="mach"):
        body.damping_table([0.5], case="gemini")


TUNNEL = ("--q-Pa", "50000", "--spring", "50")


def read_csv(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def test_tunnel_free_equals_the_program(body, tmp_path):
    out = tmp_path / "free.csv"
    cli = program("tunnel", "free", *SHAPE, *TUNNEL, "--damping", "0", "--amplitude-deg", "2,3", "--csv", out, "--json")
    run = body.tunnel("free", q_Pa=50000, spring_Nm_per_rad=50, damping_Nms_per_rad=0, amplitude_deg=[2, 3], case="gemini")
    assert run.summary == cli and run["k"] == cli["k"] and len(run["sweep"]) == 2
    rec = read_csv(out)
    assert run.t_s.shape == run.theta_deg.shape == (rec.shape[0],) and run.torque_Nm is None
    # the CSV holds 10 significant digits
    assert np.allclose(run.t_s, rec[:, 0], rtol=1e-9, atol=1e-12)
    assert np.allclose(run.theta_deg, rec[:, 1], rtol=1e-9, atol=1e-12)
    assert run.fit["omega_rad_s"] == cli["omega_on_rad_s"] and run.fit["mu_1_s"] == cli["mu_on_1_s"]


def test_tunnel_forced_equals_the_program(body, tmp_path):
    out = tmp_path / "forced.csv"
    cli = program("tunnel", "forced", *SHAPE, *TUNNEL, "--damping", "0.05", "--alpha-deg", "10", "--afterbody", MODEL,
                  "--noise-deg", "0.01", "--runs", "2", "--csv", out, "--json")
    run = body.tunnel("forced", q_Pa=50000, spring_Nm_per_rad=50, damping_Nms_per_rad=0.05, alpha_deg=10, afterbody=MODEL, noise_deg=0.01,
                      runs=2, case="gemini")
    assert run.summary == cli
    rec = read_csv(out)
    assert run.torque_Nm.dtype == np.float64 and run.torque_Nm.shape == (rec.shape[0],)
    assert np.allclose(run.theta_deg, rec[:, 1], rtol=1e-9, atol=1e-12)
    assert np.allclose(run.torque_Nm, rec[:, 2], rtol=1e-9, atol=1e-12)
    assert run.fit is None and "forced" in repr(run)


def test_tunnel_errors(body):
    with pytest.raises(capsule.InputError, match="method"):
        body.tunnel("sideways", q_Pa=5e4, spring_Nm_per_rad=50, damping_Nms_per_rad=0, case="gemini")
    with pytest.raises(capsule.InputError, match="scale"):
        body.tunnel("free", q_Pa=5e4, spring_Nm_per_rad=50, damping_Nms_per_rad=0, scale=2, case="gemini")
    with pytest.raises(capsule.InputError, match="amplitude_deg"):
        body.tunnel("free", q_Pa=5e4, spring_Nm_per_rad=50, damping_Nms_per_rad=0, amplitude_deg=45, case="gemini")
    with pytest.raises(capsule.InputError, match="check_tables"):
        body.tunnel("free", q_Pa=5e4, spring_Nm_per_rad=50, damping_Nms_per_rad=0, check_tables=0, case="gemini")


def test_derivative_errors(body):
    with pytest.raises(capsule.InputError, match="alpha0_deg"):
        body.derivatives(case="gemini")
    with pytest.raises(capsule.InputError, match="alpha0_deg"):
        body.derivatives(10, at_trim=True, case="gemini")
    with pytest.raises(capsule.InputError, match="alpha0_deg"):
        body.derivatives(75, case="gemini")
    with pytest.raises(capsule.InputError, match="vbar_ratio"):
        body.derivatives(10, vbar_ratio=-1, case="gemini")
    with pytest.raises(capsule.InputError, match="step_deg"):
        body.derivatives(10, step_deg=9, case="gemini")
    with pytest.raises(capsule.InputError, match="rho"):
        body.derivatives(10, q_Pa=2e4, case="gemini")
    with pytest.raises(capsule.InputError, match="ref_area_m2"):
        body.derivatives(10, mach=10)
    with pytest.raises(capsule.InputError, match="afterbody"):
        body.derivatives(10, afterbody="sideways", case="gemini")


def test_test_section_closed_form():
    s = st.test_section(10, 5e4, T0_K=1000)
    T = 1000 / (1 + 0.2 * 100)
    assert s["T_K"] == pytest.approx(T, rel=1e-15)
    assert s["V_mps"] == pytest.approx(10 * math.sqrt(1.4 * 287.05 * T), rel=1e-15)
    assert s["p_Pa"] == pytest.approx(5e4 / (0.7 * 100), rel=1e-15)
    assert s["rho_kg_m3"] == pytest.approx(s["p_Pa"] / (287.05 * T), rel=1e-15)
    with pytest.raises(capsule.InputError, match="q_Pa"):
        st.test_section(10, -1)


def test_signal_analysis_closed_form():
    dt, mu, w = 1e-3, -0.3, 2 * math.pi * 5
    t = np.arange(4000) * dt
    theta = 0.01 + 0.02 * np.exp(mu * t) * np.cos(w * t + 0.4)
    f = st.fit_free_oscillation(theta, dt)
    # a noise-free record of the model itself: the fit converges to rounding (1e-9 leaves room for LM's stop)
    assert f["mu_1_s"] == pytest.approx(mu, rel=1e-9) and f["omega_rad_s"] == pytest.approx(w, rel=1e-9)
    assert f["offset"] == pytest.approx(0.01, rel=1e-9) and f["phase_rad"] == pytest.approx(0.4, rel=1e-9)
    # 100 samples per period and whole cycles: the trapezoid rule is exact (signal_fit.hpp) to rounding
    x = 0.5 + 2.0 * np.sin(w * t + 0.3)
    d = st.demodulate(x, dt, w)
    assert d["amplitude"] == pytest.approx(2.0, rel=1e-12) and d["phase_rad"] == pytest.approx(0.3, abs=1e-12)
    r = st.forced_response(3.0 * np.sin(w * t), 1.5 * np.sin(w * t - 0.25), dt, w)
    assert r["T_over_Theta"] == pytest.approx(2.0, rel=1e-12) and r["eta_deg"] == pytest.approx(math.degrees(0.25), rel=1e-10)
    with pytest.raises(capsule.InputError):
        st.fit_free_oscillation(np.zeros(100), dt)


def test_flight_reduced_frequency_closed_form():
    k = st.flight_reduced_frequency(-0.2, q_Pa=2e4, V_mps=3300, Iy_kg_m2=2845, ref_area_m2=3.0, ref_length_m=2.0)
    assert k == pytest.approx(2.0 * math.sqrt(3.0 * 2e4 * 2.0 * 0.2 / 2845) / 3300, rel=1e-14)
    assert st.flight_reduced_frequency(0.2, q_Pa=2e4, V_mps=3300, Iy_kg_m2=2845, ref_area_m2=3.0, ref_length_m=2.0) == 0


def test_split_body_repr_and_rim(body):
    assert "SplitBody gemini" in repr(body) and body.x_N_m < 0
    rim = body.rim
    assert rim["point_B"].shape == (rim["azimuth_deg"].shape[0], 3) and rim["point_B"].dtype == np.float64
    assert body.diameter_m == run_cli("derivs", *SHAPE, "--alpha0-deg", "0", "--json")["D_m"]
