#pragma once
// Aerodynamic databases: the coefficients over Mach x alpha x beta x CG, computed in chunks of
// attitudes so that a long run can be resumed, split into shards and merged (issue 8).
//
// The geometry of an attitude (which panels are wet, sin^2 of their incidence) does not depend
// on Mach, and a CG only moves the moment reference (DESIGN.md): a chunk computes the geometry
// of its attitudes once (aero::sweep, TBB across attitudes) and evaluates every Mach and every
// CG from it. The unit of work, of resumption and of sharding is the chunk; its result is a
// block of rows of the long-form CSV, written whole (temporary file, then rename). The
// finished database is the header and the chunks in order, so a run resumed or merged from
// shards is byte-identical to an uninterrupted one.
//
// Long-form CSV, one row per (attitude, Mach, CG), in that nesting (attitude outermost, alpha
// before beta): columns `cg_index,mach,alpha_deg,beta_deg` then the total's
// `CA,CY,CN,Cl,Cm,Cn,CL,CD,CC,L_over_D,x_cp_m` and, per part present, `<part>_CA` ...
// `<part>_Cn` (the part's force and moment coefficients on the whole capsule's reference).
// Coefficients are non-dimensional (moments with S c about the CG), body axes of
// docs/notation.md; each number in the shortest form that reads back as the same double.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "capsule/aero/solver.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/aero/trim.hpp"

namespace capsule::aero {

struct DatabaseGrid {
  std::vector<double> mach;       ///< ascending, each valid for `flow`'s Cp_max law
  std::vector<double> alpha_rad;  ///< ascending
  std::vector<double> beta_rad;   ///< ascending
  std::vector<Reference> refs;    ///< one per CG (same S and c), >= 1
  FlowCondition flow;             ///< gamma and the Cp_max law; its Mach is replaced
  PressureModel model;
  std::size_t chunk_attitudes = 64;  ///< attitudes per chunk, >= 1
  /// The angles as the case file gave them, deg, for the files' labels (so that 15 reads 15, not
  /// the degree value of 15 deg in radians); empty = alpha_rad and beta_rad converted.
  std::vector<double> alpha_deg, beta_deg;
  /// Throws capsule::InputError about its case-layer field ("mach", "alpha_deg", "beta_deg",
  /// "cg_m", "chunk_attitudes") for an empty or unsorted axis, a Mach the law cannot take,
  /// references that differ in S or c, a chunk size of 0.
  void validate() const;
  std::size_t attitude_count() const { return alpha_rad.size() * beta_rad.size(); }
  std::size_t chunk_count() const { return (attitude_count() + chunk_attitudes - 1) / chunk_attitudes; }
};

/// The chunks of shard `index` of `count` (0 <= index < count): k with k mod count == index.
/// Deterministic, and the shards partition 0..n_chunks-1. InputError about the field "shard"
/// otherwise.
std::vector<std::size_t> shard_chunks(std::size_t n_chunks, std::size_t index, std::size_t count);

/// The CSV header row (with its newline) for the parts present.
std::string database_csv_header(const std::array<bool, kNumParts>& parts_present);

/// Which parts a solver's mesh has.
std::array<bool, kNumParts> parts_present(const NewtonianSolver& solver);

/// The rows of chunk k (0 <= k < chunk_count()), each ending in a newline.
std::string database_chunk_csv(const NewtonianSolver& solver, const DatabaseGrid& grid, std::size_t chunk);

/// Parses chunks' rows back into one table per CG. `chunks` holds (name, rows) of each chunk file;
/// InputError names the chunk and its line for a row that does not parse, does not belong to the
/// grid, or repeats a grid point, and names the count of grid points that have no row.
std::vector<AeroTable> database_tables(const std::vector<std::pair<std::string, std::string>>& chunks,
                                       const DatabaseGrid& grid, const std::array<bool, kNumParts>& parts_present);

/// Per Mach of a table: the stable trim at beta = 0 nearest alpha = 0 (C_m falling through zero
/// on the table's interpolant), the coefficients there and the secant slopes over its alpha cell.
/// None (found = false) when beta = 0 lies outside the table's beta range.
struct TableTrim {
  double mach = 0.0;
  bool found = false;
  double alpha_rad = 0.0;
  double CL = 0, CD = 0, L_over_D = 0;
  double Cm_alpha = 0, CL_alpha = 0;  ///< per rad
};
std::vector<TableTrim> table_trims(const AeroTable& t);

/// FNV-1a (64 bit) of the mesh's vertices, triangles and part tags: a stable fingerprint for the
/// sidecar, so a database says which mesh it was computed on.
std::string mesh_fingerprint(const geometry::Mesh& mesh);

}  // namespace capsule::aero
