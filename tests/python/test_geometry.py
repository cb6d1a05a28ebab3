"""capsule.geometry against the program on the same meshes and against closed forms."""
import math
import subprocess

import numpy as np
import pytest

import capsule
from conftest import capsule_exe, run_cli


def test_shape_equals_the_generated_file(tmp_path):
    # `capsule mesh generate` writes the same generate_shape() mesh; binary STL stores float32,
    # so the coordinates agree to float rounding (6e-8 relative, 1e-7 m on a 1.1 m body).
    path = tmp_path / "g.stl"
    mesh = capsule.shape("gemini", segments=48, shoulder_radius=0.12)
    p = subprocess.run([capsule_exe(), "mesh", "generate", "gemini", "--segments", "48", "--shoulder-radius", "0.12",
                        "-o", str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    read = capsule.load_mesh(str(path))
    assert read.num_triangles == mesh.num_triangles
    # The reader keeps the triangles' order and corners: compare corner by corner.
    np.testing.assert_allclose(read.vertices[read.triangles], mesh.vertices[mesh.triangles], rtol=0, atol=2e-7)
    check = read.check()
    j = run_cli("mesh", "check", str(path), "--json")
    for key in ["triangles", "vertices", "closed", "manifold", "outward_oriented", "self_intersections",
                "boundary_edges", "valid_solid"]:
        assert check[key] == j[key], key
    assert read.part_counts() == j["parts"]


def test_units_scale_the_file(tmp_path):
    path = tmp_path / "s.ply"
    capsule.shape("sphere", radius=1.0, segments=24).write(str(path))
    m = capsule.load_mesh(str(path))
    mm = capsule.load_mesh(str(path), units="mm")
    np.testing.assert_allclose(mm.vertices, m.vertices * 1e-3, rtol=1e-15)
    with pytest.raises(capsule.InputError, match="units"):
        capsule.load_mesh(str(path), units="furlong")


def test_sphere_volume_and_inertia_converge_to_closed_forms():
    # Inscribed facets: the volume error falls as the facet size squared (ratio ~4 per halving).
    errors = []
    for segments in (24, 48, 96):
        m = capsule.shape("sphere", radius=1.0, segments=segments)
        errors.append(4.0 / 3.0 * math.pi - m.volume_m3())
    assert all(e > 0 for e in errors)
    assert 3.0 < errors[0] / errors[1] < 5.0 and 3.0 < errors[1] / errors[2] < 5.0
    mp = capsule.shape("sphere", radius=1.0, segments=96).mass_properties(mass_kg=10.0)
    # Solid sphere: I = 2/5 m R^2 = 4 kg m^2; the faceted one within its volume error (~1e-3).
    np.testing.assert_allclose(np.diag(mp["inertia_kgm2"]), 4.0, rtol=2e-3)
    np.testing.assert_allclose(mp["center_of_mass_m"][1:], 0.0, atol=1e-12)


def test_mass_properties_equal_the_programs(tmp_path):
    path = tmp_path / "g.stl"
    capsule.shape("gemini", segments=48).write(str(path))
    m = capsule.load_mesh(str(path))
    mp = m.mass_properties(mass_kg=2178.0)
    j = run_cli("mesh", "check", str(path), "--mass", "2178", "--json")
    # Same library function on the same file: the program prints shortest round-trip decimals.
    np.testing.assert_array_equal(mp["center_of_mass_m"], j["center_of_mass_m"])
    np.testing.assert_array_equal(mp["inertia_kgm2"], j["inertia_kgm2"])


def test_a_tetrahedron_from_arrays():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    t = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    m = capsule.Mesh(v, t, parts=["other"] * 4)
    assert m.volume_m3() == pytest.approx(1.0 / 6.0, rel=1e-14)  # closed form: 1/6
    assert m.area_m2() == pytest.approx(1.5 + math.sqrt(3) / 2, rel=1e-14)
    assert m.check()["valid_solid"]
    np.testing.assert_allclose(m.areas.sum(), m.area_m2(), rtol=1e-15)
    with pytest.raises(capsule.InputError, match="triangles: triangle 0 names vertex 7 of 4"):
        capsule.Mesh(v, [[0, 1, 7]])
    with pytest.raises(capsule.InputError, match="parts: one part per triangle"):
        capsule.Mesh(v, t, parts=["other"])


def test_arrays_are_read_only_views_with_stated_dtypes():
    m = capsule.shape("gemini", segments=24)
    assert m.vertices.dtype == np.float64 and m.vertices.shape == (m.num_vertices, 3)
    assert m.triangles.dtype == np.uint32 and m.triangles.shape == (m.num_triangles, 3)
    assert m.parts.dtype == np.uint8 and set(np.unique(m.parts)) <= set(range(len(capsule.PART_NAMES)))
    assert m.vertices.__array_interface__["data"][0] == m.vertices.__array_interface__["data"][0]
    assert not m.vertices.flags.writeable and not m.triangles.flags.writeable
    counts = m.part_counts()
    for code, name in enumerate(capsule.PART_NAMES):
        assert counts.get(name, 0) == int((m.parts == code).sum())
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-12)


def test_shape_errors_name_the_keyword():
    with pytest.raises(capsule.InputError, match="wingspan: shape 'gemini' has no such parameter"):
        capsule.shape("gemini", wingspan=3.0)
    with pytest.raises(capsule.InputError, match="max_edge_m"):
        capsule.shape("gemini", max_edge_m=0.0)
    with pytest.raises(capsule.InputError, match="shape"):
        capsule.shape("saucer")
    assert "<capsule.Mesh:" in repr(capsule.shape("disc", segments=16))
