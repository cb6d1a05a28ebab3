#include "capsule/common/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "capsule/common/error.hpp"

namespace capsule {

namespace fs = std::filesystem;

fs::path temporary_beside(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::random_device random;
  // Built by appending: GCC 12 warns falsely (-Wrestrict, PR 105329) on "." + std::string.
  std::string name(1, '.');
  name += path.stem().string();
  name += ".tmp-";
  name += std::to_string(random());
  name += "-";
  name += std::to_string(counter++);
  name += path.extension().string();  // some writers choose the format by the extension
  return (path.has_parent_path() ? path.parent_path() : fs::path(".")) / name;
}

namespace {

/// Writes to a character device or FIFO the user named (/dev/null, /dev/stdout, a pipe):
/// there is no file to replace, so no temporary either.
void write_in_place(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw InputError(path.string() + ": write failed (device full?)");
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  // A path that names something other than a regular file is never renamed over: a device
  // node or FIFO is written in place, anything else refused. Links are followed.
  std::error_code status_ec;
  const fs::file_status status = fs::status(path, status_ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_character_file(status) || fs::is_fifo(status)) return write_in_place(path, bytes);
    if (fs::is_directory(status)) throw InputError(path.string() + ": is a directory");
    throw InputError(path.string() + ": is not a regular file, a character device or a FIFO; not written");
  }
  const fs::path tmp = temporary_beside(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot write (" + std::strerror(errno) + ")");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path.string() + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InputError(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

}  // namespace capsule
