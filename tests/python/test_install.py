"""`cmake --install` puts a package that imports and works without the build tree."""
import os
import subprocess
import sys

import pytest


def test_cmake_install_gives_a_working_package(tmp_path):
    build = os.environ.get("CAPSULE_BUILD_DIR")
    if not build:
        pytest.fail("CAPSULE_BUILD_DIR is not set: run the Python tests through ctest")
    # DESTDIR stages the install under tmp_path instead of the system's site-packages.
    p = subprocess.run(["cmake", "--install", build, "--component", "python"], capture_output=True, text=True,
                       env=dict(os.environ, DESTDIR=str(tmp_path)))
    assert p.returncode == 0, p.stderr
    packages = list(tmp_path.rglob("capsule/__init__.py"))
    assert len(packages) == 1, packages
    site = packages[0].parent.parent
    assert site.name in ("dist-packages", "site-packages")
    names = {f.name for f in packages[0].parent.iterdir()}
    assert {"__init__.py", "aero.pyi", "geometry.pyi", "py.typed"} <= names
    assert any(n.startswith("_capsule") and n.endswith(".so") for n in names)
    # A fresh interpreter with only the installed folder on its path: the sphere's Newtonian drag
    # on 96 segments is within 2e-3 of Cp_max / 2 = 1 (test_aero's convergence test).
    code = ("import math, capsule; assert capsule.__file__.startswith(%r); "
            "s = capsule.Solver(capsule.shape('sphere', radius=1.0, segments=96)); "
            "r = s.coefficients(0.0, mach=10.0, cp_max='newtonian', ref_area_m2=math.pi, ref_length_m=1.0); "
            "print(float(r['CD']))" % str(site))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                         env={"PATH": os.environ.get("PATH", ""), "PYTHONPATH": str(site)})
    assert run.returncode == 0, run.stderr
    assert abs(float(run.stdout) - 1.0) < 2e-3
