#pragma once
// The output forms the studies and the program share: small JSON forms, and the coefficients'
// JSON and CSV rows (docs/aero.md gives their keys and columns).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/mesh_check.hpp"
#include "capsule/geometry/mesh.hpp"

namespace capsule::studies {

/// [x, y, z].
nlohmann::json vector_json(const Eigen::Vector3d& v);
/// Part name -> triangle count.
nlohmann::json parts_json(const geometry::Mesh& mesh);
/// x, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::json number_or_null(double x);
/// CA ... CC, L_over_D, x_cp_m (null when undefined), delta_cp_deg.
nlohmann::json coefficients_json(const aero::Coefficients& c);
/// One attitude's result: its coefficients, mach (null for M -> infinity, with mach_infinite),
/// alpha_deg and beta_deg as the user wrote them, cp_max, wetted_fraction and the parts'.
nlohmann::json result_json(const aero::AeroResult& r);
/// One trim of `capsule trim --json` (its "trims" entries): result_json and stable, the static
/// derivatives per rad with Cm_alpha_error_per_rad and derivative_step_deg, x_cp_minus_cg_m.
nlohmann::json trim_json(const aero::TrimPoint& p);
/// `capsule mesh check --json`'s checks: the counts and the verdicts (closed, manifold, ...).
nlohmann::json mesh_check_json(const geometry::MeshCheck& c);
/// The CSV of `capsule aero --csv`: a header and, per result, the total's row and each part's.
std::string aero_results_csv(const std::vector<aero::AeroResult>& results);

}  // namespace capsule::studies
