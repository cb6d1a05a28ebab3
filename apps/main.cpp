// capsule: one program, subcommands in the manner of git. Exit codes (DESIGN.md):
// 0 success, 2 usage error, 3 invalid input; one line on stderr naming the problem.
#include <assimp/version.h>
#include <embree3/rtcore_config.h>

#include <CGAL/version.h>
#include <Eigen/Core>
#include <exception>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <iostream>

#include <fmt/core.h>

#include "capsule/geometry/error.hpp"
#include "capsule/version.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace capsule::cli {

void add_version_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* v = app.add_subcommand("version", "print the program's and its libraries' versions");
  v->add_flag("--json", *json, "one JSON object on stdout");
  v->callback([json] {
    const std::string assimp = fmt::format("{}.{}.{}", aiGetVersionMajor(), aiGetVersionMinor(), aiGetVersionPatch());
    const std::string eigen = fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
    if (*json) {
      print_json({{"capsule", kVersion},
                  {"assimp", assimp},
                  {"embree", RTC_VERSION_STRING},
                  {"cgal", CGAL_VERSION_STR},
                  {"eigen", eigen}});
      return;
    }
    fmt::print("capsule {}\n  assimp {}, Embree {}, CGAL {}, Eigen {}\n", kVersion, assimp, RTC_VERSION_STRING,
               CGAL_VERSION_STR, eigen);
  });
}

}  // namespace capsule::cli

int main(int argc, char** argv) {
  using namespace capsule::cli;
#ifdef __GLIBC__
  // Large buffers from the heap, kept there, in one arena: a run then reuses the memory the mesh
  // import frees (assimp's scene) for its panels and hull instead of faulting in fresh pages, each
  // first touch a page fault (about 5 us on this VM; a quarter of reading a 1M-triangle STL).
  // Measured on the 1.09M-triangle Gemini sweep: 2.2 -> 1.8 s on one thread, 1.85 -> 1.67 s on
  // two, the same peak memory (docs/aero.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
#endif
  CLI::App app{"capsule: hypersonic aerodynamics and flight dynamics of blunt re-entry capsules"};
  app.require_subcommand(1);
  app.set_config("--config", "", "read flags from a TOML file (flags on the command line override it)");
  add_mesh_commands(app);
  add_render_command(app);
  add_aero_commands(app);
  add_flight_commands(app);
  add_stability_commands(app);
  add_tunnel_command(app);
  add_pitch_command(app);
  add_database_command(app);
  add_whatif_command(app);
  add_report_command(app);
  add_version_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A parse error is a usage error: one line, exit 2.
    std::cerr << "capsule: " << e.what() << " (see --help)\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "capsule: " << e.what() << "\n";
    return kExitUsage;
  } catch (const capsule::InputError& e) {
    std::cerr << "capsule: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "capsule: internal error: " << e.what() << "\n";
    return 1;
  }
  return kExitOk;
}
