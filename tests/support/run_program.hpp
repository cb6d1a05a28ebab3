#pragma once
// The tests' one harness for running a built program and for scratch files (capsule_test_support).
//
// run_program(): runs an executable through sh with stdin from /dev/null, its stdout and stderr
// captured through files in the process's scratch folder (removed as soon as they are read).
// ScratchDir: a fresh folder under the system temporary folder (TMPDIR, else /tmp), removed
// with its contents when the object is destroyed, unless CAPSULE_KEEP_TEST_FILES is set (then
// its path is printed to stderr, to look at what a failing test wrote).
// scratch_dir(tag): one ScratchDir per tag for the whole test process, removed when the process
// exits; CTest runs every test case as a process of its own, so that is at the test's end and a
// run of the suite leaves nothing in the temporary folder.
#include <filesystem>
#include <string>
#include <string_view>

namespace capsule::test {

namespace fs = std::filesystem;

class ScratchDir {
 public:
  /// capsule_test_<tag>_<random> under the temporary folder, created now.
  explicit ScratchDir(std::string_view tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path operator/(const fs::path& name) const { return path_ / name; }

 private:
  fs::path path_;
};

/// The process's scratch folder for `tag` (created at the first call, removed at exit).
const fs::path& scratch_dir(std::string_view tag);

struct Run {
  int code = -1;  // the exit code; -1 when killed by a signal (a crash)
  std::string out, err;
};

struct RunOptions {
  std::string env;         // NAME=value words put before the program, may be empty
  fs::path stdout_file;    // when given, stdout goes there and Run::out stays empty
};

/// Runs `exe args` (args are sh words, quoted by the caller where needed; see sh_quote).
Run run_program(const fs::path& exe, const std::string& args, const RunOptions& options = {});

/// The built `capsule` program (CAPSULE_EXE of the test support library).
const fs::path& capsule_exe();

/// Runs the built `capsule` program with `args`.
inline Run run_capsule(const std::string& args, const RunOptions& options = {}) {
  return run_program(capsule_exe(), args, options);
}

/// The bytes of a file ("" when it cannot be read).
std::string slurp(const fs::path& p);

/// Writes `bytes` to `p` (binary) and returns `p`.
fs::path write_file(const fs::path& p, std::string_view bytes);

/// One test file's scratch files: its folder scratch_dir(tag) and the files it writes there.
struct ScratchFiles {
  std::string_view tag;

  const fs::path& dir() const { return scratch_dir(tag); }
  /// Writes `bytes` to the file `name` of the folder and returns its path.
  fs::path write(const fs::path& name, std::string_view bytes) const { return write_file(dir() / name, bytes); }
};

/// `s` single-quoted for sh.
std::string sh_quote(std::string_view s);

/// The number of '\n' in `s`.
std::size_t count_lines(std::string_view s);

}  // namespace capsule::test
