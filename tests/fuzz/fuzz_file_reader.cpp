// libFuzzer target: one of capsule's file readers on arbitrary bytes. The reader is chosen at
// build time (CAPSULE_FUZZ_READER, see CMakeLists.txt): a mesh format (the file's extension
// picks the reader, as for a user's file), the aerodynamic table (CSV), DAVE-ML, the damping
// table, the afterbody table, the case layer's TOML readers (a database case, a what-if case, a
// command's --config file), the list parser of flags and case strings ("0:180:1,13") or the
// vector parser ("X,Y,Z"). A capsule::InputError is a correct refusal; anything else is a
// finding: a crash, a sanitizer report, another exception, a run past libFuzzer's -timeout or
// memory past its -rss_limit_mb.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "capsule/aero/afterbody.hpp"
#include "capsule/aero/damping.hpp"
#include "capsule/aero/daveml.hpp"
#include "capsule/aero/table.hpp"
#include "capsule/common/error.hpp"
#include "capsule/common/input_file.hpp"
#include "capsule/geometry/mesh_io.hpp"
#include "capsule/studies/case.hpp"

namespace fs = std::filesystem;

namespace {

/// A folder of this process's own, removed at exit: the input is written there as a file,
/// the readers' real entry point (and a glTF's references resolve inside it).
const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("capsule_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("capsule_fuzz_" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

void read(const fs::path& file) {
  const std::string reader = CAPSULE_FUZZ_READER;
  if (reader == "aero_table") (void)capsule::aero::AeroTable::read_csv(file);
  else if (reader == "daveml") (void)capsule::aero::DaveMLModel::read(file);
  else if (reader == "damping_table") (void)capsule::aero::DampingTable::read(file);
  else if (reader == "afterbody_table") (void)capsule::aero::AfterbodyTable::read(file);
  else if (reader == "case_database") (void)capsule::studies::read_case(file, scratch(), capsule::studies::CaseJob::database);
  else if (reader == "case_whatif") (void)capsule::studies::read_case(file, scratch(), capsule::studies::CaseJob::whatif);
  else if (reader == "config")
    (void)capsule::studies::read_command_config(file, {{"aero"}, {"trim"}, {"mesh"}, {"mesh", "check"}, {"mesh", "generate"}});
  else if (reader == "number_list")
    (void)capsule::studies::parse_number_list(capsule::read_input_file(file, "list", 1 << 20), "list", "deg");
  else if (reader == "vector3") (void)capsule::studies::parse_vector3(capsule::read_input_file(file, "vector", 1 << 20), "--cg");
  else (void)capsule::geometry::read_mesh(file);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path file = scratch() / ("input" CAPSULE_FUZZ_EXTENSION);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    read(file);
  } catch (const capsule::InputError&) {
    // refused, as it should be
  }
  return 0;
}
