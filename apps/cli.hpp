#pragma once
// Shared pieces of the `capsule` program: the exit-code contract of DESIGN.md, the shape
// and resolution flags every shape-taking command has, and small output helpers.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "capsule/geometry/mesh.hpp"
#include "capsule/geometry/shapes.hpp"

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

/// Part name -> triangle count, as JSON.
nlohmann::json parts_json(const geometry::Mesh& mesh);
nlohmann::json vector_json(const Eigen::Vector3d& v);
nlohmann::json matrix_json(const Eigen::Matrix3d& m);

/// Prints exactly one JSON object on stdout.
void print_json(const nlohmann::json& j);

}  // namespace capsule::cli
