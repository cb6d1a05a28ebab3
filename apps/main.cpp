// capsule: one program, subcommands in the manner of git. Exit codes (DESIGN.md):
// 0 success, 2 usage error, 3 invalid input; one line on stderr naming the problem.
#include <assimp/version.h>
#include <embree3/rtcore_config.h>

#include <CGAL/version.h>
#include <Eigen/Core>
#include <exception>
#ifdef __GLIBC__
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#endif
#include <iostream>

#include <fmt/core.h>

#include "capsule/common/error.hpp"
#include "capsule/common/source_identity.hpp"
#include "capsule/version.hpp"
#include "cli.hpp"
#include "config.hpp"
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
                  {"source_identity", source_identity()},
                  {"assimp", assimp},
                  {"embree", RTC_VERSION_STRING},
                  {"cgal", CGAL_VERSION_STR},
                  {"eigen", eigen}});
      return;
    }
    fmt::print("capsule {} (source {})\n  assimp {}, Embree {}, CGAL {}, Eigen {}\n", kVersion, source_identity(), assimp,
               RTC_VERSION_STRING, CGAL_VERSION_STR, eigen);
  });
}

}  // namespace capsule::cli

#ifdef __GLIBC__
namespace {

// Large buffers from the heap, kept there, in one arena: a run then reuses the memory the mesh
// import frees (assimp's scene) for its panels and hull instead of faulting in fresh pages, each
// first touch a page fault (about 5 us on this VM; a quarter of reading a 1M-triangle STL).
// Measured on the 1.09M-triangle Gemini sweep: 2.2 -> 1.8 s on one thread, 1.85 -> 1.67 s on
// two, the same peak memory (docs/aero.md).
// Then the heap is grown once by kHugeHeapBytes of address space (not memory: untouched pages
// cost nothing) and marked for transparent huge pages (the kernel's "madvise" mode, Debian's
// default), so the pages a large mesh touches fault in 2 MiB at a time: 1.8 -> 1.5 s for the
// same sweep, +2 MiB peak. glibc's own switch for this (the glibc.malloc.hugetlb tunable) is
// read from the environment only. Where the heap cannot grow (sbrk refused, a sanitizer's
// allocator) nothing is marked and everything works as before.
// The probe that grows the heap; volatile, so the compiler keeps the malloc/free pair it would
// otherwise elide.
void* volatile heap_probe = nullptr;

void tune_heap() {
  constexpr std::size_t kHugeHeapBytes = std::size_t{512} << 20;
  constexpr std::size_t kDefaultTopPad = std::size_t{128} << 10;  // glibc's DEFAULT_TOP_PAD
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_TOP_PAD, static_cast<int>(kHugeHeapBytes));
  char* const before = static_cast<char*>(sbrk(0));
  heap_probe = std::malloc(std::size_t{1} << 20);
  char* const after = static_cast<char*>(sbrk(0));
  const long page = sysconf(_SC_PAGESIZE);
  if (before != reinterpret_cast<char*>(-1) && after > before && page > 0) {
    const auto first = (reinterpret_cast<std::uintptr_t>(before) + static_cast<std::uintptr_t>(page) - 1) &
                       ~(static_cast<std::uintptr_t>(page) - 1);
    const auto last = reinterpret_cast<std::uintptr_t>(after);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
  std::free(heap_probe);
  heap_probe = nullptr;
  mallopt(M_TOP_PAD, static_cast<int>(kDefaultTopPad));
}

}  // namespace
#endif

int main(int argc, char** argv) {
  using namespace capsule::cli;
#ifdef __GLIBC__
  tune_heap();
#endif
  CLI::App app{"capsule: hypersonic aerodynamics and flight dynamics of blunt re-entry capsules"};
  app.require_subcommand(1);
  // The program's own flags (--config, the run budget) may also follow the subcommand.
  app.fallthrough();
  add_config_option(app);
  add_budget_options(app);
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
  refuse_empty_and_nan_values(app);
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
    // A value's error names its case-layer field; on the command line that is its flag.
    if (e.field().empty())
      std::cerr << "capsule: " << e.what() << "\n";
    else
      std::cerr << "capsule: " << capsule::field_as_flag(e.field()) << ": " << e.message() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "capsule: internal error: " << e.what() << "\n";
    return 1;
  }
  return kExitOk;
}
