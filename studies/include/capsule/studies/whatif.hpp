#pragma once
// What-if studies (issue 8, docs/whatif.md): sweeps over the shape parameters of a preset and
// over the CG, each point evaluated for its trim, L/D and C_D there, the static and dynamic
// derivatives and, optionally, the standard entry it would fly and the pitching motion along that
// entry (PitchStudy); and the deorbit's dV and phi variations of TR-651 chapter 3.
//
// Cost model (DESIGN.md, "The path of the data"): a mesh, its solver and the geometry of the
// trim scan and of the C_m(alpha) curves are built once per shape point; every CG point of
// that shape reads the same attitude geometries through aero::evaluate with its own Reference
// (moment transfer), so moving the CG never recomputes a pressure at an attitude already
// evaluated. Only the refinement of each CG's own trim root, the derivatives at that root and
// the split-model experiment (which rotates the parts about the CG itself) evaluate attitudes
// of their own. Points run in parallel (TBB).
//
// Units: SI inside (m, rad, kg, Pa, J/m^2); a shape parameter is in the unit the preset takes
// it in (metres, or degrees for a name ending in "-deg", geometry/shapes.hpp). Body axes B,
// signs of docs/notation.md: L/D is C_L/C_D with its sign (negative for a capsule trimmed at
// alpha > 0 with its CG toward +z_B); the entry flies the lift-up L/D, -C_L/C_D.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "capsule/common/angles.hpp"
#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/pitch.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/geometry/shapes.hpp"

namespace capsule::studies {

// ---- the sweep -----------------------------------------------------------------------------------

/// One swept dimension. A what-if's points are the Cartesian product of its axes: the shape
/// axes first (each shape point builds its own mesh), then the CG axes; the last axis varies
/// fastest.
struct SweepAxis {
  enum class Kind { shape_parameter, cg_x, cg_z };
  Kind kind = Kind::shape_parameter;
  /// The preset's parameter name ("shoulder-radius", "cone-half-angle-deg"); empty for the CG.
  std::string parameter;
  /// The case file's key and the CSV column: "shoulder_radius_m", "cone_half_angle_deg",
  /// "cg_x_m", "cg_z_m" (sweep_key()).
  std::string key;
  /// Metres (CG: body axes, x_B forward from the nose, so aft is negative), or the preset's
  /// unit for a shape parameter. At least one value, all finite.
  std::vector<double> values;
};

/// The case file's key of a preset parameter: dashes become underscores and the unit is
/// appended unless the name carries it ("shoulder-radius" -> "shoulder_radius_m",
/// "cone-half-angle-deg" -> "cone_half_angle_deg").
std::string sweep_key(const std::string& parameter);
/// The inverse of sweep_key (also accepting the parameter name itself); empty if `key` names
/// no parameter of `preset`.
std::optional<std::string> parameter_of_key(const geometry::ShapePreset& preset, const std::string& key);

/// The body: a preset with fixed overrides and a resolution, or a mesh file (then only the CG
/// can be swept).
struct BodySpec {
  std::string shape;                  ///< a preset of geometry::shape_presets(), or empty
  std::filesystem::path mesh_file;    ///< used when shape is empty
  geometry::ReadOptions read;         ///< units of the mesh file
  geometry::ShapeValues parameters;   ///< fixed overrides of the preset's defaults
  geometry::Resolution resolution;
};

/// The standard entry flown at each point's trim: the point mass (dynamics::simulate_entry)
/// from the Gemini XII state at entry_altitude_m (dynamics::gemini_xii_entry_state), lift up
/// throughout (bank 0), until end_altitude_m. Its aerodynamics are the point's trim: the
/// attitude geometry at the trim found at the case's Mach, evaluated at each Mach of `mach`
/// (Cp_max follows the case's law; with the zero leeward law C_m scales with Cp_max, so the
/// trim angle itself does not move with Mach), as B = C_D S / (2 m) and L/D = -C_L/C_D against
/// Mach (dynamics::TabulatedAerodynamics; one row when the Cp_max law does not depend on Mach).
struct EntryStudy {
  bool enabled = false;
  double mass_kg = aero::GeminiCase::mass_kg;    ///< TR-651 sec. 5.2
  double entry_altitude_m = 90.0e3;
  double end_altitude_m = 15.0e3;
  std::string atmosphere = "us76";               ///< dynamics::make_atmosphere
  double inclination_rad = 30.0 * kDeg;
  std::vector<double> mach = {1.5, 2, 3, 5, 10, 20, 30};
  /// Stagnation heating radius; empty: the shape's "nose-radius" if the preset has one, else
  /// dynamics::EntryOptions' default (3.658 m, Gemini).
  std::optional<double> nose_radius_m;
  dynamics::HeatingLaw heating = dynamics::HeatingLaw::chapman;
};

/// The linear pitching motion flown along each point's entry (docs/whatif.md, "[pitch]"; the
/// model of `capsule pitch`, docs/pitch.md): for a point with a stable trim whose entry reached
/// its end altitude, (6.7)-(6.9) about that trim along that entry's own path (the point mass with
/// the point's B and L/D against Mach, lift up throughout, dynamics::entry_trajectory), with the
/// point's C_m_alpha, C_L_alpha and C_mq + C_malphadot held constant (the values at the case's
/// Mach; the sum in C_mq, as `capsule pitch --cmq-plus-cmalphadot` gives it), mass
/// EntryStudy::mass_kg, I_y as below, the reference's S and c; then dynamics::analyse_pitch.
/// Needs the entry and the damping. The names are PitchScenario's (`capsule pitch`'s flags).
struct PitchStudy {
  bool enabled = false;
  double amplitude0_deg = 10.0;   ///< the release offset from trim at the entry, deg, in [-45, 45]
  /// Pitch moment of inertia about the CG, kg m^2 (the case's [vehicle] Iy_kg_m2); unset: m c^2
  /// with the entry mass and the reference length (TR-651 sec. 6.3's estimate).
  std::optional<double> Iy_kg_m2;
  std::string control = "none";   ///< dynamics::parse_control: none | pd:K0:K1 | rate-deadband:DEG_S:TORQUE_NM
  double control_period_s = 0.01; ///< the rate gyro's sampling (rate-deadband), s, > 0
  double output_interval_s = 0.02;  ///< the history's sampling, from which the extrema are found, s, in (0, 0.5]
  double fit_window_s = 80.0;     ///< the (6.24) omega_n fit after max q, s, > 0
  /// I_y for a mass and reference length: Iy_kg_m2, else m c^2.
  double inertia_kg_m2(double mass_kg, double ref_length_m) const {
    return Iy_kg_m2 ? *Iy_kg_m2 : mass_kg * ref_length_m * ref_length_m;
  }
};

struct DampingStudy {
  bool enabled = true;
  aero::AfterbodyModel afterbody;  ///< default newtonian
  aero::DampingOptions options;
};

/// A what-if case. validate() throws capsule::InputError about the field of the value, named
/// "section.key" as the case file holds it ("sweep.shoulder_radius_m", "entry.mass_kg", or the
/// section alone, "flow"; studies::whatif_key() shows it as "[sweep] shoulder_radius_m") for
/// anything run_whatif would reject.
struct WhatIfCase {
  std::string title;
  BodySpec body;
  /// Flow, pressure model and reference; ref.point_B is the CG of every point whose CG is not
  /// swept (cg_x_m and cg_z_m replace its x and z).
  aero::AeroCase aero;
  aero::ShadowOptions shadow;
  /// The alpha range and scan of every trim (beta 0); default -10..60 deg (aero::TrimOptions'
  /// scan and tolerance otherwise), so that a CG on the axis finds its trim at alpha = 0.
  aero::TrimOptions trim;
  DampingStudy damping;
  /// C_m(alpha) of every point (beta 0) at these angles; default 0..40 deg every degree.
  std::vector<double> curve_alpha_rad;
  EntryStudy entry;
  PitchStudy pitch;                ///< off unless the case has a [pitch]
  std::vector<SweepAxis> sweep;    ///< may be empty: one point, the case itself

  WhatIfCase();
  void validate() const;
  /// Number of points (product of the axes' sizes).
  std::size_t num_points() const;
};

// ---- the results -----------------------------------------------------------------------------

struct EntryOutcome {
  bool reached_end = false;                  ///< false: skipped out or ran out of time
  double ballistic_coefficient_m2_kg = 0.0;  ///< at the case's Mach
  double lift_up_L_over_D = 0.0;             ///< -C_L/C_D at the case's Mach
  double max_deceleration_g = 0.0;           ///< drag deceleration / g0
  double max_load_factor_g = 0.0;            ///< |aerodynamic acceleration| / g0 at that instant
  double t_max_deceleration_s = 0.0;
  double max_q_Pa = 0.0;
  double t_max_q_s = 0.0;
  double altitude_max_q_m = 0.0;
  double max_heat_flux_W_m2 = 0.0;
  double heat_load_J_m2 = 0.0;               ///< stagnation point, to the end altitude
  double duration_s = 0.0;                   ///< entry altitude to the end
  double range_earth_m = 0.0;                ///< over the rotating Earth
};

/// The pitching motion of one point along its entry (PitchStudy), by the names of `capsule pitch
/// --json` (docs/pitch.md "Analysis of a run"); angles in rad here, the outputs give them in deg
/// (alpha_amplitude_at_max_q_deg, ...). Plain values only (the chunk files serialise them).
struct PitchOutcome {
  double omega_n_at_max_q_rad_s = 0.0;   ///< (6.13) at the pitch path's sample of max q
  double zeta_at_max_q = 0.0;            ///< (6.14 corrected) there
  double alpha_amplitude_at_max_q_rad = 0.0;  ///< the amplitude envelope at max q
  double alpha_amplitude_at_end_rad = 0.0;    ///< the envelope at the end altitude
  /// The largest of the envelope from max q to the end (its value at max q and at the end included).
  double alpha_amplitude_max_after_max_q_rad = 0.0;
  double equivalent_zeta_after_max_q = 0.0;   ///< (6.24) of the omega_n fit after max q; NaN without a fit
  bool divergent = false;                     ///< the amplitude at the end exceeds that at max q
  double thruster_on_time_s = 0.0;            ///< NaN for the continuous pd law; 0 without control
  double thruster_angular_impulse_Nms = 0.0;  ///< integral of |M_c| dt
};

struct WhatIfPoint {
  std::vector<std::size_t> index;   ///< per axis of WhatIfResult::axes
  geometry::ShapeValues shape;      ///< the overrides this point's mesh was built with (empty for a mesh file)
  Eigen::Vector3d cg_B = Eigen::Vector3d::Zero();
  std::size_t trims_found = 0;      ///< C_m = 0 crossings in the trim range
  /// The reported trim: the stable one nearest alpha = 0 (aero::TrimAnalysis::primary), else
  /// the unstable one nearest alpha = 0; false when C_m does not cross zero in the range.
  bool trimmed = false;
  bool stable = false;              ///< C_m_alpha < 0 at the reported trim
  double alpha_trim_rad = 0.0;      ///< NaN and the rest NaN when !trimmed
  double CL = 0.0, CD = 0.0, L_over_D = 0.0;
  double Cm_alpha = 0.0, CL_alpha = 0.0, Cm_alpha_error = 0.0;  ///< per rad
  double x_cp_minus_cg_m = 0.0;
  /// C_mq and C_malphadot (rates with c/V) at the trim, aero::damping_derivatives; NaN when
  /// the damping is off or there is no trim.
  double Cmq_cV = 0.0, Cmalphadot_cV = 0.0;
  double Cmq_plus_Cmalphadot_cV() const { return Cmq_cV + Cmalphadot_cV; }
  /// Flown only for a stable trim when the entry is enabled.
  std::optional<EntryOutcome> entry;
  /// Flown only with the pitch study on, for a stable trim whose entry reached its end altitude
  /// and whose damping is finite.
  std::optional<PitchOutcome> pitch;
  std::vector<double> Cm_curve;     ///< C_m at WhatIfResult::curve_alpha_rad
};

struct WhatIfResult {
  std::vector<SweepAxis> axes;
  std::vector<double> curve_alpha_rad;
  std::vector<WhatIfPoint> points;  ///< row-major over axes (the last fastest)
  std::size_t meshes_built = 0;
  std::vector<std::size_t> triangles;  ///< per mesh built
  /// Attitudes whose geometry was computed, in all: the shared scans and curves, and the
  /// per-CG root refinements and derivatives.
  std::size_t attitudes_evaluated = 0;
};

/// Called after each point (from worker threads, serialised by the caller's own means).
using WhatIfProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs the case (validate() first). Throws capsule::InputError for a case that validate()
/// rejects, a mesh that cannot be read or built, a body without heat-shield and afterbody
/// parts when the damping is on (field "damping"), or an entry option out of range (field
/// "entry").
WhatIfResult run_whatif(const WhatIfCase& c, const WhatIfProgress& progress = {});

/// The derivatives a point's pitch motion is flown with: its trim, C_m_alpha, C_L_alpha, and
/// C_mq + C_malphadot all in C_mq (as PitchScenario::cmq_sum gives them), C_m_thetaddot 0.
dynamics::PitchDerivatives pitch_derivatives(const WhatIfPoint& p);

/// The pitch study's run along one entry: dynamics::entry_trajectory from
/// dynamics::gemini_xii_entry_state(e.entry_altitude_m) with `path_aero`, lift up throughout, in
/// e's atmosphere and inclination to e.end_altitude_m; dynamics::simulate_linear_pitch along it
/// with `d` at every Mach, released s.amplitude0_deg off trim, under s.control; the vehicle of
/// mass e.mass_kg, I_y s.inertia_kg_m2(m, c) and ref's S and c; dynamics::analyse_pitch over
/// s.fit_window_s. `run` and `analysis`, if given, receive the run and its analysis. Throws
/// capsule::InputError (field "pitch.control" for the law; "ld" when the path does not come down).
PitchOutcome fly_point_pitch(const PitchStudy& s, const EntryStudy& e, const aero::Reference& ref,
                             const dynamics::EntryAerodynamics& path_aero, const dynamics::PitchDerivatives& d,
                             dynamics::PitchRun* run = nullptr, dynamics::PitchAnalysis* analysis = nullptr);

/// aero::find_trims for several moment references at once (beta given): the scan attitudes'
/// geometry is computed once and evaluated for every reference; each reference's sign changes
/// are then refined by the same TOMS 748 iteration on the same C_m values as find_trims, and
/// its derivatives taken by aero::static_derivatives. The result for refs[i] therefore equals
/// find_trims(solver, beta, {flow, model, refs[i]}, options) (bitwise, in practice).
/// `attitudes_evaluated`, if given, receives the number of attitudes whose geometry was computed.
std::vector<aero::TrimAnalysis> find_trims_at(const aero::NewtonianSolver& solver, double beta_rad,
                                              const aero::FlowCondition& flow, const aero::PressureModel& model,
                                              std::span<const aero::Reference> refs, const aero::TrimOptions& options = {},
                                              std::size_t* attitudes_evaluated = nullptr);

/// The slope of the trim angle along `axis` (rad per unit of the axis), pooled over every line
/// of the grid along it (the other axes fixed) with a least-squares fit per line sharing one
/// slope: sum (x - x_line)(y - y_line) / sum (x - x_line)^2 over the stable trims. NaN when
/// fewer than two stable trims share a line.
double trim_slope(const WhatIfResult& r, std::size_t axis);

// ---- the deorbit's dV and phi (TR-651 chapter 3) --------------------------------------------------

/// Every (dV, phi) of the lists: the Euler-Hill arrival (dynamics::euler_hill_arrival) and the
/// Kepler coast after the burn (dynamics::kepler_after_burn) to the entry interface and to the
/// ground.
struct DeorbitStudy {
  dynamics::ReferenceOrbit orbit;                 ///< default: Gemini XII (aero::GeminiCase)
  std::vector<double> dv_m_s = {aero::GeminiCase::deorbit_dv_m_s};
  /// phi below retrograde, rad; an empty element is phi* of that dV (3.10).
  std::vector<std::optional<double>> phi_rad = {std::nullopt};
  double interface_altitude_m = 90.0e3;
  double inclination_rad = 30.0 * kDeg;
  DeorbitStudy();
  /// InputError about the field "deorbit.KEY" for a non-positive or non-finite dV, |phi| >= 90 deg, a
  /// negative interface altitude, an empty list.
  void validate() const;
};

struct DeorbitPoint {
  double dv_m_s = 0.0;
  bool optimal = false;            ///< phi is phi* of this dV
  double phi_rad = 0.0;            ///< NaN when phi* was asked for and none exists (3.11)
  double k = 0.0;                  ///< n H / dV
  double phi_opt_rad = 0.0;        ///< phi* (NaN if none)
  double phi_limit_rad = 0.0;      ///< beyond it the ground is not reached (NaN if none)
  dynamics::EulerHillArrival euler_hill;  ///< reaches_ground false when not reached
  bool kepler_reaches_ground = false;
  double kepler_T_s = 0.0, kepler_range_m = 0.0;                  ///< to the ground
  bool reaches_interface = false;
  double t_interface_s = 0.0, range_interface_m = 0.0;           ///< NaN when not reached
  double V_interface_m_s = 0.0, gamma_interface_rad = 0.0;       ///< inertial
  double V_rel_interface_m_s = 0.0, gamma_rel_interface_rad = 0.0;  ///< relative to the rotating air
};

/// Rows dV-major (for each dV every phi). Throws capsule::InputError as validate().
std::vector<DeorbitPoint> run_deorbit_study(const DeorbitStudy& s);

}  // namespace capsule::studies
