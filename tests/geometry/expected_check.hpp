#pragma once
// What a test expects of check_mesh: the counts and verdicts it names, each checked with its own
// CHECK (a failure names the field and both values), the others left alone; and the expectation
// every clean closed mesh of one component meets.
#include <cstddef>
#include <optional>

#include <catch2/catch.hpp>

#include "capsule/geometry/mesh_check.hpp"

// MeshCheck's counts and its verdicts (member functions), each list in MeshCheck's order.
#define CAPSULE_TEST_CHECK_COUNTS(X)                                                                                  \
  X(triangles) X(vertices) X(boundary_edges) X(non_manifold_edges) X(non_manifold_vertices) X(inconsistent_edges) \
  X(degenerate_faces) X(duplicate_faces) X(self_intersections) X(connected_components) X(inward_components)
#define CAPSULE_TEST_CHECK_VERDICTS(X) X(closed) X(manifold) X(consistently_oriented) X(outward_oriented) X(valid_solid)

namespace capsule::test {

/// The fields an expectation can name, in this order in its designated initializer: the counts,
/// usable_arrays (array_error empty) and self_intersections_checked, then the verdicts.
struct ExpectedCheck {
#define CAPSULE_TEST_COUNT_FIELD(name) std::optional<std::size_t> name{};
  CAPSULE_TEST_CHECK_COUNTS(CAPSULE_TEST_COUNT_FIELD)
#undef CAPSULE_TEST_COUNT_FIELD
  std::optional<bool> usable_arrays{}, self_intersections_checked{};
#define CAPSULE_TEST_VERDICT_FIELD(name) std::optional<bool> name{};
  CAPSULE_TEST_CHECK_VERDICTS(CAPSULE_TEST_VERDICT_FIELD)
#undef CAPSULE_TEST_VERDICT_FIELD
};

inline void check_expected(const geometry::MeshCheck& c, const ExpectedCheck& e) {
#define CAPSULE_TEST_CHECK_COUNT(name) \
  if (e.name) CHECK(c.name == *e.name);
  CAPSULE_TEST_CHECK_COUNTS(CAPSULE_TEST_CHECK_COUNT)
#undef CAPSULE_TEST_CHECK_COUNT
  if (e.usable_arrays) CHECK(c.array_error.empty() == *e.usable_arrays);
  if (e.self_intersections_checked) CHECK(c.self_intersections_checked == *e.self_intersections_checked);
#define CAPSULE_TEST_CHECK_VERDICT(name) \
  if (e.name) CHECK(c.name() == *e.name);
  CAPSULE_TEST_CHECK_VERDICTS(CAPSULE_TEST_CHECK_VERDICT)
#undef CAPSULE_TEST_CHECK_VERDICT
}

/// A clean closed mesh: usable arrays, no defect of any kind, one outward component, every
/// verdict true.
inline void require_clean_solid(const geometry::MeshCheck& c) {
  check_expected(c, {.boundary_edges = 0, .non_manifold_edges = 0, .non_manifold_vertices = 0, .inconsistent_edges = 0,
                     .degenerate_faces = 0, .duplicate_faces = 0, .self_intersections = 0, .connected_components = 1,
                     .inward_components = 0, .usable_arrays = true, .self_intersections_checked = true,
                     .closed = true, .manifold = true, .consistently_oriented = true, .outward_oriented = true,
                     .valid_solid = true});
}

}  // namespace capsule::test
