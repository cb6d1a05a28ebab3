#pragma once
// Inside capsule_aero: the PNG codec module (png_codec_abi.h), loaded with dlopen() on
// first use. write_png / read_png (render.cpp) are its only callers.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace capsule::aero::detail {

/// The environment variable that names the module's file, overriding the search below.
inline constexpr const char* kPngCodecEnv = "CAPSULE_PNG_CODEC";

/// encode_png / decode_image load the module on their first call, once (thread-safe; later
/// calls reuse it), and throw std::runtime_error naming every path tried and why each
/// failed if none loads. Where it is looked for, in order: $CAPSULE_PNG_CODEC alone when
/// it is set and not empty; otherwise the module built with this library (its path
/// compiled in from CMake), then a file of the module's name beside the running program
/// (/proc/self/exe).
std::vector<std::filesystem::path> png_codec_candidates();

/// A width x height BGR picture (rows top to bottom, no padding) as PNG bytes. Returns
/// false and sets `message` when the encoder fails; throws std::runtime_error if the module
/// cannot be loaded.
bool encode_png(const std::uint8_t* bgr, int width, int height, std::vector<std::uint8_t>& png, std::string& message);

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgr;
};
/// Decodes an image file's bytes to 8-bit BGR. Returns false and sets `message` when the
/// bytes are not a readable image; throws std::runtime_error if the module cannot be loaded.
bool decode_image(std::string_view bytes, DecodedImage& out, std::string& message);

}  // namespace capsule::aero::detail
