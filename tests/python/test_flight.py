"""capsule.flight against the program (`capsule atmosphere|deorbit|coast|entry|pitch --json/--csv`,
the same library calls, so equal to the last printed digit) and against closed forms."""
import csv
import math
import subprocess
import warnings

import numpy as np
import pytest

import capsule
from capsule import flight
from conftest import capsule_exe, run_cli

ANALYSIS = ("history", "extrema", "envelope", "slowly_varying")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def run_text(*args):
    """The program without --json (it writes the tables asked for)."""
    p = subprocess.run([capsule_exe(), *map(str, args)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr


def pitch_cli(*args):
    """`capsule pitch --json` without "threads" (the program's thread count, not a result)."""
    j = run_cli("pitch", *args, "--json")
    j.pop("threads", None)
    return j


def summary(d):
    return {k: v for k, v in d.items() if k not in ANALYSIS}


# ---- atmosphere -------------------------------------------------------------------------------

ALTS_KM = [0, 11, 20, 32, 47, 51, 71, 86, 100, 120, 200, 500, 1000]


@pytest.mark.parametrize("model", ["us76", "exponential"])
def test_atmosphere_equals_program(model):
    j = run_cli("atmosphere", "--model", model, "--altitudes-km", ",".join(map(str, ALTS_KM)), "--json")
    r = flight.atmosphere(np.array(ALTS_KM, float) * 1e3, model=model)
    assert r.shape == (len(ALTS_KM),)
    for key in ("T_K", "p_Pa", "rho_kg_m3", "a_mps", "mu_Pa_s"):
        assert r[key].dtype == np.float64
        # Same library call on the same double altitude: bit-equal to the JSON's round-trip digits.
        assert r[key].tolist() == [row[key] for row in j["rows"]], key
    assert (r["altitude_m"] / 1e3).tolist() == [row["H_km"] for row in j["rows"]]


def test_us76_sea_level_and_shape():
    atm = flight.Atmosphere()
    s = atm.state(0.0)
    # The standard's defining sea-level values (NOAA-S/T 76-1562, Table 1), printed to 5 digits for rho.
    assert s["T_K"] == 288.15
    assert s["p_Pa"] == pytest.approx(101325.0, rel=1e-12)
    assert s["rho_kg_m3"] == pytest.approx(1.2250, abs=5e-5)
    assert s.shape == ()
    h = np.linspace(0, 80e3, 12).reshape(3, 4)
    rho = atm.density_kg_m3(h)
    assert rho.shape == (3, 4) and rho.dtype == np.float64
    assert isinstance(atm.density_kg_m3(1e3), float)
    assert atm.state(h)["T_K"].shape == (3, 4)
    assert atm.name == "us76" and atm.ceiling_m == 1.0e6
    assert atm.density_kg_m3(2e6) == 0.0  # above the ceiling: 0 (the Atmosphere contract)
    assert "us76" in repr(atm)


def test_exponential_closed_form():
    h = np.array([0.0, 20e3, 45e3, 90e3])
    # (5.6): rho0 exp(-h / 7163 m), rho0 = 1.3906 kg/m^3 (TR-651); 1e-14 allows the exp's rounding.
    np.testing.assert_allclose(flight.Atmosphere("exponential").density_kg_m3(h), 1.3906 * np.exp(-h / 7163.0),
                               rtol=1e-14)
    own = flight.Atmosphere("exponential", rho0_kg_m3=1.2, scale_height_m=8000.0)
    np.testing.assert_allclose(own.density_kg_m3(h), 1.2 * np.exp(-h / 8000.0), rtol=1e-14)
    # Isothermal: T = g / (beta R_air) with the report's g = 9.587 m/s^2; p = rho R T.
    s = flight.Atmosphere("exponential").state(h)
    np.testing.assert_allclose(s["p_Pa"], s["rho_kg_m3"] * 287.05287 * s["T_K"], rtol=1e-4)


def test_sutherland():
    # The standard's sea-level viscosity 1.7894e-5 Pa s (Table 1), as tests/dynamics/test_atmosphere.cpp.
    assert abs(flight.sutherland_viscosity_Pa_s(288.15) - 1.7894e-5) <= 0.5e-9


def test_atmosphere_errors():
    with pytest.raises(capsule.InputError, match="altitude_m: 2000 km is above the us76 model's ceiling"):
        flight.atmosphere(2e6)
    with pytest.raises(capsule.InputError, match="altitude_m: must be finite"):
        flight.Atmosphere().density_kg_m3([0.0, math.nan])
    with pytest.raises(capsule.InputError, match="model"):
        flight.Atmosphere("mars")
    with pytest.raises(capsule.InputError, match="rho0_kg_m3: .*exponential model only"):
        flight.Atmosphere("us76", rho0_kg_m3=1.0)
    with pytest.raises(capsule.InputError, match="scale_height_m: must be a positive length"):
        flight.Atmosphere("exponential", scale_height_m=-1.0)


# ---- deorbit and coast ------------------------------------------------------------------------

def test_deorbit_equals_program():
    assert flight.deorbit() == run_cli("deorbit", "--json")
    got = flight.deorbit(orbit_altitude_m=300e3, dv_m_s=120.0, phi_deg=10.0, altitudes_m=[100e3, 50e3])
    assert got == run_cli("deorbit", "--altitude-km", "300", "--dv-mps", "120", "--phi-deg", "10",
                          "--altitudes-km", "100,50", "--json")
    # A dV below n H / 4: no phi*, no burn (null, as the program's JSON).
    low = flight.deorbit(orbit_altitude_m=300e3, dv_m_s=10.0)
    assert low == run_cli("deorbit", "--altitude-km", "300", "--dv-mps", "10", "--json")
    assert low["phi_deg"] is None and low["kepler"] is None


def test_deorbit_closed_forms():
    d = flight.deorbit(orbit_altitude_m=300e3)
    mu, r_e = 398604.0e9, 6378.16e3  # the report's Earth (dynamics/constants.hpp)
    a = r_e + 300e3
    assert d["orbit"]["a_km"] * 1e3 == pytest.approx(a, rel=1e-15)
    # Kepler's mean motion and circular speed; (3.11): dV_min = n H / 4.
    assert d["orbit"]["n_rad_s"] == pytest.approx(math.sqrt(mu / a**3), rel=1e-14)
    assert d["orbit"]["Vc_kmps"] * 1e3 == pytest.approx(math.sqrt(mu / a), rel=1e-14)
    assert d["dv_min_mps"] == pytest.approx(math.sqrt(mu / a**3) * 300e3 / 4, rel=1e-14)
    # (3.10): cos phi* = [-2/k + 2 sqrt(1/k^2 + 3)] / 3 with k = n H / dV.
    k = d["k_nH_over_dV"]
    assert k == pytest.approx(math.sqrt(mu / a**3) * 300e3 / 97.6, rel=1e-14)
    assert math.cos(math.radians(d["phi_opt_deg"])) == pytest.approx((-2 / k + 2 * math.sqrt(1 / k**2 + 3)) / 3, rel=1e-12)


def test_coast_equals_program():
    j = run_cli("coast", "--json")
    c = flight.coast()
    assert c["phi_deg"] == j["phi_deg"] and c["e"] == j["e"] and c["j2_correction"] == j["j2_correction"]
    assert c["rows"].shape == (len(j["rows"]),)
    for key in j["rows"][0]:
        assert c["rows"][key].tolist() == [r[key] for r in j["rows"]], key
    c2 = flight.coast(apogee_altitude_m=300e3, perigee_altitude_m=250e3, inclination_deg=50, altitudes_m=[120e3, 0.0])
    j2 = run_cli("coast", "--apogee-km", "300", "--perigee-km", "250", "--inclination-deg", "50",
                 "--altitudes-km", "120,0", "--json")
    for key in j2["rows"][0]:
        assert c2["rows"][key].tolist() == [r[key] for r in j2["rows"]], key


def test_two_burn_equals_program():
    assert flight.two_burn() == run_cli("coast", "--two-burn", "--json")
    assert flight.two_burn(orbit_altitude_m=250e3, impulse_Ns=2.6e5, mass_kg=2000.0) == run_cli(
        "coast", "--two-burn", "--altitude-km", "250", "--impulse-Ns", "2.6e5", "--mass-kg", "2000", "--json")


def test_orbit_errors():
    with pytest.raises(capsule.InputError, match="orbit_altitude_m: give either"):
        flight.deorbit(orbit_altitude_m=300e3, apogee_altitude_m=300e3, perigee_altitude_m=290e3)
    with pytest.raises(capsule.InputError, match="apogee_altitude_m: apogee_altitude_m and perigee_altitude_m go together"):
        flight.coast(apogee_altitude_m=300e3)
    with pytest.raises(capsule.InputError, match="dv_m_s: the retro increment must be a positive speed"):
        flight.deorbit(dv_m_s=-1.0)
    with pytest.raises(capsule.InputError, match="dv_m_s: does not reach the ground"):
        flight.coast(orbit_altitude_m=300e3, dv_m_s=10.0)
    with pytest.raises(capsule.InputError, match="altitudes_m: the coast does not pass"):
        flight.coast(altitudes_m=[400e3])
    with pytest.raises(capsule.InputError, match="inclination_deg: must lie in"):
        flight.coast(inclination_deg=200)


# ---- entry --------------------------------------------------------------------------------------

ENTRY_CASES = [
    ({}, []),
    ({"model": "chapman-rotating"}, ["--model", "chapman-rotating"]),
    ({"model": "chapman", "junction": "r-tilde", "ld": 0.0, "entry_altitude_m": 120e3},
     ["--junction", "r-tilde", "--ld", "0", "--entry-altitude-km", "120"]),
    ({"model": "chapman", "u_bar": 1.0, "gamma_deg": -1.5}, ["--u-bar", "1", "--gamma-deg", "-1.5"]),
    ({"model": "point-mass"}, ["--model", "point-mass"]),
    ({"model": "point-mass", "atmosphere": "us76", "heating": "sutton-graves", "bank_deg": 60.0, "nose_radius_m": 2.0},
     ["--model", "point-mass", "--atmosphere", "us76", "--heating", "sutton-graves", "--bank-deg", "60",
      "--nose-radius-m", "2"]),
]


@pytest.mark.parametrize("kw,args", ENTRY_CASES)
def test_entry_equals_program(kw, args, tmp_path):
    csv_path = tmp_path / "h.csv"
    j = run_cli("entry", *args, "--csv", csv_path, "--json")
    kw = dict(kw)
    got = flight.entry(kw.pop("model", "chapman"), **kw)
    assert summary(got) == j
    h = got["history"]
    ref = read_csv(csv_path)
    assert list(h) == list(ref)
    for key, col in ref.items():
        assert h[key].dtype == np.float64 and h[key].shape == col.shape
        # The CSV prints 9 significant digits (studies::entry_history_csv): rounding <= 5e-9 relative.
        np.testing.assert_allclose(h[key], col, rtol=1e-8, atol=1e-12, err_msg=key)


def test_entry_chapman_report_numbers():
    # tests/dynamics/test_chapman.cpp: z_i = 1.528e-3 at the Gemini entry, Table 5.1's max q within 0.2 %.
    c = flight.entry()
    assert c["z_i"] == pytest.approx(1.528e-3, abs=5e-7)
    assert c["history"]["H_km"][-1] == pytest.approx(15.0, abs=1e-6)


@pytest.fixture(scope="module")
def tables_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    run_text("aero", "--shape", "gemini", "--case", "gemini", "--mach", "20", "--alpha-deg", "-10:40:2",
            "--table", d / "aero_table.csv", "--table-mach", "2,5,10,20,30")
    run_text("derivs", "--shape", "gemini", "--case", "gemini", "--mach", "20", "--at-trim", "--damping-table",
            d / "damping_table.csv", "--table-mach", "2,5,10,20,30")
    return d


def test_entry_with_aero_table(tables_dir):
    path = tables_dir / "aero_table.csv"
    j = run_cli("entry", "--model", "point-mass", "--aero-table", path, "--mass-kg", "2000", "--json")
    by_path = flight.entry("point-mass", aero_table=path, mass_kg=2000.0)
    assert summary(by_path) == j
    by_object = flight.entry("point-mass", aero_table=capsule.aero.AeroTable.read(str(path)), mass_kg=2000.0)
    assert by_object["aero_table"]["file"] is None
    j["aero_table"]["file"] = None
    assert summary(by_object) == j


def test_entry_errors():
    with pytest.raises(capsule.InputError, match="entry_altitude_m: must lie in"):
        flight.entry(entry_altitude_m=300e3)
    with pytest.raises(capsule.InputError, match="end_altitude_m: must lie in"):
        flight.entry(end_altitude_m=95e3)
    with pytest.raises(capsule.InputError, match="u_bar: u_bar and gamma_deg go together"):
        flight.entry(u_bar=1.0)
    with pytest.raises(capsule.InputError, match="ld: L/D must lie in"):
        flight.entry(ld=3.0)
    with pytest.raises(capsule.InputError, match="ballistic_coefficient_m2_kg"):
        flight.entry(ballistic_coefficient_m2_kg=math.nan)
    with pytest.raises(capsule.InputError, match="model: expected chapman"):
        flight.entry("euler")
    with pytest.raises(capsule.InputError, match="atmosphere: Chapman's equations assume the exponential"):
        flight.entry(atmosphere="us76")
    with pytest.raises(capsule.InputError, match="heating: expected"):
        flight.entry("point-mass", heating="fay-riddell")
    with pytest.raises(capsule.InputError, match="junction: expected"):
        flight.entry(junction="middle")
    with pytest.raises(capsule.InputError, match="gamma_deg: must lie in"):
        flight.entry(u_bar=1.0, gamma_deg=5.0)


# ---- pitch --------------------------------------------------------------------------------------

PITCH_CASES = [
    ({}, []),
    ({"control": "pd:2000:3000"}, ["--control", "pd:2000:3000"]),
    ({"control": "rate-deadband:1:200", "moment_arm_m": 1.0, "isp_s": 250.0, "atmosphere": "exponential"},
     ["--control", "rate-deadband:1:200", "--moment-arm-m", "1", "--isp-s", "250", "--atmosphere", "exponential"]),
    ({"cm_alpha": -0.25, "cl_alpha": -1.2, "alpha_trim_deg": 12.0, "roll_rate_deg_s": 0.0},
     ["--cm-alpha", "-0.25", "--cl-alpha", "-1.2", "--alpha-trim-deg", "12", "--roll-rate-deg-s", "0"]),
    ({"model": "nonlinear", "output_interval_s": 0.05}, ["--model", "nonlinear", "--output-interval-s", "0.05"]),
]


@pytest.mark.parametrize("kw,args", PITCH_CASES)
def test_pitch_equals_program(kw, args, tmp_path):
    csv_path = tmp_path / "p.csv"
    j = pitch_cli(*args, "--csv", csv_path)
    kw = dict(kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the nonlinear run clamps below the tables' Mach 1.5 (the program warns too)
        got = flight.pitch(kw.pop("model", "linear"), **kw)
    assert summary(got) == j
    ref = read_csv(csv_path)
    h = got["history"]
    assert list(h) == list(ref)
    for key, col in ref.items():
        assert h[key].dtype == np.float64 and h[key].shape == col.shape
        # dynamics::pitch_history_csv prints 10 significant digits; bank_deg near 0 gets an absolute bound.
        np.testing.assert_allclose(h[key], col, rtol=1e-9, atol=1e-12, err_msg=key)
    # The extrema after max q are the JSON's peaks_after_max_q.
    ex = got["extrema"]
    after = ex["t_s"] >= j["t_max_q_s"]
    assert ex["t_s"][after].tolist() == [p["t_s"] for p in j["peaks_after_max_q"]]
    assert ex["alpha_deg"][after].tolist() == [p["alpha_deg"] for p in j["peaks_after_max_q"]]
    assert got["envelope"]["amplitude_deg"].dtype == np.float64


def test_pitch_with_tables(tables_dir):
    j = pitch_cli("--model", "nonlinear", "--tables", tables_dir)
    with pytest.warns(UserWarning, match="clamped"):
        got = flight.pitch("nonlinear", tables=tables_dir)
    assert summary(got) == j
    j = pitch_cli("--derivatives", "computed", "--tables", tables_dir)
    got = flight.pitch(derivatives="computed", tables=str(tables_dir))  # linear: no table lookups are clamped
    assert summary(got) == j


def test_pitch_report_closed_forms():
    # (6.15)-(6.16) with the report's Gemini: S = 4.1043 m^2, c = 1.143 m, I_y = m c^2, C_m_alpha = -0.2.
    r = flight.pitch()
    S, c, m = 4.1043, 1.143, 2178.0
    Iy = m * c * c
    assert r["vehicle"]["Iy_kg_m2"] == pytest.approx(Iy, rel=1e-15)
    assert r["frequency_constant_rad_s_per_sqrtPa"] == pytest.approx(math.sqrt(0.2 * S * c / Iy), rel=1e-14)
    # omega_n at max q by (6.13): sqrt(-S q c C_m_alpha / I_y).
    assert r["omega_n_at_max_q_rad_s"] == pytest.approx(math.sqrt(0.2 * S * r["max_q_Pa"] * c / Iy), rel=1e-12)


def test_pitch_errors():
    with pytest.raises(capsule.InputError, match="amplitude0_deg: must lie in"):
        flight.pitch(amplitude0_deg=60.0)
    with pytest.raises(capsule.InputError, match="model: expected linear or nonlinear"):
        flight.pitch("quadratic")
    with pytest.raises(capsule.InputError, match="scenario: unknown scenario"):
        flight.pitch(scenario="apollo")
    with pytest.raises(capsule.InputError, match="derivatives: damping_bracket"):
        flight.pitch("nonlinear", cm_alpha=-0.1)
    with pytest.raises(capsule.InputError, match="damping_bracket: give one of"):
        flight.pitch(damping_bracket=-2.0, cmq_plus_cmalphadot=-3.0)
    with pytest.raises(capsule.InputError, match="entry_altitude_m: must lie in"):
        flight.pitch(entry_altitude_m=10e3)
    with pytest.raises(capsule.InputError, match="tables: '.*' is not a folder"):
        flight.pitch("nonlinear", tables="/nonexistent/folder")
    with pytest.raises(capsule.InputError, match="control"):
        flight.pitch(control="bang-bang")
