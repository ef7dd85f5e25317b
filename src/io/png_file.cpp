// SPDX-License-Identifier: BSD-3-Clause
#include "io/png_file.hpp"

#include "io/atomic_file.hpp"

#include <octoray/io.hpp>

#include <png.h>

#include <csetjmp>
#include <ostream>

namespace octoray::detail {

namespace {

void write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  // A failed stream is reported by write_atomically once the image is complete.
  static_cast<std::ostream*>(png_get_io_ptr(png))->write(reinterpret_cast<const char*>(data),
                                                         static_cast<std::streamsize>(length));
}
void flush_stream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }

/// Returns false when libpng fails (it reports through longjmp, so nothing here may own
/// resources with destructors).
bool encode_png(std::ostream& out, const std::vector<png_bytep>& rows, uint32_t width, uint32_t height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, write_to_stream, flush_stream);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void check_png_size(const std::filesystem::path& path, std::size_t width, std::size_t height, const std::string& what) {
  if (width * height > kMaxPngPixels)
    throw IoError(path.string() + ": " + std::to_string(width) + " x " + std::to_string(height) + " " + what +
                  " is too large to render");
}

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  std::vector<png_bytep> rows(image.height);
  for (std::size_t r = 0; r < image.height; ++r)
    rows[r] = const_cast<png_bytep>(&image.pixels[r * std::size_t{image.width} * 3]);
  write_atomically(path, [&](std::ostream& out) {
    if (!encode_png(out, rows, image.width, image.height)) throw IoError(path.string() + ": PNG encoding failed");
  });
}

}  // namespace octoray::detail
