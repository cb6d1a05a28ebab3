"""capsule.studies against the program: the same case through `capsule whatif` / `capsule database`
(the same library functions, so equal to the last printed digit: the JSON and the 17-digit or
shortest-form CSVs are compared exactly), the reader's messages, and to_toml against Python's own
TOML parser (tomllib)."""
import csv
import math
import os
import tomllib

import numpy as np
import pytest

import capsule
import capsule.studies as studies

from conftest import run_cli

WHATIF_TOML = """\
title = "small CG what-if"
case = "gemini"

[body]
shape = "gemini"
segments = 24

[damping]
enabled = false

[curves]
alpha_deg = { start = 0, stop = 30, step = 10 }

[entry]
enabled = true
mach = [2, 10, 30]

[sweep]
cg_x_m = [-1.195, -1.145]
cg_z_m = { start = 0.028, stop = 0.048, count = 3 }

[deorbit]
dv_mps = [97.6, 195.2]
phi_deg = ["optimal", 0, 20]
"""

WHATIF_DICT = {
    "title": "small CG what-if",
    "case": "gemini",
    "body": {"shape": "gemini", "segments": 24},
    "damping": {"enabled": False},
    "curves": {"alpha_deg": {"start": 0, "stop": 30, "step": 10}},
    "entry": {"enabled": True, "mach": [2, 10, 30]},
    "sweep": {"cg_x_m": [-1.195, -1.145], "cg_z_m": {"start": 0.028, "stop": 0.048, "count": 3}},
    "deorbit": {"dv_mps": [97.6, 195.2], "phi_deg": ["optimal", 0, 20]},
}

DATABASE_TOML = """\
name = "small database"

[body]
shape = "gemini"
segments = 24

[reference]
case = "gemini"
cg_m = [[-1.145, 0.0, 0.038], [-2.5, 0.0, 0.1]]  # the second trims nowhere in 0-40 deg: no damping table

[flow]
mach = [5, 10]
alpha_deg = "0:30:5"
beta_deg = [-5, 0, 5]

[laws]
damping = true

[outputs]
daveml = false
jsbsim = false
chunk_attitudes = 4
"""


def nan_or(x):
    return math.nan if x is None else x


def same(a, b):
    """Equal to the last bit, NaN equal to NaN (None in the JSON)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray([nan_or(x) for x in np.ravel(b)], dtype=float).reshape(np.shape(b))
    return np.array_equal(a, b, equal_nan=True)


@pytest.fixture(scope="module")
def whatif_cli(tmp_path_factory):
    d = tmp_path_factory.mktemp("whatif")
    (d / "case.toml").write_text(WHATIF_TOML)
    j = run_cli("whatif", d / "case.toml", "-o", d / "out", "--json", "--no-plots")
    return d, j


@pytest.fixture(scope="module")
def database_cli(tmp_path_factory):
    d = tmp_path_factory.mktemp("database")
    (d / "case.toml").write_text(DATABASE_TOML)
    j = run_cli("database", d / "case.toml", "-o", d / "db", "--json")
    return d, j


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# ---- the what-if ----------------------------------------------------------------------------------

def test_whatif_points_equal_the_program(whatif_cli):
    d, j = whatif_cli
    w = studies.run_whatif(d / "case.toml")
    assert w.shape == (2, 3) and w.points.shape == (6,)
    assert w.output_dir is None and w.json is None and w.outputs == []
    pts = j["points"]
    for key in ["alpha_trim_deg", "CL", "CD", "L_over_D", "Cm_alpha_per_rad", "CL_alpha_per_rad", "x_cp_minus_cg_m",
                "Cmq_cV"]:
        assert same(w.points[key], [p[key] for p in pts]), key
    assert np.array_equal(w.points["cg_x_m"], [p["cg_m"][0] for p in pts])
    assert np.array_equal(w.points["cg_z_m"], [p["cg_m"][2] for p in pts])
    assert w.points["trimmed"].dtype == np.bool_ and w.points["trims_found"].dtype == np.int64
    assert list(w.points["stable"]) == [p["stable"] for p in pts]
    for key, jkey in [("max_q_Pa", "max_q_Pa"), ("heat_load_J_m2", "heat_load_J_m2"), ("altitude_max_q_km", "altitude_max_q_km"),
                      ("entry_duration_s", "duration_s"), ("range_earth_km", "range_earth_km")]:
        assert same(w.points[key], [p["entry"][jkey] if p["entry"] else None for p in pts]), key
    # C_m(alpha) of every point; the slopes pooled over the grid.
    assert w.curves["Cm"].shape == (6, 4)
    assert np.array_equal(w.curves["alpha_deg"][0], j["curve_alpha_deg"])
    assert same(w.curves["Cm"], [p["Cm_curve"] for p in pts])
    for k, ax in enumerate(j["axes"]):
        assert w.axes[k]["key"] == ax["key"]
        assert np.array_equal(w.axes[k]["values"], ax["values"])
        assert same(w.trim_slope(k), ax["trim_slope_deg_per_unit"])
        assert w.trim_slope(ax["key"]) == w.trim_slope(k)
    assert w.attitudes_evaluated == j["summary"]["attitudes_evaluated"]
    assert w.triangles == j["summary"]["triangles_per_mesh"]


def test_whatif_deorbit_equals_the_program(whatif_cli):
    d, j = whatif_cli
    w = studies.run_whatif(d / "case.toml")
    rows = j["deorbit"]
    assert w.deorbit.shape == (6,)
    assert np.array_equal(w.deorbit["dv_mps"], [r["dv_mps"] for r in rows])
    assert same(w.deorbit["phi_deg"], [r["phi_deg"] for r in rows])
    assert list(w.deorbit["phi_is_optimal"]) == [r["phi_is_optimal"] for r in rows]
    assert same(w.deorbit["eh_T_min"], [r["euler_hill"]["T_min"] for r in rows])
    assert same(w.deorbit["kepler_range_km"], [r["kepler"]["range_km"] for r in rows])
    assert same(w.deorbit["gamma_90km_deg"], [r["kepler"]["gamma_interface_deg"] for r in rows])
    # TR-651 sec. 3a (docs/whatif.md): phi* = 14.4256 deg at dV 97.6 m/s, Euler-Hill T* 31.384 min.
    assert w.deorbit["phi_deg"][0] == pytest.approx(14.4256, abs=5e-5)
    assert w.deorbit["eh_T_min"][0] == pytest.approx(31.384, abs=5e-4)


def test_whatif_dict_and_text_equal_the_file(whatif_cli):
    d, _ = whatif_cli
    ref = studies.run_whatif(d / "case.toml")
    for case in (WHATIF_DICT, WHATIF_TOML, studies.read_case(WHATIF_DICT)):
        w = studies.run_whatif(case)
        for key in ref.points:
            assert np.array_equal(w.points[key], ref.points[key], equal_nan=True), key
        assert np.array_equal(w.curves["Cm"], ref.curves["Cm"])
        for key in ref.deorbit:
            assert np.array_equal(w.deorbit[key], ref.deorbit[key], equal_nan=True), key


def test_whatif_writes_only_when_asked(whatif_cli, tmp_path, monkeypatch):
    d, j = whatif_cli
    monkeypatch.chdir(tmp_path)
    studies.run_whatif(WHATIF_DICT)
    with pytest.warns(UserWarning, match="no damping table for CG 1"):
        studies.run_database(studies.read_case(DATABASE_TOML, "database"))
    assert os.listdir(tmp_path) == []
    w = studies.run_whatif(WHATIF_DICT, output="out", plots=False)
    # The outputs, and the job's state (docs/whatif.md, "Long runs": its lock, chunks and manifest).
    assert sorted(os.listdir(tmp_path / "out")) == [".lock", "case.toml", "chunks", "manifest.json", "whatif.csv",
                                                    "whatif.json", "whatif_cm_alpha.csv", "whatif_deorbit.csv"]
    assert w.outputs == ["whatif.csv", "whatif_cm_alpha.csv", "whatif_deorbit.csv", "whatif.json"]
    assert w.json["points"] == j["points"]  # the program's JSON of the same case, from the dict
    rows = read_csv(tmp_path / "out" / "whatif.csv")
    # whatif.csv prints 10 significant digits: 1e-9 relative.
    assert np.allclose(w.points["CD"], [float(r["CD"]) for r in rows], rtol=1e-9, atol=0)
    df = w.points.to_dataframe()
    assert list(df["point"]) == [int(r["point"]) for r in rows]


def test_whatif_mesh_relative_to_folder(tmp_path):
    mesh = capsule.shape("gemini", segments=24)
    mesh.write(str(tmp_path / "g.stl"))
    text = 'case = "gemini"\n[body]\nmesh = "g.stl"\n[damping]\nenabled = false\n[curves]\nenabled = false\n'
    with pytest.raises(capsule.InputError, match="g.stl"):
        studies.read_case(text, folder=str(tmp_path / "nowhere"))
    w = studies.run_whatif(text, folder=str(tmp_path), output=str(tmp_path / "out"), plots=False)
    assert w.points.shape == (1,) and w.curves is None
    written = tomllib.loads((tmp_path / "out" / "case.toml").read_text())
    assert written["body"]["mesh"] == str(tmp_path / "g.stl")


# ---- the database ---------------------------------------------------------------------------------

def test_database_rows_equal_the_program(database_cli):
    d, j = database_cli
    with pytest.warns(UserWarning, match=r"no damping table for CG 1"):
        db = studies.run_database(d / "case.toml")
    r = db.rows
    assert r.shape == (7, 3, 2, 2) and r["CA"].dtype == np.float64 and r["cg_index"].dtype == np.int64
    rows = read_csv(d / "db" / "database.csv")
    assert len(rows) == j["rows"] == r["CA"].size
    df = r.to_dataframe()
    for col in rows[0]:
        if "_" in col and col.split("_")[0] in ("heat", "afterbody", "base"):
            part = col[: col.rindex("_")]
            got = r.parts[part][col[len(part) + 1:]].reshape(-1)
        else:
            got = df[col].to_numpy()
        # database.csv prints each number in the shortest form that reads back as the same double.
        assert np.array_equal(got, [float(x[col]) for x in rows], equal_nan=True), col
    # alpha outermost, then beta, Mach, CG (the file's nesting).
    assert np.array_equal(r["alpha_deg"][:, 0, 0, 0], np.arange(0, 31, 5))
    assert np.array_equal(r["mach"][0, 0, :, 0], [5, 10])


def test_database_per_mach_and_tables_equal_the_program(database_cli):
    d, _ = database_cli
    with pytest.warns(UserWarning):
        db = studies.run_database(d / "case.toml")
    rows = read_csv(d / "db" / "per_mach.csv")
    assert db.per_mach.shape == (2, 2)
    df = db.per_mach.to_dataframe()
    for col in rows[0]:
        # per_mach.csv prints 17 significant digits: exact.
        assert np.array_equal(df[col].to_numpy(dtype=float), [float(x[col]) for x in rows], equal_nan=True), col
    assert np.isnan(db.per_mach["Cmq_cV"][1]).all() and np.isfinite(db.per_mach["Cmq_cV"][0]).all()
    assert [m["cg_index"] for m in db.damping_missing] == [1]
    side = __import__("json").loads((d / "db" / "database.json").read_text())
    assert [m["cg_index"] for m in side["damping_missing"]] == [1]
    ref = capsule.AeroTable.read(str(d / "db" / "aero_table_cg0.csv"))  # the table the program wrote
    assert len(db.tables) == 2
    for t, ref_t in ((db.tables[0], ref),):
        assert np.array_equal(t.values("Cm"), ref_t.values("Cm")) and np.array_equal(t.alpha_deg, ref_t.alpha_deg)
        assert t.lookup(7.5, 12.5, 2.5)["Cm"] == ref_t.lookup(7.5, 12.5, 2.5)["Cm"]


def test_database_output_from_a_dict(database_cli, tmp_path):
    d, _ = database_cli
    case = tomllib.loads(DATABASE_TOML)
    with pytest.warns(UserWarning):
        db = studies.run_database(case, output=str(tmp_path / "db"))
    assert db.complete and db.output_dir == str(tmp_path / "db")
    assert (tmp_path / "db" / "database.csv").read_bytes() == (d / "db" / "database.csv").read_bytes()
    assert (tmp_path / "db" / "per_mach.csv").read_bytes() == (d / "db" / "per_mach.csv").read_bytes()
    assert "database.json" in db.files and db.summary["rows"] == 84
    with pytest.warns(UserWarning):
        mem = studies.run_database(case)
    assert np.array_equal(db.rows["Cm"], mem.rows["Cm"])


def test_database_shard_is_incomplete(tmp_path):
    (tmp_path / "case.toml").write_text(DATABASE_TOML.replace("damping = true", "damping = false"))
    db = studies.run_database(tmp_path / "case.toml", output=str(tmp_path / "s0"), shard="0/2")
    assert not db.complete and db.rows is None and db.summary["shard"] == "0/2"
    with pytest.raises(capsule.InputError, match="shard"):
        studies.run_database(tmp_path / "case.toml", output=str(tmp_path / "s0"), shard="2/2")
    with pytest.raises(capsule.InputError, match="output"):
        studies.run_database(tmp_path / "case.toml", resume=True)


# ---- the reader -----------------------------------------------------------------------------------

def test_reader_messages_name_file_line_and_key(tmp_path):
    f = tmp_path / "case.toml"
    f.write_text(DATABASE_TOML.replace('alpha_deg = "0:30:5"', 'alpha_degs = "0:30:5"'))
    with pytest.raises(capsule.InputError, match=r"case\.toml:13: unknown key 'alpha_degs' in \[flow\]"):
        studies.read_case(f, "database")
    # The same through the program: exit 3 and the same line.
    import subprocess
    p = subprocess.run([os.environ["CAPSULE_EXE"], "database", str(f)], capture_output=True, text=True)
    assert p.returncode == 3 and "case.toml:13: unknown key 'alpha_degs' in [flow]" in p.stderr
    with pytest.raises(capsule.InputError, match=r"<text>:2: TOML syntax error"):
        studies.read_case('case = "gemini"\n[body\n')
    with pytest.raises(capsule.InputError, match=r"mine:1: unknown key 'bogus'"):
        studies.read_case("bogus = 1\n", name="mine")
    with pytest.raises(capsule.InputError, match=r"<dict>: reference.cg_m is required"):
        studies.run_database({"body": {"shape": "gemini", "segments": 24}, "flow": {"mach": 5, "alpha_deg": [0], "beta_deg": [0]},
                              "reference": {"area_m2": 1.0, "length_m": 1.0}})
    with pytest.raises(capsule.InputError, match="unknown shape|shape"):
        studies.read_case({"case": "gemini", "body": {"shape": "no-such-shape"}})
    with pytest.raises(capsule.InputError, match="job"):
        studies.read_case(WHATIF_DICT, "tunnel")
    with pytest.raises(capsule.InputError, match="a TOML value"):
        studies.to_toml({"case": object()})


def test_read_case_values():
    c = studies.read_case(DATABASE_TOML, "database")
    assert c.job == "database" and c.name == "small database" and c.path is None
    assert np.array_equal(c.mach, [5, 10]) and np.array_equal(c.alpha_deg, np.arange(0, 31, 5))
    assert c.cg_m.shape == (2, 3) and c.cg_m[0, 2] == 0.038
    assert c.ref_area_m2 == 4.1043 and c.ref_length_m == 1.143  # TR-651's Gemini reference (aero/cases.hpp)
    w = studies.read_case(WHATIF_DICT)
    assert w.num_points == 6 and w.has_deorbit and np.allclose(w.sweep["cg_z_m"], [0.028, 0.038, 0.048])


def test_to_toml_reads_back_with_tomllib():
    d = {"title": 'a "quoted"\ntitle', "x": 1.0e-300, "n": 3, "flag": True, "list": [1, 2.5, "optimal"],
         "body": {"parameters": {"shoulder-radius": 0.05}},
         "sweep": {"cg_z_m": {"start": 0.0, "stop": 0.1, "count": 3}, "v": np.array([0.1, 0.2])}}
    back = tomllib.loads(studies.to_toml(d))
    assert back["title"] == d["title"] and back["x"] == 1.0e-300 and back["flag"] is True
    assert back["list"] == [1, 2.5, "optimal"] and back["body"]["parameters"]["shoulder-radius"] == 0.05
    assert back["sweep"]["cg_z_m"] == {"start": 0.0, "stop": 0.1, "count": 3} and back["sweep"]["v"] == [0.1, 0.2]
