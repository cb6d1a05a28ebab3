#!/usr/bin/env python3
"""scripts/compare-outputs against folders made here, each with one known change: the script
agrees where the change is within its stated tolerances or in an ignored field, and names the
file and key where it is not. Run by CTest (compare_outputs_selftest); python3 only."""

import json
import os
import shutil
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "compare-outputs")

TRIM = {"trim_alpha_deg": 16.35615581337119, "threads": 2, "version": "0.1.0",
        "trims": [{"alpha_deg": 16.35615581337119, "CD": 1.5540799259323934, "CC": -1.0955246133775637e-11,
                   "stable": True}],
        "body": "build/gemini/gemini.glb"}
CSV = "# capsule aero table 1\n# ref_area_m2 = 4.1043000000000003\nmach,alpha_deg,CA,alpha_trim_deg\n20,0,1.749256471,16.3561558\n"
DML = '<?xml version="1.0"?>\n<creationDate date="2026-12-18" />\n<v>1.6512819242592724  1.650566505089715</v>\n'


def make(root):
    os.makedirs(os.path.join(root, "database"))
    with open(os.path.join(root, "trim.json"), "w") as f:
        json.dump(TRIM, f)
    with open(os.path.join(root, "aero_table.csv"), "w") as f:
        f.write(CSV)
    with open(os.path.join(root, "database", "database_cg0.dml"), "w") as f:
        f.write(DML)
    with open(os.path.join(root, "plot.png"), "wb") as f:
        f.write(b"\x89PNG")


def run(ref, new, flags=()):
    p = subprocess.run([sys.executable, SCRIPT, *flags, ref, new], capture_output=True, text=True)
    return p.returncode, p.stdout


failures = []


def expect(name, change, code, says=None, flags=()):
    with tempfile.TemporaryDirectory(prefix="capsule_test_compare_") as d:
        ref, new = os.path.join(d, "ref"), os.path.join(d, "new")
        make(ref)
        make(new)
        change(new)
        got, out = run(ref, new, flags)
        if got != code or (says and says not in out):
            failures.append(f"{name}: exit {got} (want {code}), output:\n{out}")


def edit_json(key_path, f):
    def change(new):
        p = os.path.join(new, "trim.json")
        j = json.load(open(p))
        o = j
        for k in key_path[:-1]:
            o = o[k]
        o[key_path[-1]] = f(o[key_path[-1]])
        json.dump(j, open(p, "w"))
    return change


def edit_text(name, old, new_text):
    def change(new):
        p = os.path.join(new, name)
        s = open(p).read()
        assert old in s
        open(p, "w").write(s.replace(old, new_text, 1))
    return change


expect("identical folders agree", lambda new: None, 0)
# 1e-8 relative is ten times the 1e-9 rule.
expect("a coefficient off by 1e-8 relative", edit_json(["trims", 0, "CD"], lambda v: v * (1 + 1e-8)), 1, "trims[0].CD")
expect("a coefficient off by 5e-10 relative", edit_json(["trims", 0, "CD"], lambda v: v * (1 + 5e-10)), 0)
# The absolute floor, 1e-11: a cancellation residue moving by 5e-12 agrees, by 5e-11 does not.
expect("a residue moving below the floor", edit_json(["trims", 0, "CC"], lambda v: v + 5e-12), 0)
expect("a residue moving above the floor", edit_json(["trims", 0, "CC"], lambda v: v + 5e-11), 1, "trims[0].CC")
# Trim angles: 1e-7 rad = 5.73e-6 deg.
expect("a trim angle within 1e-7 rad", edit_json(["trim_alpha_deg"], lambda v: v + 3e-6), 0)
expect("a trim angle in trims[] beyond 1e-7 rad", edit_json(["trims", 0, "alpha_deg"], lambda v: v + 1e-5), 1, "trims[0].alpha_deg")
expect("a CSV trim column within 1e-7 rad", edit_text("aero_table.csv", "16.3561558", "16.3561588"), 0)
expect("ignored: threads", edit_json(["threads"], lambda v: 7), 0)
expect("ignored: version", edit_json(["version"], lambda v: "9.9.9"), 0)
expect("a text field", edit_json(["body"], lambda v: "elsewhere.glb"), 1, "body")
expect("a boolean", edit_json(["trims", 0, "stable"], lambda v: False), 1, "trims[0].stable")
expect("a CSV cell", edit_text("aero_table.csv", "1.749256471", "1.749256481"), 1, "aero_table.csv: row 1, CA")
expect("a CSV comment's number", edit_text("aero_table.csv", "4.1043000000000003", "4.1044"), 1, "comment line 2")
expect("a DAVE-ML number", edit_text("database/database_cg0.dml", "1.650566505089715", "1.650566515089715"), 1,
       "database/database_cg0.dml: line 3, number 2")
expect("ignored: the DAVE-ML creation date", edit_text("database/database_cg0.dml", "2026-12-18", "2027-01-01"), 0)
expect("a missing picture", lambda new: os.remove(os.path.join(new, "plot.png")), 1, "plot.png: missing")
expect("an extra file", lambda new: shutil.copy(os.path.join(new, "trim.json"), os.path.join(new, "extra.json")), 1,
       "extra.json: missing")

# --allow-additions: a new file, key or trailing column is listed, not a difference; a dropped or
# changed one still is.
ADD = ("--allow-additions",)
expect("allowed: an extra file", lambda new: shutil.copy(os.path.join(new, "trim.json"), os.path.join(new, "extra.json")), 0,
       "added: extra.json", ADD)
expect("allowed: an extra key", edit_json(["trims", 0], lambda v: {**v, "CL": 0.5}), 0, "added: trim.json: trims[0].CL", ADD)
expect("allowed: an appended CSV column", edit_text("aero_table.csv", "alpha_trim_deg\n20,0,1.749256471,16.3561558",
                                                    "alpha_trim_deg,pitch\n20,0,1.749256471,16.3561558,3"), 0,
       "added: aero_table.csv: columns: pitch", ADD)
expect("still a difference with additions allowed: a cell", edit_text("aero_table.csv", "1.749256471", "1.749256481"), 1,
       "aero_table.csv: row 1, CA", ADD)
expect("still a difference with additions allowed: a missing picture", lambda new: os.remove(os.path.join(new, "plot.png")), 1,
       "plot.png: missing", ADD)
expect("still a difference with additions allowed: a dropped key", edit_json(["trims", 0], lambda v: {k: x for k, x in v.items() if k != "CD"}),
       1, "trims[0].CD", ADD)
expect("still a difference with additions allowed: a column inserted before others",
       edit_text("aero_table.csv", "mach,alpha_deg", "mach,extra,alpha_deg"), 1, "header", ADD)

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("compare-outputs: all cases as expected")
