#pragma once
// The afterbody's separated flow and the virtual split-model experiment (TR-651 sec. 6.2,
// Figs. 6.8-6.10 and 6.13; docs/dynamic_stability.md).
//
// The capsule is split into its front panel F (the heat shield and its shoulder: parts
// heat_shield and shoulder) and its afterbody A (parts afterbody and base). The front panel
// carries the modified-Newtonian pressure. The afterbody carries, by the chosen model:
//   newtonian     only what the free stream reaches (the Newtonian shadow is vacuum);
//   reattachment  in addition, where the free stream does not reach, the pressure of the
//                 shear layer that leaves the shoulder edge: the free stream passing each edge
//                 station, turned toward the body axis by an expansion angle nu about the
//                 station's azimuthal direction (so the windward layer, already inclined toward
//                 the axis by the incidence, turns onto the afterbody and the leeward one away
//                 from it); Cp = eta Cp_l (n . d)^2 on the panels the turned stream d meets, eta
//                 the shear layer's dynamic-pressure ratio, Cp_l its stagnation coefficient;
//   table         C_S and its action point x_S from data (a user's tunnel measurements).
//
// The split-model experiment (Fig. 6.13) asks how the afterbody's load depends on its own
// attitude alpha_S and on the front panel's alpha_N, the attitude of Delta t ago under Ericsson's
// lag. A real split model gets there by tilting the front panel, which also moves its edge
// against the afterbody: an overhang one way, a step the other. The report asks to keep that
// joint out of the experiment ("flow must not enter the gap"). In the flight it stands for, the
// two parts are one rigid body and the front panel's past attitude survives only in the flow it
// shaped. So here the front panel stays in place, in body axes, and alpha_N enters through that
// flow alone:
// - the shear layer's strength: the front panel's Newtonian pressure ratio at the edge, s^2 with
//   s = v(alpha_N) . n_edge;
// - the free stream's shadow: the front panel hides an afterbody panel from the free stream if a
//   ray toward v(alpha_N) meets it, the direction in which the flow passed the edge.
// The afterbody meets both streams at alpha_S: the free stream's pressure Cp_max (n . v(alpha_S))^2,
// the turned stream's direction (the free stream at alpha_S turned by nu), and its own shadow,
// along v(alpha_S). Nothing in the load is displaced by the tilt, so no joint artefact creates
// a kink at alpha_N = alpha_S (tests/aero/test_afterbody.cpp scans across it).
//
// What may shadow a separated layer (the turned stream's rays, Embree). A shear layer is born at
// the shoulder edge it separates from and moves aft from there, so only what lies between that
// edge and an afterbody panel can hide the panel from it: the afterbody itself (a concave
// afterbody shades its own panels, e.g. gemini-stepped's RCS cylinder over its R&R frustum), and
// any part of the front panel that reaches aft of its own edge. What lies upstream of the edge,
// the heat shield's face and the rim the layer leaves, cannot: a ray traced from a panel back
// along the stream therefore ends at the plane of the shoulder edge (through the emission point,
// normal to the axis), two ray offsets short of it. The free stream is different: it comes from
// infinity, and the front panel shadows it (rays without end).
//
// Each afterbody panel meets the stream of the rim between the two edge stations that bracket its
// azimuth, interpolated in azimuth. Where a shadow edge crosses a panel it carries the share that
// K x K sub-samples find reached, so the load moves smoothly as an edge sweeps the panel.
//
// The afterbody normal-force coefficient is the report's C_S = S_bar / (q S): the afterbody's
// C_N in its own body axes, positive toward -z_B (it opposes the lift of a capsule trimmed at
// alpha > 0, and C_S > 0 there restores: C_m += xi_S C_S with xi_S < 0).
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "capsule/common/angles.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/panels.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/aero/trim.hpp"
#include "capsule/geometry/mesh.hpp"

namespace capsule::geometry {
class RayScene;
}

namespace capsule::aero {

/// The first line of the split-model table's CSV (write_split_table): what marks a file as one.
inline constexpr std::string_view kSplitTableMagic =
    "# capsule split-model table: afterbody C_S and action point x_S over (alpha_S, alpha_N)";

/// Prandtl-Meyer function nu(M) [rad], M >= 1.
double prandtl_meyer_rad(double mach, double gamma);
/// Its inverse: the Mach number whose nu is `nu_rad` (0 <= nu < nu_max). Throws InputError beyond.
double prandtl_meyer_mach(double nu_rad, double gamma);

/// Parameters of the reattachment model. Each of the turn angle and the dynamic-pressure ratio
/// is either given or follows from the isentropic expansion of the shoulder flow (edge Mach
/// `edge_mach`, total pressure behind the normal shock) to the base pressure
/// p_b = p_inf (1 + gamma M^2 Cp_base / 2):
///   nu  = nu(M_b) - nu(M_edge),   eta = gamma p_b M_b^2 / (2 q_inf) = (p_b/p_inf) M_b^2 / M^2.
/// At M -> infinity the expansion to a finite base pressure gives eta -> 0: give eta there.
struct ReattachmentParams {
  std::optional<double> turn_rad;   ///< nu; empty: Prandtl-Meyer
  std::optional<double> q_ratio;    ///< eta; empty: from the expansion
  double edge_mach = 1.0;           ///< local Mach number at the shoulder edge (the sonic line)
  double base_cp = 0.0;             ///< base pressure coefficient for the expansion
  /// Stagnation coefficient of the turned stream: the Rayleigh pitot value at M_b when the
  /// expansion gives M_b > 1, 2 (Newtonian) when eta and nu are both given.
  void validate() const;
};

/// C_S and x_S from data. Either 1-D in alpha (the afterbody's own incidence; no dependence
/// on the front panel, hence no convective lag) or 2-D over (alpha_S, alpha_N) on a full grid.
struct AfterbodyTable {
  std::vector<double> alpha_S_rad;   ///< ascending
  std::vector<double> alpha_N_rad;   ///< ascending; one element for a 1-D table
  std::vector<double> CS;            ///< [iS * alpha_N.size() + iN]
  std::vector<double> xS_m;          ///< the action point along x_B, m (negative aft of the nose)
  /// Bilinear, clamped at the ends.
  std::pair<double, double> lookup(double alpha_S_rad, double alpha_N_rad) const;
  /// CSV with '#' comments and a header `alpha_deg,CS,xS_m` (1-D) or
  /// `alpha_S_deg,alpha_N_deg,CS,xS_m` (2-D, rows on a full grid). Throws InputError naming the file.
  static AfterbodyTable read(const std::filesystem::path& path);
};

struct AfterbodyModel {
  enum class Kind { newtonian, reattachment, table } kind = Kind::newtonian;
  ReattachmentParams reattachment;
  std::shared_ptr<const AfterbodyTable> table;
};
/// "newtonian"; "reattachment" (Prandtl-Meyer for both); "reattachment:turn_deg=N,q_ratio=E,
/// edge_mach=M,base_cp=C" (any subset, comma-separated); "table:FILE". Throws InputError
/// of field "afterbody".
AfterbodyModel parse_afterbody_model(std::string_view text);
std::string to_string(const AfterbodyModel& model);

/// A station of the shoulder edge: where a front-panel triangle meets an afterbody one.
struct RimStation {
  Eigen::Vector3d point_B;         ///< edge midpoint
  Eigen::Vector3d normal_B;        ///< the front panel's outward normal there
  double azimuth_rad = 0.0;        ///< atan2(z, y) about the body axis
};

/// The afterbody's load at one (alpha_S, alpha_N), in its own body axes (its frame at alpha_S),
/// about the nose of the undisplaced body. Linear in eta: the turned-stream part is kept per
/// unit eta so that a calibration can rescale it without tracing again.
struct AfterbodyLoad {
  double alpha_S_rad = 0.0, alpha_N_rad = 0.0;
  Eigen::Vector3d F_free_over_q = Eigen::Vector3d::Zero();    ///< m^2, where the free stream reaches
  Eigen::Vector3d M_free_over_q = Eigen::Vector3d::Zero();    ///< m^3, about the nose
  Eigen::Vector3d F_turned_per_eta = Eigen::Vector3d::Zero(); ///< m^2 per unit eta
  Eigen::Vector3d M_turned_per_eta = Eigen::Vector3d::Zero(); ///< m^3 per unit eta
  double eta = 0.0;                 ///< the model's dynamic-pressure ratio
  double turn_rad = 0.0;            ///< the model's expansion angle
  double wetted_area_m2 = 0.0;      ///< reached by the free stream
  double reached_area_m2 = 0.0;     ///< reached by the turned stream (not by the free stream)
  std::size_t rays_cast = 0;
  std::size_t turned_rays_blocked = 0;  ///< turned-stream rays that met the front panel or the afterbody

  Eigen::Vector3d F_over_q() const { return F_free_over_q + eta * F_turned_per_eta; }
  Eigen::Vector3d M_over_q() const { return M_free_over_q + eta * M_turned_per_eta; }
};

/// C_S, x_S and xi_S of a load for a reference (area S, length c, CG).
struct AfterbodyForce {
  double CS = 0.0;     ///< afterbody C_N in its own axes
  double xS_m = 0.0;   ///< where the afterbody resultant's line of action crosses the axis (NaN if C_S = 0)
  double xi_S = 0.0;   ///< (x_S - x_CG) / c
  Coefficients coefficients;  ///< the afterbody's coefficients about the reference point
};
AfterbodyForce afterbody_force(const AfterbodyLoad& load, const Reference& ref);
class SplitBody;
/// The afterbody's force at (alpha_S, alpha_N) under any model: the table's C_S at x_S (normal to
/// the afterbody's axis), or the panel load of SplitBody::load.
AfterbodyForce afterbody_force(const SplitBody& body, double alpha_S_rad, double alpha_N_rad, const FlowCondition& flow,
                               const AfterbodyModel& model, const Reference& ref);

/// The capsule split into front panel and afterbody. Its loads are about the nose; the moment
/// reference, with the CG, is the Reference each call is handed (one CG: the body stores none).
/// Builds once: the panels of each part, the shoulder edge, the afterbody panels' edge
/// neighbours, one Embree scene per part (the front panel's tests its shadow along v(alpha_N), the
/// afterbody's its own along v(alpha_S)), and a Newtonian solver of the whole mesh for the front
/// panel (convex and ahead of the afterbody, so the afterbody never shadows it). load() is const
/// and its rays run in parallel (TBB).
class SplitBody {
 public:
  /// Throws capsule::InputError when the mesh has no front panel (heat_shield/shoulder), no
  /// afterbody (afterbody/base) or no edge between them, naming how to tag the parts. `shadow`
  /// sets the whole-body solver's mode; on the afterbody, panels that a shadow edge crosses get
  /// K x K sub-samples (K = shadow.subsamples in subsample mode, else 4) whatever the mode.
  explicit SplitBody(const geometry::Mesh& mesh, const ShadowOptions& shadow = {});
  ~SplitBody();
  SplitBody(SplitBody&&) noexcept;
  SplitBody& operator=(SplitBody&&) noexcept;

  const Panels& afterbody_panels() const { return aft_; }
  const std::vector<RimStation>& rim() const { return rim_; }
  const NewtonianSolver& solver() const { return *whole_; }
  /// x_N: the station of the front-panel edge along x_B (mean of the rim stations), m.
  double x_N_m() const { return x_N_; }

  /// The afterbody at alpha_S with the front panel's flow of alpha_N (beta 0; see the header),
  /// under the newtonian or reattachment `model` at `flow`: one ray per afterbody panel centroid
  /// toward the free stream (facing panels) and one back along the turned stream to the shoulder
  /// edge (the panels it moves into), sub-samples where a shadow edge crosses. Throws
  /// std::invalid_argument for the table model (it has no panel load).
  AfterbodyLoad load(double alpha_S_rad, double alpha_N_rad, const FlowCondition& flow, const AfterbodyModel& model) const;

  /// The front panel alone at alpha (heat_shield + shoulder of the whole-body solver), F/q and
  /// M/q about the nose in its own axes.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> front_load(double alpha_rad, const FlowCondition& flow) const;

  /// The whole capsule at alpha (front panel + afterbody model at alpha_S = alpha_N = alpha).
  Coefficients coefficients(double alpha_rad, const FlowCondition& flow, const AfterbodyModel& model,
                            const Reference& ref) const;
  /// The same with its parts (beta 0): parts[heat_shield] and parts[shoulder] the front panel's
  /// (the whole-body solver's, Newtonian), parts[afterbody] the afterbody model's load (the
  /// afterbody and base panels together, or the table's C_S at x_S; parts[base] empty), the total
  /// their sum; wetted_fraction is the free stream's wetted area over the whole area.
  AeroResult result(double alpha_rad, const FlowCondition& flow, const AfterbodyModel& model, const Reference& ref) const;

 private:
  std::unique_ptr<NewtonianSolver> whole_;
  Panels aft_;
  std::vector<RimStation> rim_;  ///< sorted by azimuth
  double x_N_ = 0.0;
  // One static Embree scene per part, each in the part's own frame: a ray of the afterbody's frame
  // is moved into the front panel's frame by the inverse relative pose instead of moving the
  // mesh (nothing is rebuilt per point). An afterbody panel whose plane supports the afterbody's
  // convex hull cannot be shadowed by the afterbody itself, so its rays meet only the front
  // panel's scene (for a convex afterbody, every panel).
  std::unique_ptr<geometry::RayScene> front_scene_, aft_scene_;
  std::vector<double> rim_azimuth_;      ///< of rim_, ascending
  std::vector<std::uint8_t> aft_self_;  ///< per afterbody panel: may be shadowed by the afterbody
  std::vector<double> aft_azimuth_;     ///< per afterbody panel: atan2(z, y) of its centroid
  /// The afterbody panels sharing an edge with panel i: [neighbour_begin_[i], neighbour_begin_[i + 1]).
  std::vector<std::uint32_t> neighbour_begin_, neighbours_;
  int band_subsamples_ = 4;             ///< K of the K x K sub-samples across a shadow edge
  double ray_offset_m_ = 0.0;
  /// Where a stream's ray ends: the plane of the shoulder edge through `point` normal to `axis`
  /// (the front panel's x_B), `closing` = -d . axis; the ray from o runs to (point - o) . axis / closing.
  struct EdgePlane {
    Eigen::Vector3d point, axis;
    double closing = 1.0;
  };
  /// The share of each panel `panels[k]` that the stream reaches and its centroid: one ray from the
  /// centroid, and K x K sub-sample rays where a shadow edge passes (the centroid result differs
  /// from an edge neighbour's among `panels`), so the load moves smoothly as an edge sweeps a panel.
  /// `dirs` toward the stream's source, one per panel or one for all; `planes` empty (rays without
  /// end) or one per panel. Counts the rays cast and the centroid rays blocked.
  struct Exposure {
    double fraction = 1.0;
    Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();
  };
  std::vector<Exposure> exposure(std::span<const std::uint32_t> panels, std::span<const Eigen::Vector3f> dirs,
                                 std::span<const Eigen::Vector3f> front_dirs, std::span<const EdgePlane> planes,
                                 std::size_t& rays, std::size_t& blocked) const;
  /// out[i] = 1 if the ray (body axes) from origins[i] hits the front panel along front_dirs[i]
  /// or the afterbody along dirs[i] (one element: the same for all) within tfar[i] (empty:
  /// unlimited); `panels[i]` selects the self test.
  void occluded(std::span<const Eigen::Vector3f> origins, std::span<const Eigen::Vector3f> dirs,
                std::span<const Eigen::Vector3f> front_dirs, std::span<const std::uint32_t> panels,
                std::span<std::uint8_t> out, std::span<const float> tfar = {}) const;
};

/// The turn angle and dynamic-pressure ratio a model gives at a flow (reattachment only).
struct ShearLayer {
  /// The turn of the shear layer. Given (turn_deg): measured from the free-stream direction that
  /// passes the edge. From the expansion: the Prandtl-Meyer turn measured from the rim's surface
  /// tangent, which lies pi/2 - psi_rim outward of the axis (psi_rim: the rim normal's angle to
  /// the axis); the load converts it station by station.
  double turn_rad = 0.0;
  bool from_surface_tangent = false;
  double eta = 0.0;
  double cp_stagnation = 2.0;
  double base_mach = 0.0;  ///< M_b of the expansion (0 when both were given)
};
ShearLayer shear_layer(const ReattachmentParams& p, const FlowCondition& flow);

// ---- the split-model experiment (Fig. 6.13) -------------------------------------------------

/// C_S and x_S over a grid of (alpha_S, alpha_N).
struct SplitTable {
  std::vector<double> alpha_S_rad, alpha_N_rad;
  std::vector<double> CS, xS_m;  ///< [iS * alpha_N.size() + iN]
  /// The afterbody's C_m about the reference point, [iS * alpha_N.size() + iN]: xi_S C_S and the
  /// moment of its axial force about a CG off the axis (not written: the table format has C_S, x_S).
  std::vector<double> Cm;
  double at(std::size_t iS, std::size_t iN) const { return CS[iS * alpha_N_rad.size() + iN]; }
  /// As an AfterbodyTable (for the table model and the tunnel).
  AfterbodyTable as_table() const;
  /// CSV `alpha_S_deg,alpha_N_deg,CS,xS_m` (the table model's 2-D format), written atomically.
  void write(const std::filesystem::path& path) const;
};
SplitTable split_table(const SplitBody& body, const std::vector<double>& alpha_S_rad, const std::vector<double>& alpha_N_rad,
                       const FlowCondition& flow, const AfterbodyModel& model, const Reference& ref);

/// One partial derivative of the split model at (alpha0, alpha0), per rad: the central difference
/// Richardson-extrapolated from steps h and h/2, its uncertainty, and the one-sided differences
/// (forward and backward, each Richardson-extrapolated from h and h/2), which tell a kink at
/// alpha_N = alpha_S from a smooth load.
///
/// The uncertainty is 5/3 of the largest difference between that value and the central differences
/// at h/4, h/2, h and 2h and the two one-sided values. The spread over 2h shows the truncation; the
/// one at h/4 the faceting noise of smaller steps (single panels entering or leaving a stream); the
/// one-sided values the odd part that central differences cannot see (a kink shows there first).
/// The factor makes it a bound on what one step halving moves the value: the value at h/2,
/// (4 D(h/4) - D(h/2))/3, lies within |D(h/4) - v| + |D(h/4) - D(h/2)|/3 <= (1 + 2/3) spread of the
/// value v at h.
struct SplitPartial {
  double value = 0.0;
  double error = 0.0;
  double forward = 0.0, backward = 0.0;
};
std::ostream& operator<<(std::ostream& os, const SplitPartial& p);

/// The split-model experiment at (alpha0, alpha0): the afterbody's load there and the partials of
/// its coefficients with respect to its own attitude alpha_S and the front panel's alpha_N.
struct SplitDerivatives {
  double alpha0_rad = 0.0;
  /// C_S and its action point at (alpha0, alpha0); when C_S0 = 0 (no force, no action point),
  /// x_S is the arm of the increment, dC_m,aft/dC_S along alpha_S.
  double CS0 = 0.0, xS_m = 0.0, xi_S = 0.0, x_N_m = 0.0, xi_N = 0.0;
  /// The afterbody's coefficients at (alpha0, alpha0): its own axes at alpha_S, moments about the
  /// reference point (the CG); C_m includes the moment of its axial force about an offset CG.
  Coefficients afterbody;
  SplitPartial CS_aS, CS_aN;  ///< C_S (= the afterbody's C_N): the report's C_S,aS and C_S,aN
  SplitPartial Cm_aS, Cm_aN;  ///< the afterbody's C_m about the CG (xi_S C_S and the axial-force moment)
  SplitPartial CL_aS, CL_aN;  ///< the afterbody's C_L (wind axes of the free stream)
  SplitPartial CA_aS, CA_aN;  ///< the afterbody's C_A (its own axes)
  double step_rad = 0.0;
};

/// Default step 0.5 deg, from the convergence measured on the calibrated Gemini at its 14-deg trim
/// (docs/dynamic_stability.md, "Convergence"; tests/aero/test_afterbody.cpp): over h = 1, 0.5,
/// 0.25, 0.125 deg the partials of C_S move by at most 4e-6 /rad and C_mq + C_malphadot by less
/// than 1e-6, every value within the uncertainty reported at its step of the finest; at 0.5 deg
/// that uncertainty is 1.1e-4 /rad on dC_S/dalpha_S and 2.5e-6 on the sum. A smaller step gains
/// nothing there and costs accuracy where single panels make the load steppy (a concave
/// afterbody's self-shadow: a step e costs e/(2h)); the tunnel's tables use the same spacing.
inline constexpr double kDefaultSplitStepRad = 0.5 * kDeg;
/// The smallest step: below it the float rays' rounding (1e-7 of C_S) would dominate the difference.
inline constexpr double kMinSplitStepRad = 0.01 * kDeg;
/// Throws InputError (of field "step_deg") for a step outside [0.01, 5] deg, and for a non-finite alpha0
/// (of field "alpha0_deg"). 17 loads (the centre and 4 steps each side on each axis).
SplitDerivatives split_derivatives(const SplitBody& body, double alpha0_rad, const FlowCondition& flow,
                                   const AfterbodyModel& model, const Reference& ref,
                                   double step_rad = kDefaultSplitStepRad);

}  // namespace capsule::aero
