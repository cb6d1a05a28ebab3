#pragma once
// Shared pieces of the `capsule` program: the exit-code contract of DESIGN.md, the shape
// and resolution flags every shape-taking command has, and small output helpers.
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "capsule/aero/cases.hpp"
#include "capsule/aero/coefficients.hpp"
#include "capsule/aero/solver.hpp"
#include "capsule/geometry/mesh.hpp"
#include "capsule/geometry/shapes.hpp"
#include "capsule/studies/case.hpp"

namespace capsule::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInvalidInput = 3;

/// A flag combination that makes no sense (exit 2), found after CLI11 has parsed.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

/// The `--PARAM VALUE` flags of every shape preset and the resolution flags.
struct ShapeOptions {
  std::map<std::string, std::optional<double>> values;  ///< by parameter name
  std::optional<int> segments;
  std::optional<double> max_edge_m;

  /// Registers --<param> for every preset parameter, --segments and --max-edge on `cmd`.
  void add_to(CLI::App& cmd);
  /// The given parameters, checked against `preset` (a parameter the preset does not have
  /// is a usage error naming the flag and the preset's parameters).
  geometry::ShapeValues overrides_for(const std::string& preset) const;
  geometry::Resolution resolution() const;
};

/// The inputs of every aerodynamic command: a mesh file or --shape (with its parameters and
/// resolution), --case, the flow (--mach, --gamma, --cp-max), the reference quantities
/// (--ref-area, --ref-length, --cg) and the laws (--shadow, --leeward). A --case fills the
/// reference quantities and the flow; flags given explicitly override it.
struct AeroOptions {
  std::string mesh_file;
  std::string shape;
  std::string units = "m";
  ShapeOptions shape_options;
  std::string case_name;
  std::optional<double> mach;
  std::optional<double> gamma;
  std::optional<std::string> cp_max;
  std::optional<std::string> cg;  ///< "X,Y,Z" in metres, body axes
  std::optional<double> ref_area_m2;
  std::optional<double> ref_length_m;
  std::string shadow = "centroid";
  std::string leeward = "zero";
  bool mach_required = true;
  /// False for commands that need no --ref-area/--ref-length (render): aero_case() then
  /// leaves the reference area and length at 0 and checks only the moment point.
  bool reference_required = true;

  void add_to(CLI::App& cmd);

  /// The mesh: read (with --units) or generated; exactly one of a file and --shape.
  geometry::Mesh mesh() const;
  /// Human-readable name of the body: the file name or the shape.
  std::string body_name() const;
  /// Flow, pressure model and reference, validated (InputError naming the flag otherwise).
  aero::AeroCase aero_case() const;
  aero::ShadowOptions shadow_options() const;
  /// True if neither --cg nor a --case gave a moment reference: moments about the nose.
  bool moments_about_nose() const;

 private:
  // Once both the mesh and the moment reference are known (in either order): a warning when
  // the reference lies outside the body.
  void warn_if_reference_outside() const;
  mutable std::optional<geometry::Bounds> bounds_;
  mutable std::optional<Eigen::Vector3d> reference_point_;
};

/// The D of NASA's rate convention (rates q D/(2V), moments with S D) and where it came from:
/// --diameter when given (finite and positive, else InputError naming it), otherwise the mesh's
/// maximum diameter normal to x_B (geometry::max_diameter_normal_to_x_m).
struct Diameter {
  double m = 0.0;
  std::string source;
};
Diameter rate_diameter(const std::optional<double>& given_m, const geometry::Mesh& mesh);

/// --entry-altitude-km and --end-altitude-km of the commands that fly an entry (entry, pitch),
/// in km as typed.
struct EntryAltitudes {
  double entry_km = 90.0;
  double end_km = 15.0;
  static constexpr double kMetresPerKm = 1e3;

  /// Registers the two flags on `cmd`, with their defaults shown.
  void add_to(CLI::App& cmd, const std::string& entry_description, const std::string& end_description);
  /// Into a scenario of the studies (studies::EntryScenario, studies::PitchScenario): the
  /// altitudes in metres, and in km as given for the messages.
  template <class Scenario>
  void set_on(Scenario& s) const {
    s.entry_altitude_m = entry_km * kMetresPerKm;
    s.end_altitude_m = end_km * kMetresPerKm;
    s.entry_altitude_km_given = entry_km;
    s.end_altitude_km_given = end_km;
  }
};

/// "X,Y,Z" and angle lists in degrees: the case layer's parsers (studies/case.hpp).
using studies::parse_angle_list_deg;
using studies::parse_vector3;

/// Parses a list of numbers: comma-separated items, each a number or a range "start:stop:step"
/// (inclusive of stop when it falls on the grid); InputError naming `flag` (and `unit` in the
/// hint) for NaN, an empty list or item, or a zero or wrong-signed step.
std::vector<double> parse_number_list(const std::string& text, const std::string& flag, const std::string& unit);

/// Part name -> triangle count, as JSON.
nlohmann::json parts_json(const geometry::Mesh& mesh);
nlohmann::json vector_json(const Eigen::Vector3d& v);
nlohmann::json matrix_json(const Eigen::Matrix3d& m);

/// A warning: "warning: MESSAGE" on stderr (once per message), and recorded for print_json.
void warn(const std::string& message);

/// Prints one JSON object on stdout; a command that registered --threads also records the number
/// of threads its parallel loops ran on ("threads"), and the warnings given ("warnings", an array
/// of the messages) when there were any.
void print_json(const nlohmann::json& j);

/// On every option of `app` and its commands that takes a value: an empty value ('') and NaN
/// are refused as invalid input naming the flag (exit 3). No flag means "the default" by an
/// empty text, and NaN is no value any flag takes (inf, where a flag takes it, is given as inf).
void refuse_empty_and_nan_values(CLI::App& app);

/// A command as add_command registers it: the subcommand, to add its flags to, and the values
/// they fill.
template <class Args>
struct Command {
  CLI::App* app;
  Args* args;
};

/// The subcommand `name` of `parent`: its flags fill one Args, which lives as long as the
/// command, and its callback runs `run` on them once CLI11 has parsed the command line.
template <class Args>
Command<Args> add_command(CLI::App& parent, const std::string& name, const std::string& description,
                          void (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(name, description);
  cmd->callback([args, run] { run(*args); });
  return {cmd, args.get()};
}

/// --json on `cmd`: the result as one JSON object on stdout (print_json) instead of the text.
void add_json_flag(CLI::App& cmd, bool& json, const std::string& description = "one JSON object on stdout");

/// The run budget's flags on the program: --max-rows, --max-files, --max-samples, --max-points
/// (capsule/common/budget.hpp), each a positive number that replaces its limit.
void add_budget_options(CLI::App& app);

/// `--threads N` on a command that runs parallel loops (TBB): at most N worker threads (N >= 1,
/// else InputError naming the flag), by default all cores. The limit holds from the parse to the
/// program's exit.
void add_threads_option(CLI::App& cmd);
/// The threads parallel loops may use now (TBB's max_allowed_parallelism).
int active_threads();

}  // namespace capsule::cli
