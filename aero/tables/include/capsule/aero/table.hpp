#pragma once
#include <string_view>
// Aerodynamic tables over (Mach, alpha, beta): the contract between `aero` and its users.
// The tunnel, the separated-flow model, the pitch integrator and the database read tables,
// so a trajectory never re-traces rays and a user can feed tables measured in a tunnel.
//
// File format (docs/aero.md, "Aerodynamic tables"): CSV with '#' header lines
//   # capsule aero table 1
//   # ref_area_m2 = S, ref_length_m = c, moment_ref_m = x y z
//   # description = free text
// then a header row `mach,alpha_deg,beta_deg,part,CA,CY,CN,Cl,Cm,Cn,CL,CD,CC` and one row per
// grid point and part ("total", then each part present), the grid complete, axes ascending.
#include <array>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"

namespace capsule::aero {

/// The first line of the aerodynamic table's CSV: what marks a file as one (its readers and
/// the report's recognition use this).
inline constexpr std::string_view kAeroTableMagic = "# capsule aero table 1";

/// The tabulated coefficients, in this order.
enum class Coef { CA, CY, CN, Cl, Cm, Cn, CL, CD, CC };
inline constexpr std::size_t kNumCoefs = 9;
inline constexpr std::array<const char*, kNumCoefs> kCoefNames = {"CA", "CY", "CN", "Cl", "Cm", "Cn", "CL", "CD", "CC"};

/// One interpolated sample: coefficients of the total (index 0) and of each part (1 + part index).
struct TableSample {
  std::array<std::array<double, kNumCoefs>, 1 + kNumParts> values{};
  bool clamped = false;  ///< a coordinate lay outside the table and was clamped
  double get(Coef c, int part_slot = 0) const { return values[part_slot][static_cast<int>(c)]; }
};

class AeroTable {
 public:
  AeroTable() = default;
  /// Empty table on these axes (ascending, radians for the angles; each at least one point).
  AeroTable(std::vector<double> mach, std::vector<double> alpha_rad, std::vector<double> beta_rad, Reference ref,
            std::array<bool, kNumParts> parts_present);

  const std::vector<double>& mach() const { return mach_; }
  const std::vector<double>& alpha_rad() const { return alpha_; }
  const std::vector<double>& beta_rad() const { return beta_; }
  const Reference& reference() const { return ref_; }
  const std::array<bool, kNumParts>& parts_present() const { return parts_; }
  std::string description;

  /// Slot 0 = total, 1 + k = part k.
  double& at(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c);
  double at(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c) const;
  void set(std::size_t im, std::size_t ia, std::size_t ib, const AeroResult& r);

  /// Multilinear interpolation; outside the axes the coordinate is clamped and `warn` (if
  /// set) is called once per call with a message naming the axis and the value. A
  /// non-finite coordinate throws capsule::InputError. (Axes are finite: an M -> infinity
  /// table is tabulated at a large finite Mach.)
  TableSample lookup(double mach, double alpha_rad, double beta_rad,
                     const std::function<void(const std::string&)>& warn = {}) const;

  /// Writes the documented CSV (temporary file, then rename). Throws capsule::InputError.
  void write(const std::filesystem::path& path) const;
  /// Reads a table file of either format: a DAVE-ML file (extension ".dml", or text beginning
  /// with "<?xml" or "<DAVEfunc"; see capsule/aero/daveml.hpp) as
  /// DaveMLModel::read(path).to_aero_table(), anything else as read_csv(path), so every reader
  /// of aero tables (entry --aero-table, pitch --tables, the tunnel) reads DAVE-ML. Defined in
  /// table_file.cpp, above both formats (this header does not include the DAVE-ML one).
  static AeroTable read(const std::filesystem::path& path);
  /// Reads the CSV back. Throws capsule::InputError naming the file and line for a bad file.
  static AeroTable read_csv(const std::filesystem::path& path);

 private:
  std::size_t index(std::size_t im, std::size_t ia, std::size_t ib, int slot, Coef c) const;
  std::vector<double> mach_, alpha_, beta_;
  Reference ref_;
  std::array<bool, kNumParts> parts_{};
  std::vector<double> data_;
};

/// A sweep over attitudes x flow conditions x reference points in one call: the geometry of
/// each attitude is computed once (TBB, in parallel across attitudes) and evaluated for every
/// flow (Mach, gamma, Cp_max law) and every reference (a CG what-if moves the moment, it does
/// not recompute pressures). Result (i_attitude, i_flow, i_ref) is at
/// (i_attitude * flows.size() + i_flow) * refs.size() + i_ref.
std::vector<AeroResult> sweep(const NewtonianSolver& solver, std::span<const Attitude> attitudes,
                              std::span<const FlowCondition> flows, const PressureModel& model,
                              std::span<const Reference> refs);

/// Builds a table: the geometry of each (alpha, beta) is computed once (TBB, in parallel)
/// and evaluated for every Mach number. `flow` gives gamma and the Cp_max law.
AeroTable build_table(const NewtonianSolver& solver, const std::vector<double>& mach,
                      const std::vector<double>& alpha_rad, const std::vector<double>& beta_rad, const AeroCase& c);

}  // namespace capsule::aero
