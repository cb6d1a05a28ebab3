#pragma once
// Output files that are never half-written: the bytes go to a hidden temporary file in the
// destination's folder, which is then renamed into place (atomic on POSIX file systems).
#include <filesystem>
#include <string_view>

namespace capsule {

/// A fresh hidden temporary name beside `path` (".STEM.tmp-RANDOM-N.EXT"), unique per call.
std::filesystem::path temporary_beside(const std::filesystem::path& path);

/// Writes `bytes` to `path` through a temporary beside it and a rename. On failure (a full
/// disk included) the temporary is removed, `path` keeps what it held, and
/// capsule::InputError names `path` and the reason. A `path` that is a character device or a
/// FIFO (links followed) is written in place, never replaced; any other non-regular file is
/// refused.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace capsule
