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

void write_file_atomically(const fs::path& path, std::string_view bytes) {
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
