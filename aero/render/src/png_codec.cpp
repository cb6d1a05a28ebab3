#include "png_codec.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include "png_codec_abi.h"

// Compiled in from aero/CMakeLists.txt: the module's path in the build tree and its file name.
#ifndef CAPSULE_PNG_CODEC_BUILD_PATH
#error "CAPSULE_PNG_CODEC_BUILD_PATH must name the capsule_png_codec module ($<TARGET_FILE:...>)"
#endif
#ifndef CAPSULE_PNG_CODEC_FILE_NAME
#error "CAPSULE_PNG_CODEC_FILE_NAME must name the capsule_png_codec module's file ($<TARGET_FILE_NAME:...>)"
#endif

namespace capsule::aero::detail {
namespace fs = std::filesystem;

namespace {

struct LoadedCodec {
  const capsule_png_codec* table = nullptr;
  fs::path path;
};

/// Tries one file: the module's table, or an empty result with `why` set. A module that
/// loads is kept loaded for the life of the process (never dlclose()d).
const capsule_png_codec* try_load(const fs::path& path, std::string& why) {
  dlerror();  // clear
  // RTLD_NOW: a missing library or symbol fails here, as one message, not halfway through
  // writing a picture. RTLD_LOCAL: OpenCV's codecs stay out of the program's symbol scope.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = dlerror();
    why = e ? e : "dlopen failed";
    // dlerror() usually starts with the path, which the caller already names.
    if (const std::string prefix = path.string() + ": "; why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
    return nullptr;
  }
  void* sym = dlsym(handle, CAPSULE_PNG_CODEC_ENTRY);
  if (sym == nullptr) {
    why = std::string("no symbol ") + CAPSULE_PNG_CODEC_ENTRY + ": not the capsule PNG codec module";
    dlclose(handle);
    return nullptr;
  }
  // POSIX: a dlsym() result converts to a function pointer.
  const auto entry = reinterpret_cast<capsule_png_codec_entry>(sym);
  const capsule_png_codec* table = entry();
  if (table == nullptr || table->abi != CAPSULE_PNG_CODEC_ABI || table->encode_png == nullptr ||
      table->decode_bgr == nullptr) {
    why = "interface version " + std::to_string(table ? table->abi : 0U) + ", this program needs " +
          std::to_string(CAPSULE_PNG_CODEC_ABI) + " (a module from another build?)";
    dlclose(handle);
    return nullptr;
  }
  return table;
}

const LoadedCodec& codec() {
  // A function-local static: initialised once, thread-safely; if loading throws, the next
  // call tries again.
  static const LoadedCodec loaded = [] {
    std::string tried;
    for (const fs::path& p : png_codec_candidates()) {
      std::string why;
      if (const capsule_png_codec* t = try_load(p, why)) return LoadedCodec{t, p};
      tried += (tried.empty() ? "" : "; ") + p.string() + " (" + why + ")";
    }
    const char* env = std::getenv(kPngCodecEnv);
    const std::string hint = env != nullptr && *env != '\0'
                                 ? std::string("; that path is ") + kPngCodecEnv + "'s: unset it or name a " +
                                       CAPSULE_PNG_CODEC_FILE_NAME
                                 : std::string("; set ") + kPngCodecEnv + " to the path of " +
                                       CAPSULE_PNG_CODEC_FILE_NAME;
    throw std::runtime_error("cannot load the PNG codec module (OpenCV's image codecs), needed to write or read "
                             "pictures: tried " + tried + hint);
  }();
  return loaded;
}

}  // namespace

std::vector<fs::path> png_codec_candidates() {
  if (const char* env = std::getenv(kPngCodecEnv); env != nullptr && *env != '\0') return {fs::path(env)};
  std::vector<fs::path> out{fs::path(CAPSULE_PNG_CODEC_BUILD_PATH)};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) {
    const fs::path beside = exe.parent_path() / CAPSULE_PNG_CODEC_FILE_NAME;
    if (beside != out.front()) out.push_back(beside);
  }
  return out;
}

bool encode_png(const std::uint8_t* bgr, int width, int height, std::vector<std::uint8_t>& png, std::string& message) {
  const LoadedCodec& c = codec();
  png.clear();
  const capsule_png_sink sink = [](void* context, const std::uint8_t* data, std::size_t size) -> int {
    auto* v = static_cast<std::vector<std::uint8_t>*>(context);
    v->assign(data, data + size);
    return 1;
  };
  char buf[512] = {};
  if (c.table->encode_png(bgr, width, height, sink, &png, buf, sizeof buf) != 0) {
    message = buf;
    png.clear();
    return false;
  }
  return true;
}

bool decode_image(std::string_view bytes, DecodedImage& out, std::string& message) {
  const LoadedCodec& c = codec();
  const capsule_png_alloc alloc = [](void* context, int width, int height) -> std::uint8_t* {
    auto* img = static_cast<DecodedImage*>(context);
    if (width <= 0 || height <= 0) return nullptr;
    img->width = width;
    img->height = height;
    img->bgr.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3, 0);
    return img->bgr.data();
  };
  char buf[512] = {};
  out = DecodedImage{};
  if (c.table->decode_bgr(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), alloc, &out, buf,
                          sizeof buf) != 0) {
    message = buf;
    out = DecodedImage{};
    return false;
  }
  return true;
}

}  // namespace capsule::aero::detail
