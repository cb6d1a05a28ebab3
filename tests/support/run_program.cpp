#include "run_program.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <system_error>
#include <sys/wait.h>

namespace capsule::test {

ScratchDir::ScratchDir(std::string_view tag) {
  std::random_device rd;
  std::error_code ec;
  // A name already taken (another process's) is drawn again.
  do {
    path_ = fs::temp_directory_path() / ("capsule_test_" + std::string(tag) + "_" + std::to_string(rd()) + std::to_string(rd()));
  } while (!fs::create_directories(path_, ec) && !ec);
  if (ec) throw fs::filesystem_error("cannot create a scratch folder", path_, ec);
}

ScratchDir::~ScratchDir() {
  if (std::getenv("CAPSULE_KEEP_TEST_FILES")) {
    std::fprintf(stderr, "kept %s\n", path_.c_str());
    return;
  }
  std::error_code ec;
  fs::remove_all(path_, ec);
}

const fs::path& scratch_dir(std::string_view tag) {
  // Destroyed at exit, in the reverse order of creation.
  static std::map<std::string, std::unique_ptr<ScratchDir>, std::less<>> dirs;
  auto it = dirs.find(tag);
  if (it == dirs.end()) it = dirs.emplace(std::string(tag), std::make_unique<ScratchDir>(tag)).first;
  return it->second->path();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path write_file(const fs::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string sh_quote(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::size_t count_lines(std::string_view s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

Run run_program(const fs::path& exe, const std::string& args, const RunOptions& options) {
  static int counter = 0;
  const fs::path& dir = scratch_dir("run");
  const int n = counter++;
  const fs::path out = options.stdout_file.empty() ? dir / ("out" + std::to_string(n) + ".txt") : options.stdout_file;
  const fs::path err = dir / ("err" + std::to_string(n) + ".txt");
  const std::string cmd = options.env + " " + sh_quote(exe.string()) + " " + args + " >" + sh_quote(out.string()) + " 2>" +
                          sh_quote(err.string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::error_code ec;
  if (options.stdout_file.empty()) {
    r.out = slurp(out);
    fs::remove(out, ec);
  }
  r.err = slurp(err);
  fs::remove(err, ec);
  return r;
}

const fs::path& capsule_exe() {
  static const fs::path p = CAPSULE_EXE;
  return p;
}

}  // namespace capsule::test
