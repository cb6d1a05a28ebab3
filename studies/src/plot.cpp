#include "capsule/studies/plot.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <sstream>
#include <system_error>
#include <thread>

#include "capsule/common/atomic_file.hpp"
#include "capsule/common/error.hpp"

extern char** environ;

namespace capsule::studies {

std::string gnuplot_text(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f || c == '\'' || c == '"' || c == '\\') ? ' ' : c;
  }
  return out;
}

namespace {

struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (::pipe2(fd, O_CLOEXEC) != 0) throw InputError("figure", "cannot start gnuplot: no pipe");
  }
  ~Pipe() {
    close(0);
    close(1);
  }
  void close(int end) {
    if (fd[end] >= 0) ::close(fd[end]);
    fd[end] = -1;
  }
};

/// Runs `gnuplot` (found on PATH, no shell) on `script` and returns what it wrote to stdout.
/// False when it could not be started; `status` is its wait status.
bool run_gnuplot(const std::string& script, std::string& out, int& status) {
  Pipe in, from;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in.fd[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, from.fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  in.close(0);
  from.close(1);
  // The script goes in from a thread of its own, so that neither pipe can fill while the
  // other waits. SIGPIPE is blocked there: a gnuplot that stops reading gives EPIPE, not death.
  std::thread writer([&] {
    sigset_t pipe_signal;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
    std::size_t done = 0;
    while (done < script.size()) {
      const ssize_t n = ::write(in.fd[1], script.data() + done, script.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    in.close(1);
  });
  std::array<char, 1 << 16> buffer{};
  for (;;) {
    const ssize_t n = ::read(from.fd[0], buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buffer.data(), static_cast<std::size_t>(n));
  }
  writer.join();
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return true;
}

}  // namespace

void draw_gnuplot_png(const std::filesystem::path& png, const std::vector<PlotData>& data, const std::string& script,
                        int width_px, int height_px, std::string_view field) {
  namespace fs = std::filesystem;
  if (png.extension() != ".png") throw InputError(field, "'" + png.string() + "' must end in .png");
  const fs::path dir = png.has_parent_path() ? png.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(field, "the folder of '" + png.string() + "' does not exist");

  // gnuplot never sees the file's name: it draws to its stdout, and the bytes are written here
  // through the one output path (temporary and rename; full disk, devices and folders handled).
  std::ostringstream s;
  s.precision(10);
  s << "set terminal pngcairo size " << width_px << "," << height_px << " font 'sans,10'\n";
  for (const PlotData& d : data) {
    s << "$" << d.name << " << EOD\n";
    for (const auto& row : d.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (i) s << ' ';
        if (std::isfinite(row[i])) s << row[i];
        else s << "NaN";
      }
      s << '\n';
    }
    s << "EOD\n";
  }
  s << script << "\nunset output\n";

  std::string bytes;
  int status = 0;
  if (!run_gnuplot(s.str(), bytes, status)) throw InputError(field, "cannot start gnuplot (install Debian's gnuplot-nox)");
  constexpr std::string_view kPngSignature = "\x89PNG\r\n\x1a\n";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !std::string_view(bytes).starts_with(kPngSignature))
    throw InputError(field, "gnuplot failed to draw '" + png.string() + "' (exit status " +
                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  try {
    capsule::write_file_atomically(png, bytes);
  } catch (const InputError& e) {
    throw InputError(field, e.what());
  }
}

}  // namespace capsule::studies
