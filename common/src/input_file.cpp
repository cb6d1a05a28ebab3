#include "capsule/common/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "capsule/common/error.hpp"

namespace capsule {

namespace {

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what, const std::string& why) {
  throw InputError(path.string() + ": " + why + " (" + std::string(what) + ")");
}

/// The size of the open file, which must be a regular one.
std::uintmax_t regular_file_size(const std::filesystem::path& path, std::string_view what, const Fd& fd) {
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) fail(path, what, std::string("cannot be read: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(path, what, "is a folder, not a file");
  if (!S_ISREG(st.st_mode)) fail(path, what, "is not a regular file (a device, FIFO or socket is not read)");
  return static_cast<std::uintmax_t>(st.st_size);
}

int open_nonblocking(const std::filesystem::path& path, std::string_view what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENOENT || errno == ENOTDIR) fail(path, what, "no such file");
    fail(path, what, std::string("cannot be opened: ") + std::strerror(errno));
  }
  return fd;
}

std::string read_up_to(const std::filesystem::path& path, std::string_view what, std::uintmax_t count, bool whole,
                       std::uintmax_t max_bytes) {
  Fd fd(open_nonblocking(path, what));
  const std::uintmax_t size = regular_file_size(path, what, fd);
  if (whole && size > max_bytes)
    fail(path, what, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) + " a file of this kind may have");
  // A regular file may grow while it is read: never read more than was asked for.
  const std::uintmax_t want = whole ? std::min(size, max_bytes) : std::min(size, count);
  std::string data(static_cast<std::size_t>(want), '\0');
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::read(fd.get(), data.data() + got, data.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, what, std::string("read error: ") + std::strerror(errno));
    if (n == 0) break;  // shrank while read
    got += static_cast<std::size_t>(n);
  }
  data.resize(got);
  return data;
}

}  // namespace

std::string read_input_file(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes) {
  return read_up_to(path, what, 0, true, max_bytes);
}

std::string read_input_prefix(const std::filesystem::path& path, std::string_view what, std::uintmax_t count) {
  return read_up_to(path, what, count, false, 0);
}

}  // namespace capsule
