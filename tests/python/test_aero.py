"""capsule.aero against the program's JSON on the same cases and against closed forms."""
import math

import numpy as np
import pytest

import capsule
from conftest import run_cli

SEGMENTS = 48  # a coarse Gemini (3,072 triangles): the comparisons hold at any resolution
COEFFICIENT_KEYS = ["CA", "CY", "CN", "Cl", "Cm", "Cn", "CL", "CD", "CC", "L_over_D", "x_cp_m", "delta_cp_deg"]


@pytest.fixture(scope="module")
def gemini():
    return capsule.Solver(capsule.shape("gemini", segments=SEGMENTS))


def json_value(x):
    """The JSON's null (a non-finite value) as the module's NaN."""
    return math.nan if x is None else x


def assert_same(module_value, cli_value, what):
    # Both come from the same library functions on the same mesh, and the program prints
    # shortest round-trip decimals: equal to the last digit, NaN where the JSON says null.
    a, b = float(module_value), json_value(cli_value)
    assert (math.isnan(a) and math.isnan(b)) or a == b, f"{what}: module {a!r}, program {b!r}"


def test_coefficients_equal_the_programs_json_to_the_last_digit(gemini):
    alphas = list(range(0, 181, 15))
    j = run_cli("aero", "--shape", "gemini", "--segments", SEGMENTS, "--case", "gemini", "--alpha-deg", "0:180:15",
                "--json")
    r = gemini.coefficients(alphas, case="gemini")
    assert r["CA"].shape == (len(alphas),) and r["CA"].dtype == np.float64
    assert len(j["cases"]) == len(alphas)
    for i, case in enumerate(j["cases"]):
        for key in COEFFICIENT_KEYS + ["mach", "alpha_deg", "beta_deg", "cp_max", "wetted_fraction"]:
            assert_same(r[key][i], case[key], f"alpha {alphas[i]} {key}")
        assert set(r.parts) == set(case["parts"])
        for part, values in case["parts"].items():
            for key in COEFFICIENT_KEYS:
                assert_same(r.parts[part][key][i], values[key], f"alpha {alphas[i]} {part} {key}")


def test_several_cgs_and_machs_in_one_call_equal_separate_runs(gemini):
    cgs = np.array([[-1.145, 0.0, 0.038], [-1.0, 0.0, 0.0], [-1.3, 0.01, 0.05]])
    machs = np.array([6.0, 20.0])
    r = gemini.coefficients([0.0, 12.5, 40.0], mach=machs, cg_m=cgs, ref_area_m2=4.1043, ref_length_m=1.143)
    assert r["Cm"].shape == (3, 2, 3)  # attitudes x Mach numbers x CGs
    for k, cg in enumerate(cgs):
        for m, mach in enumerate(machs):
            j = run_cli("aero", "--shape", "gemini", "--segments", SEGMENTS, "--mach", mach, "--ref-area", 4.1043,
                        "--ref-length", 1.143, "--cg", ",".join(map(repr, cg)), "--alpha-deg", "0,12.5,40", "--json")
            for i, case in enumerate(j["cases"]):
                for key in ["Cm", "CN", "CA", "CL", "CD", "x_cp_m"]:
                    assert_same(r[key][i, m, k], case[key], f"cg {cg} mach {mach} case {i} {key}")


def test_alpha_and_beta_broadcast_to_a_grid(gemini):
    alpha = np.array([0.0, 10.0, 20.0])[:, None]
    beta = np.array([-5.0, 0.0, 5.0])[None, :]
    r = gemini.coefficients(alpha, beta, case="gemini")
    assert r["CY"].shape == (3, 3)
    j = run_cli("aero", "--shape", "gemini", "--segments", SEGMENTS, "--case", "gemini", "--alpha-deg", "0,10,20",
                "--beta-deg", "-5,0,5", "--json")
    # The program's cases run beta fastest within alpha: the grid's C order.
    for n, case in enumerate(j["cases"]):
        for key in ["CY", "Cn", "Cl", "Cm"]:
            assert_same(r[key].reshape(-1)[n], case[key], f"case {n} {key}")


def test_trim_equals_the_trim_commands_json(gemini):
    trims = gemini.trim(case="gemini")
    j = run_cli("trim", "--shape", "gemini", "--segments", SEGMENTS, "--case", "gemini", "--json")
    assert len(trims) == len(j["trims"]) >= 1
    for t, jt in zip(trims, j["trims"]):
        assert set(jt) <= set(t)
        for key, value in jt.items():
            if isinstance(value, (int, float)) or value is None:
                assert_same(t[key], value, f"trim {key}")
            elif isinstance(value, bool):
                assert t[key] == value
    primary = [t for t in trims if t["primary"]]
    # trim_alpha_deg is alpha_rad / deg; alpha_deg the same shown as given (degrees_as_given
    # rounds the conversion's last bits): one ulp-scale apart at most.
    assert len(primary) == 1 and primary[0]["alpha_deg"] == pytest.approx(j["trim_alpha_deg"], rel=1e-14)


def test_derivatives_equal_the_programs(gemini):
    d = gemini.derivatives([5.0, 15.0], case="gemini")
    j = run_cli("aero", "--shape", "gemini", "--segments", SEGMENTS, "--case", "gemini", "--alpha-deg", "5,15",
                "--derivatives", "--json")
    for i, case in enumerate(j["cases"]):
        for key in ["Cm_alpha_per_rad", "CL_alpha_per_rad", "CN_alpha_per_rad", "CA_alpha_per_rad"]:
            assert_same(d[key][i], case[key], f"case {i} {key}")


def test_sphere_drag_converges_to_newtons_closed_form():
    # Newtonian sphere: C_D = Cp_max / 2 on the projected area pi R^2 (Cp_max = 2: C_D = 1). The
    # faceted sphere's error falls as the square of the facet size: halving it divides the
    # error by ~4 (3..5 allows for the meridian's rounding to whole steps).
    errors = []
    for segments in (24, 48, 96):
        s = capsule.Solver(capsule.shape("sphere", radius=1.0, segments=segments))
        r = s.coefficients(0.0, mach=10.0, cp_max="newtonian", ref_area_m2=math.pi, ref_length_m=1.0)
        errors.append(abs(float(r["CD"]) - 1.0))
    assert 3.0 < errors[0] / errors[1] < 5.0 and 3.0 < errors[1] / errors[2] < 5.0
    assert errors[2] < 2e-3


def test_panel_cp_integrates_to_the_solvers_force(gemini):
    # Second path: F/q = -sum Cp A n over the per-triangle Cp (mesh order) equals the solver's
    # force, integrated on float panels: agreement to float rounding (1e-6 of the force).
    mesh = capsule.shape("gemini", segments=SEGMENTS)
    for alpha in (0.0, 20.0, 160.0):
        p = gemini.panel_cp(alpha, case="gemini")
        assert p["cp"].shape == (mesh.num_triangles,) and p["wetted_fraction"].dtype == np.float64
        F = -(p["cp"][:, None] * mesh.areas[:, None] * mesh.normals).sum(axis=0)
        r = gemini.coefficients(alpha, case="gemini")
        np.testing.assert_allclose(F, r["F_over_q_B"], rtol=0, atol=1e-6 * np.abs(r["F_over_q_B"]).max())
        assert p["cp"].max() <= p["cp_max"] * (1 + 1e-12)


def test_table_lookup_at_grid_points_equals_the_solver(gemini):
    t = gemini.table([6.0, 20.0], [0.0, 10.0, 20.0], [0.0], case="gemini")
    assert t.values("Cm").shape == (2, 3, 1)
    r = gemini.coefficients([0.0, 10.0, 20.0], mach=[6.0, 20.0], case="gemini")
    # At a grid point the multilinear table returns the tabulated value: the solver's own.
    np.testing.assert_array_equal(t.values("Cm")[:, :, 0], r["Cm"].T)
    assert t.lookup(20.0, 10.0)["Cm"] == pytest.approx(float(r["Cm"][1, 1]), rel=1e-14)


def test_invalid_input_raises_input_error_with_the_librarys_message(gemini):
    with pytest.raises(capsule.InputError, match="ref_area_m2 and ref_length_m are required"):
        gemini.coefficients(0.0, mach=20.0)
    with pytest.raises(ValueError, match="alpha_deg: 200 deg is outside -180..180"):
        gemini.coefficients(200.0, case="gemini")
    with pytest.raises(capsule.InputError, match=r"cg_m: a point \(x, y, z\) or an \(n, 3\) array"):
        gemini.coefficients(0.0, case="gemini", cg_m=[1.0, 2.0])
    with pytest.raises(capsule.InputError, match="mach"):
        gemini.coefficients(0.0, case="gemini", mach=0.5)
    with pytest.raises(capsule.InputError, match="case"):
        gemini.coefficients(0.0, case="no-such-case")
    with pytest.raises(capsule.InputError, match="--leeward|leeward"):
        gemini.coefficients(0.0, case="gemini", leeward="sideways")


def test_panel_arrays_are_read_only_views_of_the_solvers_memory(gemini):
    p1, p2 = gemini.panels, gemini.panels
    assert p1["centroid_B"].shape == (gemini.num_panels, 3) and p1["area_m2"].dtype == np.float64
    # No copy on the way out: two accesses see the same memory, which Python may not write.
    assert p1["normal_B"].__array_interface__["data"][0] == p2["normal_B"].__array_interface__["data"][0]
    assert not p1["area_m2"].flags.writeable
    with pytest.raises(ValueError):
        p1["area_m2"][0] = 1.0
    np.testing.assert_allclose(np.linalg.norm(p1["normal_B"], axis=1), 1.0, atol=1e-12)


def test_results_print_readably(gemini):
    text = repr(gemini.coefficients([0.0, 10.0], case="gemini"))
    assert text.startswith("<capsule coefficients:") and "Cm (2,)" in text and "parts:" in text
    assert "panels" in repr(gemini)
