// capsule_png_codec: the MODULE library that holds OpenCV's image codecs (see
// png_codec_abi.h). Loaded by capsule_aero with dlopen() on the first picture written or
// read; exports one C symbol, everything else is hidden.
#include <cstdio>
#include <climits>
#include <cstring>
#include <exception>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "png_codec_abi.h"

namespace {

void set_message(char* message, std::size_t size, const char* text) {
  if (message == nullptr || size == 0) return;
  std::snprintf(message, size, "%s", text);
}

// An entry point's body run so that no exception crosses the C boundary: its result, or 1 with the
// exception's text in `message` (`unknown` for one that is no std::exception).
template <class Body>
int guarded(char* message, std::size_t message_size, const char* unknown, const Body& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    set_message(message, message_size, e.what());
  } catch (...) {
    set_message(message, message_size, unknown);
  }
  return 1;
}

int encode_png(const std::uint8_t* bgr, int width, int height, capsule_png_sink sink, void* context, char* message,
               std::size_t message_size) {
  return guarded(message, message_size, "unknown error in the PNG encoder", [&] {
    if (bgr == nullptr || width <= 0 || height <= 0 || sink == nullptr) {
      set_message(message, message_size, "no picture to encode");
      return 1;
    }
    // cv::Mat only views the caller's bytes (it never writes through this pointer).
    const cv::Mat mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(bgr));
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", mat, png)) {
      set_message(message, message_size, "PNG encoding failed");
      return 1;
    }
    if (sink(context, png.data(), png.size()) == 0) {
      set_message(message, message_size, "the encoded PNG was refused");
      return 1;
    }
    return 0;
  });
}

int decode_bgr(const std::uint8_t* data, std::size_t size, capsule_png_alloc alloc, void* context, char* message,
               std::size_t message_size) {
  return guarded(message, message_size, "unknown error in the image decoder", [&] {
    if (data == nullptr || size == 0 || alloc == nullptr) {
      set_message(message, message_size, "empty file");
      return 1;
    }
    if (size > static_cast<std::size_t>(INT_MAX)) {
      set_message(message, message_size, "file too large to decode (over 2 GiB)");
      return 1;
    }
    const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    const cv::Mat m = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (m.empty()) {
      set_message(message, message_size, "no OpenCV decoder recognises its bytes");
      return 1;
    }
    if (m.type() != CV_8UC3) {
      set_message(message, message_size, "decoded, but not to 8-bit colour");
      return 1;
    }
    std::uint8_t* out = alloc(context, m.cols, m.rows);
    if (out == nullptr) {
      set_message(message, message_size, "no room for the decoded picture");
      return 1;
    }
    const std::size_t row = static_cast<std::size_t>(m.cols) * 3;
    for (int y = 0; y < m.rows; ++y) std::memcpy(out + static_cast<std::size_t>(y) * row, m.ptr<std::uint8_t>(y), row);
    return 0;
  });
}

const capsule_png_codec kCodec = {CAPSULE_PNG_CODEC_ABI, &encode_png, &decode_bgr};

}  // namespace

extern "C" __attribute__((visibility("default"))) const capsule_png_codec* capsule_png_codec_v1(void) {
  return &kCodec;
}
