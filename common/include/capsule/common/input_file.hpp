#pragma once
// The one way a library opens a file the user named (a case, a table, an image, a mesh's
// pre-check): as a regular file (links followed), of bounded size, read whole. A FIFO, a
// device (/dev/zero), a socket or a folder is refused before anything is read, and opening
// never blocks (O_NONBLOCK: a FIFO with no writer would otherwise hang in open()). The bound
// keeps memory in proportion to what the user meant to give: the limits are per kind of file
// and documented where the kind is (README, "Limits").
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace capsule {

/// Limits on the size of the files capsule reads whole, bytes.
inline constexpr std::uintmax_t kMaxCaseFileBytes = std::uintmax_t{16} << 20;    ///< TOML case and config files
inline constexpr std::uintmax_t kMaxTableFileBytes = std::uintmax_t{1} << 30;    ///< CSV and DAVE-ML tables, images

/// The whole of `path`. InputError naming the file and `what` it was meant to be ("case
/// file", "afterbody table") when it does not exist, is not a regular file, is larger than
/// `max_bytes`, or cannot be read.
std::string read_input_file(const std::filesystem::path& path, std::string_view what, std::uintmax_t max_bytes);

/// The first `count` bytes of `path` (all of it when shorter), under the same rules; no
/// size limit applies, as at most `count` bytes are read.
std::string read_input_prefix(const std::filesystem::path& path, std::string_view what, std::uintmax_t count);

}  // namespace capsule
