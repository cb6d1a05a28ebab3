#pragma once
// The plain-C interface between capsule_aero and the PNG codec module (capsule_png_codec,
// a MODULE library built from png_codec_module.cpp). The module is OpenCV's imgcodecs
// behind cv::imencode / cv::imdecode; libopencv_imgcodecs alone brings about 140 shared
// libraries (GDAL, Poppler, HDF5, ...), so the program dlopen()s the module on the first
// picture written or read (png_codec.cpp) instead of linking it: commands that make no
// picture start without them.
//
// Plain C so that nothing C++ (exceptions, std:: types) crosses the boundary: the module
// catches everything and reports failures as a message; memory is owned by the caller
// (the module writes through the caller's callbacks).
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Bumped whenever the structure below or a function's meaning changes.
#define CAPSULE_PNG_CODEC_ABI 1
/// The one symbol the module exports; it returns a pointer to a static table.
#define CAPSULE_PNG_CODEC_ENTRY "capsule_png_codec_v1"

/// Receives the encoded bytes (encode) and returns nonzero on success.
typedef int (*capsule_png_sink)(void* context, const uint8_t* data, size_t size);
/// Asked for room for a width x height BGR picture (rows top to bottom, 3 bytes a pixel,
/// no padding); returns NULL to refuse.
typedef uint8_t* (*capsule_png_alloc)(void* context, int width, int height);

typedef struct capsule_png_codec {
  uint32_t abi;  ///< CAPSULE_PNG_CODEC_ABI of the module
  /// Encodes a width x height BGR picture (3 bytes a pixel, rows top to bottom, no padding)
  /// as PNG and hands the bytes to `sink`. Returns 0 on success; otherwise writes a
  /// NUL-terminated message of at most `message_size` bytes into `message`.
  int (*encode_png)(const uint8_t* bgr, int width, int height, capsule_png_sink sink, void* context,
                    char* message, size_t message_size);
  /// Decodes `size` bytes of an image file (any format OpenCV reads) to 8-bit BGR into the
  /// room `alloc` gives. Returns 0 on success, otherwise a message as above.
  int (*decode_bgr)(const uint8_t* data, size_t size, capsule_png_alloc alloc, void* context, char* message,
                    size_t message_size);
} capsule_png_codec;

typedef const capsule_png_codec* (*capsule_png_codec_entry)(void);
/// The entry point (named CAPSULE_PNG_CODEC_ENTRY), defined by the module only.
const capsule_png_codec* capsule_png_codec_v1(void);

#ifdef __cplusplus
}
#endif
