// capsule.flight: the atmospheres (vectorised over numpy altitudes), the deorbit and the coast
// (TR-651 ch. 3-4), the entry by Chapman's equations (without and with the Earth's rotation) and
// by the point mass (ch. 5), and the pitching motion along the entry, linear and nonlinear, free
// and controlled, with its analysis (sec. 6.3). The same library calls as `capsule atmosphere`,
// `deorbit`, `coast`, `entry` and `pitch`; the results carry the keys of their --json and the
// histories the columns of their --csv.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "capsule/aero/cases.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/angles.hpp"
#include "capsule/common/error.hpp"
#include "capsule/dynamics/aero_tables.hpp"
#include "capsule/dynamics/atmosphere.hpp"
#include "capsule/dynamics/chapman.hpp"
#include "capsule/dynamics/orbit.hpp"
#include "capsule/dynamics/pitch_scenario.hpp"
#include "capsule/dynamics/point_mass.hpp"
#include "capsule/studies/entry.hpp"
#include "capsule/studies/flight_json.hpp"
#include "capsule/studies/flight_outputs.hpp"
#include "capsule/studies/json.hpp"
#include "capsule/studies/pitch.hpp"

namespace capsule::python {
namespace {

using namespace capsule::dynamics;
using json = nlohmann::json;
using studies::number_or_null;
constexpr double km = 1e3;


// Columns of a history, each a vector adopted by numpy at the end.
struct Table {
  std::vector<std::string> keys;
  std::vector<std::vector<double>> columns;
  explicit Table(std::vector<std::string> k) : keys(std::move(k)), columns(keys.size()) {}
  void add(std::initializer_list<double> row) {
    std::size_t i = 0;
    for (double x : row) columns[i++].push_back(x);
  }
  /// A row given as a JSON object with (at least) the table's keys.
  void add_row(const json& row) {
    for (std::size_t i = 0; i < keys.size(); ++i) columns[i].push_back(row.at(keys[i]).get<double>());
  }
  py::object results(const std::string& title) {
    const py::ssize_t n = columns.empty() ? 0 : static_cast<py::ssize_t>(columns.front().size());
    py::dict d;
    for (std::size_t i = 0; i < keys.size(); ++i) d[py::str(keys[i])] = adopt(std::move(columns[i]));
    return results_object(d, py::dict(), title, {n});
  }
};

void check_finite(double x, const char* field) {
  if (!std::isfinite(x)) throw InputError(field, "must be finite, got " + number_text(x));
}

// ---- the mission orbit and the burn (the program's OrbitArgs, keyword for flag) --------------

struct OrbitKw {
  std::optional<double> apogee_altitude_m, perigee_altitude_m, orbit_altitude_m;
  double dv_m_s = aero::GeminiCase::deorbit_dv_m_s;
  std::optional<double> phi_deg;
  double inclination_deg = 30.0;

  ReferenceOrbit orbit() const {
    return studies::mission_orbit(apogee_altitude_m, perigee_altitude_m, orbit_altitude_m,
                                  {"orbit_altitude_m", "apogee_altitude_m", "perigee_altitude_m"});
  }
  double inclination_rad() const {
    if (!(std::isfinite(inclination_deg) && std::abs(inclination_deg) <= 180.0))
      throw InputError("inclination_deg", "must lie in [-180, 180], got " + number_text(inclination_deg));
    return inclination_deg * kDeg;
  }
  /// phi as given or phi*; empty when no phi* exists and none is given (studies::retro_burn).
  std::optional<RetroBurn> burn(const ReferenceOrbit& o) const {
    if (!(std::isfinite(dv_m_s) && dv_m_s > 0))
      throw InputError("dv_m_s", "the retro increment must be a positive speed, got " + number_text(dv_m_s));
    return studies::retro_burn(o, dv_m_s, phi_deg ? std::optional<double>(*phi_deg * kDeg) : std::optional<double>());
  }
  std::string not_reaching(const ReferenceOrbit& o) const { return studies::not_reaching_text(o, dv_m_s); }
};

OrbitKw orbit_kw(std::optional<double> apogee, std::optional<double> perigee, std::optional<double> altitude, double dv,
                 std::optional<double> phi, double inclination) {
  return OrbitKw{apogee, perigee, altitude, dv, phi, inclination};
}

std::vector<double> altitudes_of(py::handle obj, const char* field) {
  std::vector<double> h = as_vector(obj, field);
  for (double x : h) {
    check_finite(x, field);
    if (x < 0) throw InputError(field, "altitude " + number_text(x) + " m is below the ground");
  }
  return h;
}

// ---- atmosphere ------------------------------------------------------------------------------

struct PyAtmosphere {
  std::shared_ptr<const Atmosphere> atm;
};

PyAtmosphere make_py_atmosphere(const std::string& model, std::optional<double> rho0, std::optional<double> scale_height) {
  PyAtmosphere a;
  if (rho0 || scale_height) {
    if (model != "exponential")
      throw InputError("rho0_kg_m3", "rho0_kg_m3 and scale_height_m set the exponential model only, not " + model);
    const double r = rho0.value_or(ExponentialAtmosphere::kReportRho0_kg_m3);
    const double s = scale_height.value_or(ExponentialAtmosphere::kReportScaleHeight_m);
    if (!(std::isfinite(r) && r > 0)) throw InputError("rho0_kg_m3", "must be a positive density, got " + number_text(r));
    if (!(std::isfinite(s) && s > 0)) throw InputError("scale_height_m", "must be a positive length, got " + number_text(s));
    a.atm = std::make_shared<ExponentialAtmosphere>(r, s);
    return a;
  }
  a.atm = std::shared_ptr<const Atmosphere>(make_atmosphere(model, "model"));
  return a;
}

std::vector<py::ssize_t> shape_of(const py::array& a) {
  std::vector<py::ssize_t> s;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s.push_back(a.shape(d));
  return s;
}

py::array_t<double> new_array(const std::vector<py::ssize_t>& shape, const std::vector<double>& v) {
  py::array_t<double> a{std::vector<py::ssize_t>(shape)};
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::object atmosphere_density(const PyAtmosphere& a, py::handle altitude_m) {
  const auto h = as_doubles(altitude_m, "altitude_m");
  std::vector<double> hv(h.data(), h.data() + h.size()), rho(hv.size());
  for (double x : hv) check_finite(x, "altitude_m");
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < hv.size(); ++i) rho[i] = a.atm->density_kg_m3(hv[i]);
  }
  if (h.ndim() == 0) return py::float_(rho.front());
  return new_array(shape_of(h), rho);
}

py::object atmosphere_state(const PyAtmosphere& a, py::handle altitude_m) {
  const auto h = as_doubles(altitude_m, "altitude_m");
  const std::vector<double> hv(h.data(), h.data() + h.size());
  for (double x : hv) {
    check_finite(x, "altitude_m");
    if (x > a.atm->ceiling_m())
      throw InputError("altitude_m", fmt::format("{:g} km is above the {} model's ceiling of {:g} km", x / km,
                                                 a.atm->name(), a.atm->ceiling_m() / km));
  }
  std::vector<double> T(hv.size()), p(hv.size()), rho(hv.size()), c(hv.size()), mu(hv.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < hv.size(); ++i) {
      const AtmosphereState s = a.atm->state(hv[i]);
      T[i] = s.temperature_K;
      p[i] = s.pressure_Pa;
      rho[i] = s.density_kg_m3;
      c[i] = s.speed_of_sound_m_s;
      mu[i] = s.dynamic_viscosity_Pa_s;
    }
  }
  const auto shape = shape_of(h);
  py::dict d;
  d["altitude_m"] = new_array(shape, hv);
  d["T_K"] = new_array(shape, T);
  d["p_Pa"] = new_array(shape, p);
  d["rho_kg_m3"] = new_array(shape, rho);
  d["a_mps"] = new_array(shape, c);
  d["mu_Pa_s"] = new_array(shape, mu);
  return results_object(d, py::dict(), a.atm->name() + " atmosphere", shape);
}

// ---- deorbit and coast -------------------------------------------------------------------------

py::object deorbit(const OrbitKw& a, py::handle altitudes_m) {
  const ReferenceOrbit o = a.orbit();
  const auto phi_opt = optimal_phi_rad(o, a.dv_m_s);
  const auto phi_lim = phi_limit_rad(o, a.dv_m_s);
  const auto burn = a.burn(o);
  const auto alts = altitudes_of(altitudes_m, "altitudes_m");
  EulerHillArrival eh;
  if (burn) eh = euler_hill_arrival(o, *burn);

  std::optional<KeplerArc> arc;
  if (burn) arc = kepler_after_burn(o, *burn);
  return from_json(studies::deorbit_json(o, a.dv_m_s, phi_opt, phi_lim, burn, eh, arc, alts));
}

py::object coast(const OrbitKw& a, py::handle altitudes_m) {
  const ReferenceOrbit o = a.orbit();
  const auto burn = a.burn(o);
  if (!burn) throw InputError("dv_m_s", a.not_reaching(o));
  const KeplerArc arc = kepler_after_burn(o, *burn);
  const double inc = a.inclination_rad();
  std::vector<double> alts;
  if (altitudes_m.is_none()) {
    // The program's default list: the burn height (to 6 digits, as it prints it), 120 ... 80, 0 km.
    alts = {std::stod(fmt::format("{:.6g}", o.height_m / km)) * km, 120e3, 110e3, 100e3, 90e3, 80e3, 0.0};
  } else {
    alts = altitudes_of(altitudes_m, "altitudes_m");
  }
  Table rows(studies::coast_row_keys());
  for (double h : alts) {
    const auto row = studies::coast_row_json(arc, h, inc);
    if (!row) throw InputError("altitudes_m", studies::coast_not_passing_text(arc, h));
    rows.add_row(*row);
  }
  const auto j2 = j2_corrected_initial_state(arc, inc);
  // The program's JSON, with the rows as columns.
  py::dict d = from_json(studies::coast_json(*burn, arc, json::array(), j2));
  d["rows"] = rows.results("Kepler coast");
  return d;
}

// Defines `name` (deorbit, coast): the mission orbit and the burn as keywords (OrbitKw's, in its
// order), then altitudes_m (default `altitudes_default`), given to `query`.
template <typename Default>
void def_orbit_query(py::module_& f, const char* name, py::object (*query)(const OrbitKw&, py::handle),
                     Default altitudes_default, const char* doc) {
  f.def(
      name,
      [query](std::optional<double> apogee, std::optional<double> perigee, std::optional<double> altitude, double dv,
              std::optional<double> phi, double inclination, py::handle altitudes_m) {
        return query(orbit_kw(apogee, perigee, altitude, dv, phi, inclination), altitudes_m);
      },
      py::kw_only(), py::arg("apogee_altitude_m") = py::none(), py::arg("perigee_altitude_m") = py::none(),
      py::arg("orbit_altitude_m") = py::none(), py::arg("dv_m_s") = aero::GeminiCase::deorbit_dv_m_s,
      py::arg("phi_deg") = py::none(), py::arg("inclination_deg") = 30.0, py::arg("altitudes_m") = altitudes_default,
      doc);
}

py::object two_burn_of(const OrbitKw& a, double impulse_Ns, double mass_kg, double propellant_kg) {
  TwoBurnInput in;
  if (a.apogee_altitude_m || a.perigee_altitude_m)
    throw InputError("apogee_altitude_m", "the two burns start from a circular orbit: give orbit_altitude_m");
  in.height_m = a.orbit_altitude_m.value_or(in.height_m);  // default: the report's 273.91 km
  check_finite(impulse_Ns, "impulse_Ns");
  check_finite(mass_kg, "mass_kg");
  check_finite(propellant_kg, "propellant_kg");
  in.total_impulse_Ns = impulse_Ns;
  in.capsule_mass_kg = mass_kg;
  in.propellant_kg = propellant_kg;
  in.single_burn_dv_m_s = a.dv_m_s;
  const ReferenceOrbit o = circular_orbit(in.height_m);
  const auto burn = a.burn(o);
  if (!burn) throw InputError("dv_m_s", a.not_reaching(o) + "; the single-burn arc does not exist");
  in.single_burn_phi_rad = burn->phi_rad;
  const TwoBurnResult r = two_burn(in);
  return from_json(studies::two_burn_json(r));
}

// ---- entry -------------------------------------------------------------------------------------

std::string path_text(py::handle obj) { return py::str(py::module_::import("os").attr("fspath")(obj)); }

py::object history_results(std::vector<studies::EntryHistoryRow> rows) {
  // The columns of `capsule entry --csv`, in its units (studies::entry_history_csv).
  Table t({"t_s", "H_km", "V_mps", "gamma_deg", "q_Pa", "decel_g", "Re_per_m", "q_s_kcal_m2s", "T_ws_K", "range_km",
           "Q_over_k2S_kcal_m2"});
  for (const auto& r : rows)
    t.add({r.t_s, r.H_m / km, r.V_m_s, r.gamma_rad / kDeg, r.q_Pa, r.decel_m_s2 / kStandardGravity_m_s2, r.Re_per_m,
           r.qs_W_m2 / kJoulePerKcal, r.Tws_K, r.range_m / km, r.Q_J_m2 / kJoulePerKcal});
  return t.results("entry history");
}

// The keywords' entry (studies::fly_entry; its fields are these keywords). The orbit keywords
// are checked here, as deorbit's and coast's.
py::object entry(const OrbitKw& orbit, studies::EntryScenario s) {
  s.orbit = orbit.orbit();
  s.inclination_rad = orbit.inclination_rad();
  s.dv_m_s = orbit.dv_m_s;
  if (orbit.phi_deg) s.phi_rad = *orbit.phi_deg * kDeg;
  studies::EntryRun run;
  {
    py::gil_scoped_release release;
    run = studies::fly_entry(s);
  }
  py::dict d = from_json(run.json);
  d["history"] = history_results(std::move(run.rows));
  return d;
}

// ---- pitch -------------------------------------------------------------------------------------

// The keywords' pitch run (studies::fly_pitch; its fields are these keywords), with the GIL
// released around it (it touches no Python object).
py::object pitch(const studies::PitchScenario& scenario) {
  studies::PitchRun flown;
  {
    py::gil_scoped_release release;
    flown = studies::fly_pitch(scenario);
  }
  const PitchRun& run = flown.run;
  const PitchAnalysis& an = flown.analysis;
  if (!flown.clamps.empty()) {
    std::string w = "tables: ";
    for (const std::string& c : flown.clamps) w += c + "; ";
    py::module_::import("warnings").attr("warn")(w + "clamped");
  }
  py::dict d = from_json(flown.json);

  // The time history: the columns of `capsule pitch --csv` (dynamics::pitch_history_csv), in its units.
  Table h({"t_s", "altitude_km", "V_m_s", "q_Pa", "rho_kg_m3", "mach", "alpha_deg", "alpha_trim_deg", "delta_alpha_deg",
           "alpha_dot_deg_s", "pitch_rate_deg_s", "omega_n_rad_s", "zeta", "control_torque_Nm", "bank_deg"});
  for (const PitchSample& s : run.history)
    h.add({s.time_s, s.altitude_m / 1e3, s.speed_m_s, s.dynamic_pressure_Pa, s.density_kg_m3, s.mach, s.alpha_rad / kDeg,
           s.alpha_trim_rad / kDeg, s.delta_alpha_rad / kDeg, s.alpha_dot_rad_s / kDeg, s.pitch_rate_rad_s / kDeg,
           s.omega_n_rad_s, s.zeta, s.control_torque_Nm, std::remainder(s.bank_rad, 2 * kPi) / kDeg});
  d["history"] = h.results("pitch history");
  // The analysis behind the summary: every extremum, the envelope of half-swings, the slowly-varying envelope.
  Table ex({"t_s", "alpha_deg", "delta_alpha_deg", "max"});
  for (const Extremum& e : an.extrema) ex.add({e.time_s, e.alpha_rad / kDeg, e.delta_alpha_rad / kDeg, e.maximum ? 1.0 : 0.0});
  d["extrema"] = ex.results("pitch extrema");
  Table env({"t_s", "amplitude_deg"});
  for (const AmplitudePoint& p : an.envelope) env.add({p.time_s, p.amplitude_rad / kDeg});
  d["envelope"] = env.results("amplitude envelope");
  Table sv({"t_s", "amplitude_deg"});
  for (const AmplitudePoint& p : an.slowly_varying) sv.add({p.time_s, p.amplitude_rad / kDeg});
  d["slowly_varying"] = sv.results("slowly-varying envelope");
  return d;
}

}  // namespace

void bind_flight(py::module_& m) {
  py::module_ f = make_area(
      m, "flight",
      "Flight dynamics of the capsule (TR-651 ch. 3-6, docs/flight.md, docs/pitch.md): atmospheres, the deorbit and "
      "the coast, the entry by Chapman's equations and by the point mass, and the pitching motion along the entry. "
      "SI keywords; the results carry the keys of the program's --json and the histories its --csv columns.");

  py::class_<PyAtmosphere>(f, "Atmosphere", R"doc(An atmosphere model against geometric altitude (m).

Atmosphere(model="us76"): the U.S. Standard Atmosphere 1976 (0-1000 km, from -5 km), or
"exponential", the report's rho0 exp(-h/H) (rho0 = 1.3906 kg/m^3, H = 7163 m; give
rho0_kg_m3 and scale_height_m to change them). Every query takes a number or an array of
altitudes and keeps its shape.)doc")
      .def(py::init(&make_py_atmosphere), py::arg("model") = "us76", py::kw_only(), py::arg("rho0_kg_m3") = py::none(),
           py::arg("scale_height_m") = py::none())
      .def("density_kg_m3", &atmosphere_density, py::arg("altitude_m"),
           "Density at each altitude, kg/m^3 (0 above the ceiling; a float for a number).")
      .def("state", &atmosphere_state, py::arg("altitude_m"),
           "The state at each altitude: a mapping with the keys of `capsule atmosphere --json` (altitude_m, T_K, p_Pa, "
           "rho_kg_m3, a_mps, mu_Pa_s), arrays of the altitudes' shape. InputError above the ceiling.")
      .def("__call__", &atmosphere_state, py::arg("altitude_m"), "The same as state(altitude_m).")
      .def_property_readonly("name", [](const PyAtmosphere& a) { return a.atm->name(); }, "The model's name (us76 or exponential).")
      .def_property_readonly("ceiling_m", [](const PyAtmosphere& a) { return a.atm->ceiling_m(); }, "The highest altitude the model covers, m.")
      .def("__repr__", [](const PyAtmosphere& a) {
        std::string s = "<capsule.flight.Atmosphere " + a.atm->name();
        if (const auto* e = dynamic_cast<const ExponentialAtmosphere*>(a.atm.get()))
          s += fmt::format(": rho0 {:g} kg/m^3, scale height {:g} m", e->rho0_kg_m3(), e->scale_height_m());
        return s + fmt::format(", ceiling {:g} km>", a.atm->ceiling_m() / km);
      });

  f.def(
      "atmosphere",
      [](py::handle altitude_m, const std::string& model) {
        return atmosphere_state(make_py_atmosphere(model, std::nullopt, std::nullopt), altitude_m);
      },
      py::arg("altitude_m"), py::arg("model") = "us76",
      "The atmosphere's state at the altitudes (m): `capsule atmosphere --model MODEL --json`'s rows as arrays "
      "(altitude_m, T_K, p_Pa, rho_kg_m3, a_mps, mu_Pa_s).");
  f.def("sutherland_viscosity_Pa_s", &sutherland_viscosity_Pa_s, py::arg("temperature_K"),
        "Sutherland's law of the standard: 1.458e-6 T^1.5 / (T + 110.4), Pa s.");

  def_orbit_query(
      f, "deorbit", &deorbit, std::vector<double>{120e3, 90e3},
      "The Euler-Hill deorbit checked against Kepler (TR-651 ch. 3): a dict with the keys of `capsule deorbit --json` "
      "(orbit, dv_mps, k_nH_over_dV, dv_min_mps, phi_opt_deg, phi_limit_deg, phi_deg, reaches_ground, nT_rad, T_min, "
      "yT_km, range_km, ..., kepler with t_to_altitude_min keyed by km). The mission orbit: Gemini XII unless "
      "apogee_altitude_m and perigee_altitude_m, or orbit_altitude_m (circular), are given; phi_deg defaults to phi*.");
  def_orbit_query(
      f, "coast", &coast, py::none(),
      "The Kepler coast after the burn (TR-651 sec. 4.1), as `capsule coast --json`: {'phi_deg', 'e', 'rows', "
      "'j2_correction'}; rows maps H_km, V_kmps, Vc_kmps, w_kmps, V_over_Vc, Vrel_kmps, Vrel_over_Vc, gamma_deg, "
      "gamma_rel_deg, Hdot_mps, t_min, range_km to arrays over altitudes_m (default: the burn, 120, 110, 100, 90, "
      "80 and 0 km).");
  f.def(
      "two_burn",
      [](std::optional<double> altitude, double dv, std::optional<double> phi, double impulse, double mass,
         double propellant) {
        return two_burn_of(orbit_kw(std::nullopt, std::nullopt, altitude, dv, phi, 30.0), impulse, mass, propellant);
      },
      py::kw_only(), py::arg("orbit_altitude_m") = py::none(), py::arg("dv_m_s") = aero::GeminiCase::deorbit_dv_m_s,
      py::arg("phi_deg") = py::none(), py::arg("impulse_Ns") = dynamics::TwoBurnInput{}.total_impulse_Ns,
      py::arg("mass_kg") = dynamics::TwoBurnInput{}.capsule_mass_kg, py::arg("propellant_kg") = dynamics::TwoBurnInput{}.propellant_kg,
      "The retro impulse split in two burns (TR-651 sec. 4.1b), from a circular orbit (default 273.91 km): the keys "
      "of `capsule coast --two-burn --json`.");

  f.def(
      "entry",
      [](const std::string& model, std::optional<double> apogee, std::optional<double> perigee,
         std::optional<double> altitude, double dv, std::optional<double> phi, double inclination, double ld,
         double bc, double entry_altitude_m, double end_altitude_m, std::optional<double> u_bar,
         std::optional<double> gamma_deg, const std::string& junction, const std::string& atmosphere,
         const std::string& heating, double nose_radius_m, double emissivity, double bank_deg, py::object aero_table,
         double mass_kg) {
        studies::EntryScenario a;
        a.model = model;
        a.ld = ld;
        a.ballistic_coefficient_m2_kg = bc;
        a.entry_altitude_m = entry_altitude_m;
        a.end_altitude_m = end_altitude_m;
        a.u_bar = u_bar;
        a.gamma_deg = gamma_deg;
        a.junction = junction;
        a.atmosphere = atmosphere;
        a.heating = heating;
        a.nose_radius_m = nose_radius_m;
        a.emissivity = emissivity;
        a.bank_deg = bank_deg;
        a.mass_kg = mass_kg;
        std::optional<aero::AeroTable> read;
        if (!aero_table.is_none()) {
          if (py::isinstance<aero::AeroTable>(aero_table)) {
            a.aero_table = &aero_table.cast<const aero::AeroTable&>();
          } else {
            a.aero_table_file = path_text(aero_table);
            {
              py::gil_scoped_release release;
              read = aero::AeroTable::read(*a.aero_table_file);
            }
            a.aero_table = &*read;
          }
        }
        return entry(orbit_kw(apogee, perigee, altitude, dv, phi, inclination), a);
      },
      py::arg("model") = "chapman", py::kw_only(), py::arg("apogee_altitude_m") = py::none(),
      py::arg("perigee_altitude_m") = py::none(), py::arg("orbit_altitude_m") = py::none(),
      py::arg("dv_m_s") = aero::GeminiCase::deorbit_dv_m_s, py::arg("phi_deg") = py::none(),
      py::arg("inclination_deg") = 30.0, py::arg("ld") = 0.19, py::arg("ballistic_coefficient_m2_kg") = 1.46045e-3,
      py::arg("entry_altitude_m") = 90e3, py::arg("end_altitude_m") = 15e3, py::arg("u_bar") = py::none(),
      py::arg("gamma_deg") = py::none(), py::arg("junction") = "u-offset", py::arg("atmosphere") = "exponential",
      py::arg("heating") = "chapman", py::arg("nose_radius_m") = 3.658, py::arg("emissivity") = 0.8,
      py::arg("bank_deg") = 0.0, py::arg("aero_table") = py::none(), py::arg("mass_kg") = aero::GeminiCase::mass_kg,
      R"doc(The atmospheric entry (TR-651 ch. 5), as `capsule entry --json`.

model: "chapman" (5.12)-(5.13), "chapman-rotating" (5.30)-(5.32, with the Earth's rotation) or
"point-mass" (the planar point mass over the rotating Earth; atmosphere "exponential" or "us76",
heating "chapman" or "sutton-graves", a constant bank_deg, and aero_table: an AeroTable or a
table file whose trimmed B and L/D per Mach replace ld and ballistic_coefficient_m2_kg, with
mass_kg). The entry point comes from the deorbit and coast of the orbit keywords unless u_bar
and gamma_deg give it.

Returns a dict with the keys of the JSON (t_90_15_min, range_90_15_km, max_q_Pa, h_max_q_km,
max_decel_g, max_heat_flux_W_m2, heat_load_J_m2, ...) and "history": a mapping with the
columns of `capsule entry --csv` (t_s, H_km, V_mps, gamma_deg, q_Pa, decel_g, Re_per_m,
q_s_kcal_m2s, T_ws_K, range_km, Q_over_k2S_kcal_m2).)doc");

  f.def(
      "pitch",
      [](const std::string& model, const std::string& scenario, const std::string& derivatives,
         std::optional<double> damping_bracket, std::optional<double> cm_alpha, std::optional<double> cl_alpha,
         std::optional<double> cmq_sum, std::optional<double> cmq_sum_2VD, std::optional<double> diameter_m,
         std::optional<double> alpha_trim_deg, const std::string& control, double control_period_s, double moment_arm_m,
         double isp_s, double amplitude0_deg, py::object tables, const std::string& afterbody, double ld,
         double roll_start_s, double roll_rate_deg_s, double bc, double mass_kg, std::optional<double> Iy,
         double entry_altitude_m, double end_altitude_m, double inclination_deg, const std::string& atmosphere,
         double output_interval_s, double max_time_s, double fit_window_s) {
        studies::PitchScenario a;
        a.model = model;
        a.scenario = scenario;
        a.derivatives = derivatives;
        a.damping_bracket = damping_bracket;
        a.cm_alpha = cm_alpha;
        a.cl_alpha = cl_alpha;
        a.cmq_sum = cmq_sum;
        a.cmq_sum_2VD = cmq_sum_2VD;
        a.diameter_m = diameter_m;
        a.diameter_source = "diameter_m";
        a.alpha_trim_deg = alpha_trim_deg;
        a.control = control;
        a.control_period_s = control_period_s;
        a.moment_arm_m = moment_arm_m;
        a.isp_s = isp_s;
        a.amplitude0_deg = amplitude0_deg;
        if (!tables.is_none()) a.tables = path_text(tables);
        a.afterbody = afterbody;
        a.ld = ld;
        a.roll_start_s = roll_start_s;
        a.roll_rate_deg_s = roll_rate_deg_s;
        a.ballistic_coefficient_m2_kg = bc;
        a.mass_kg = mass_kg;
        a.Iy_kg_m2 = Iy;
        a.entry_altitude_m = entry_altitude_m;
        a.end_altitude_m = end_altitude_m;
        a.inclination_deg = inclination_deg;
        a.atmosphere = atmosphere;
        a.options.output_interval_s = output_interval_s;
        a.options.max_time_s = max_time_s;
        a.fit_window_s = fit_window_s;
        return pitch(a);
      },
      py::arg("model") = "linear", py::kw_only(), py::arg("scenario") = "gemini-xii", py::arg("derivatives") = "report",
      py::arg("damping_bracket") = py::none(), py::arg("cm_alpha") = py::none(), py::arg("cl_alpha") = py::none(),
      py::arg("cmq_plus_cmalphadot") = py::none(), py::arg("cmq_plus_cmalphadot_2VD") = py::none(),
      py::arg("diameter_m") = py::none(), py::arg("alpha_trim_deg") = py::none(), py::arg("control") = "none",
      py::arg("control_period_s") = 0.01, py::arg("moment_arm_m") = 0.0, py::arg("isp_s") = 0.0,
      py::arg("amplitude0_deg") = 10.0, py::arg("tables") = py::none(), py::arg("afterbody") = "newtonian",
      py::arg("ld") = 0.19, py::arg("roll_start_s") = 170.0, py::arg("roll_rate_deg_s") = 15.0,
      py::arg("ballistic_coefficient_m2_kg") = 1.46045e-3, py::arg("mass_kg") = aero::GeminiCase::mass_kg,
      py::arg("Iy_kg_m2") = py::none(), py::arg("entry_altitude_m") = 90e3, py::arg("end_altitude_m") = 15e3,
      py::arg("inclination_deg") = 30.0, py::arg("atmosphere") = "us76", py::arg("output_interval_s") = 0.02,
      py::arg("max_time_s") = 3600.0, py::arg("fit_window_s") = 80.0,
      R"doc(The pitching motion along the Gemini XII entry (TR-651 sec. 6.3), as `capsule pitch --json`.

model "linear" ((6.7)-(6.9) about trim, along the point mass's path; derivatives "report"
(C_m_alpha -0.2, C_L_alpha -1.4, bracket -2, trim 13 deg, or the ones given) or "computed")
or "nonlinear" ((6.3) with the point mass). control: "none", "pd:K0:K1" or
"rate-deadband:DEG_S:TORQUE_NM". tables: a folder with aero_table.csv and damping_table.csv;
default: built in process from the gemini preset (Newtonian statics, damping under afterbody).

Returns a dict with the keys of the JSON (max_q_Pa, t_max_q_s, omega_n_at_max_q_rad_s,
zeta_at_max_q, alpha_amplitude_deg, equivalent_zeta_after_max_q, peaks_after_max_q, divergent,
thruster_angular_impulse_Nms, propellant_kg, final, ...), and "history" (the columns of
`capsule pitch --csv`), "extrema" (t_s, alpha_deg, delta_alpha_deg, max: 1 for a maximum),
"envelope" and "slowly_varying" (t_s, amplitude_deg).)doc");
}

}  // namespace capsule::python
