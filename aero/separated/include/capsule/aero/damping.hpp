#pragma once
#include <string_view>
// The capsule's dynamic derivatives at one angle of attack (TR-651 sec. 6.4): the split-model
// experiment's partials of C_S, Ericsson's time-lag relations (6.30)-(6.31) for the afterbody,
// and the front panel's quasi-steady rotational damping (rate_derivatives.hpp); and the
// per-Mach damping table that the pitch-motion integrator reads (docs/dynamic_stability.md,
// "The damping table").
//
// Rates are non-dimensional with c/V (the report's convention, docs/notation.md); names ending
// in _cV carry it. Derivatives are per rad, moments about ref.point_B (the CG, also the
// rotation centre), reference area ref.area_m2 and length ref.length_m.
//
// Damping table file format: CSV with '#' header lines
//   # capsule damping table 1
//   # ref_area_m2 = S, ref_length_m = c, moment_ref_m = x y z
//   # afterbody = <to_string(model)>
//   # diameter_m = D (where D came from)      optional: the D of NASA's q D/(2V) convention
//   # description = free text
// then a header row
//   mach,alpha_trim_deg,CL_alpha_per_rad,Cm_alpha_per_rad,Cmq_cV,Cmalphadot_cV,Cmq_plus_Cmalphadot_cV
// and one row per Mach number, ascending. The last column is the sum of the two before it
// (written for readers; checked on reading).
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/dynamic_derivatives.hpp"
#include "capsule/aero/trim.hpp"

namespace capsule::aero {

/// The first line of the damping table's CSV: what marks a file as one.
inline constexpr std::string_view kDampingTableMagic = "# capsule damping table 1";

struct DampingOptions {
  /// The split-model difference step (split_derivatives: [0.01, 5] deg, else InputError of field "step_deg").
  double step_rad = kDefaultSplitStepRad;
  /// V_bar / V, the mean convective speed past the shoulder (> 0, else InputError of field "vbar_ratio").
  double vbar_ratio = 1.0;
};

/// The dynamic derivatives at alpha0 (beta 0), rates with c/V, per rad.
///
/// The totals (CL_alpha, Cm_alpha, Cmq_cV, Cmalphadot_cV) are the complete linearisation of the
/// split model under Ericsson's lumped lag: the front panel's own derivatives and rotational
/// damping plus lagged() applied to the afterbody's own C_m and C_L. This is the model the virtual
/// tunnel integrates in time, so the two agree. `ericsson` holds (6.30)-(6.31) as the report prints
/// them (C_S at the fixed arm xi_S), and `dropped` what those relations leave out.
struct DampingDerivatives {
  double alpha0_rad = 0.0;
  SplitDerivatives split;          ///< the partials at (alpha0, alpha0) and the arms
  EricssonDerivatives ericsson;    ///< (6.30)-(6.31) as printed: the afterbody's terms and their totals
  LaggedCoefficient afterbody_Cm;  ///< lagged() of the afterbody's C_m about the CG
  LaggedCoefficient afterbody_CL;  ///< lagged() of the afterbody's C_L
  double CLbar_alpha = 0.0;        ///< the front panel's own C_L_alpha (heat shield + shoulder)
  double Cmbar_alpha = 0.0;        ///< the front panel's own C_m_alpha about the CG
  double forebody_Cmq_cV = 0.0;    ///< heat shield + shoulder, quasi-steady (rate_derivatives)
  double CL_alpha = 0.0;           ///< CLbar_alpha + afterbody_CL.alpha
  double Cm_alpha = 0.0;           ///< Cmbar_alpha + afterbody_Cm.alpha
  double Cmq_cV = 0.0;             ///< afterbody_Cm.q_cV + forebody_Cmq_cV
  double Cmalphadot_cV = 0.0;      ///< afterbody_Cm.alphadot_cV (the afterbody's lag; the forebody has none)
  double Cmq_plus_Cmalphadot_cV() const { return Cmq_cV + Cmalphadot_cV; }
  /// The uncertainty of that sum from the split partials': |xi_S| err(C_m,aS) + (|xi_N| + V dt/c)
  /// err(C_m,aN) (the forebody's analytic term has none to speak of).
  double Cmq_plus_Cmalphadot_error_cV = 0.0;
  /// The complete values less (6.31)'s, and their parts: CL_alpha_CS0_sin_alpha0 = -C_S0 sin(alpha0)
  /// (the tilt of the afterbody's normal force); the *_axial terms, the afterbody's axial force
  /// (its lift -C_A sin(alpha) and its moment z_CG C_A / c about a CG off the axis, through
  /// lagged()); the rest is the motion of x_S with the attitudes.
  struct Dropped {
    double CL_alpha = 0.0, CL_alpha_CS0_sin_alpha0 = 0.0, Cm_alpha = 0.0, Cmq_cV = 0.0, Cmalphadot_cV = 0.0;
    double CL_alpha_axial = 0.0, Cm_alpha_axial = 0.0, Cmq_axial_cV = 0.0, Cmalphadot_axial_cV = 0.0;
  } dropped;
};
std::ostream& operator<<(std::ostream& os, const DampingDerivatives& d);

/// The derivatives of `body` (whose pivot must be c.ref.point_B) at alpha0 under the afterbody
/// `model` at c.flow: split_derivatives at opt.step_rad; the front panel's C_L_alpha and
/// C_m_alpha by central differences at h = kDefaultDerivativeStepRad and h/2 with Richardson
/// extrapolation; ericsson() and lagged() with opt.vbar_ratio (xi_S taken as 0 when the afterbody
/// carries no force, x_S being undefined); the forebody's C_m_q as the heat-shield and shoulder
/// parts of rate_derivatives at (alpha0, 0). Throws capsule::InputError of field "step_deg" or
/// "vbar_ratio".
DampingDerivatives damping_derivatives(const SplitBody& body, double alpha0_rad, const AeroCase& c,
                                       const AfterbodyModel& model, const DampingOptions& opt = {});

/// One Mach number of the damping table: the stable trim and the derivatives there.
struct DampingRow {
  double mach = 0.0;
  double alpha_trim_rad = 0.0;
  double CL_alpha = 0.0;        ///< per rad, the whole capsule (DampingDerivatives::CL_alpha)
  double Cm_alpha = 0.0;        ///< per rad, the whole capsule (DampingDerivatives::Cm_alpha)
  double Cmq_cV = 0.0;          ///< DampingDerivatives::Cmq_cV
  double Cmalphadot_cV = 0.0;   ///< DampingDerivatives::Cmalphadot_cV
  double Cmq_plus_Cmalphadot_cV() const { return Cmq_cV + Cmalphadot_cV; }
};
std::ostream& operator<<(std::ostream& os, const DampingRow& r);

class DampingTable {
 public:
  /// Throws capsule::InputError unless there is at least one row, every Mach is finite and > 1
  /// and the Mach numbers ascend strictly, and every other field is finite. `ref` is the
  /// reference the coefficients belong to (written to the file; write() needs it positive),
  /// `afterbody` the model's to_string() (free text; may be empty).
  explicit DampingTable(std::vector<DampingRow> rows, Reference ref = {}, std::string afterbody = {});

  const std::vector<DampingRow>& rows() const { return rows_; }
  const Reference& reference() const { return ref_; }
  const std::string& afterbody() const { return afterbody_; }
  std::string description;  ///< one line of free text for the file
  /// The D of NASA's rate convention for readers converting the c/V derivatives (x_2VD = x_cV
  /// 2 c^2 / D^2, cmq_2VD_from_cV) and where it came from; empty when the file has no such line.
  std::optional<double> diameter_m;
  std::string diameter_source;

  /// Every field linear in Mach between the two rows that bracket `mach`; outside the table the
  /// end row is held (and `*clamped`, if given, set true; false otherwise). The returned row's
  /// `mach` is the query clamped to the table's range. Throws capsule::InputError for a
  /// non-finite Mach.
  DampingRow at(double mach, bool* clamped = nullptr) const;

  /// Writes the documented CSV, 17 significant digits (temporary file, then rename). Throws
  /// capsule::InputError naming the file, also when the reference area or length is not positive.
  void write(const std::filesystem::path& path) const;
  /// Reads it back. Throws capsule::InputError naming the file (and the line) for a missing or
  /// bad file: no '# capsule damping table 1' line, no or a bad reference line, a header row
  /// other than the documented one, a field that is not a finite number, a Mach not above 1 or
  /// not above the previous row's, a sum column that is not the sum, no data rows.
  static DampingTable read(const std::filesystem::path& path);

 private:
  std::vector<DampingRow> rows_;
  std::vector<double> mach_;  ///< the rows' Mach numbers, the axis at() brackets
  Reference ref_;
  std::string afterbody_;
};

/// One row per Mach number (finite, > 1, strictly ascending, else InputError of field
/// "table_mach"): at c.flow with its Mach set to it (gamma and the Cp_max law kept), the stable
/// trim of the capsule under `model` nearest alpha = 0 in 0..40 deg (find_model_trim; none is an
/// InputError of field "table_mach" and the Mach), and damping_derivatives there. The split body is
/// built once (Mach only scales the pressures). The table carries c.ref and to_string(model).
DampingTable build_damping_table(const SplitBody& body, const AeroCase& c, const AfterbodyModel& model,
                                 const std::vector<double>& mach, const DampingOptions& opt = {});

}  // namespace capsule::aero
