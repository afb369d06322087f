#include "render/png_io.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace furrow {
namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  if (error) *error = message;
  png_longjmp(png, 1);
}
void OnPngWarning(png_structp, png_const_charp) {}

}  // namespace

std::string WritePng(const Image& image, const std::string& path, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4) {
    return "cannot write " + path + ": the image is empty or its buffer has the wrong size";
  }
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) return "cannot write " + path + ": " + std::strerror(errno);

  bool opaque = true;
  if (options.strip_opaque_alpha) {
    for (size_t i = 3; i < image.rgba.size(); i += 4) {
      if (image.rgba[i] != 255) {
        opaque = false;
        break;
      }
    }
  }
  const bool rgb = options.strip_opaque_alpha && opaque;
  std::vector<uint8_t> packed;
  if (rgb) {
    packed.resize(static_cast<size_t>(image.width) * image.height * 3);
    for (size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) {
      packed[j] = image.rgba[i];
      packed[j + 1] = image.rgba[i + 1];
      packed[j + 2] = image.rgba[i + 2];
    }
  }

  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    return "cannot write " + path + ": libpng could not start";
  }
  std::vector<png_bytep> rows(image.height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return "cannot write " + path + ": " + error;
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, image.width, image.height, 8, rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const int level = options.compression_level < 0 ? 0 : options.compression_level > 9 ? 9 : options.compression_level;
  png_set_compression_level(png, level);
  // Fast levels: no row filter (fastest, and smallest for flat-coloured figures;
  // render/README.md, "Platform notes"); slow levels: libpng's adaptive filters, which pay
  // off at level 9.
  png_set_filter(png, 0, level <= 3 ? PNG_FILTER_NONE : PNG_ALL_FILTERS);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(image.width) * (rgb ? 3 : 4);
  const uint8_t* base = rgb ? packed.data() : image.rgba.data();
  for (int y = 0; y < image.height; ++y) rows[y] = const_cast<png_bytep>(base + y * stride);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) return "cannot write " + path + ": " + std::strerror(errno);
  return "";
}

std::string ReadPng(const std::string& path, Image* image) {
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return "cannot read " + path + ": " + std::strerror(errno);
  uint8_t sig[8];
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    return "cannot read " + path + ": not a PNG file";
  }
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, OnPngError, OnPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "cannot read " + path + ": libpng could not start";
  }
  Image out;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "cannot read " + path + ": " + error;
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_filler(png, 0xFF, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  out.width = static_cast<int>(png_get_image_width(png, info));
  out.height = static_cast<int>(png_get_image_height(png, info));
  out.rgba.resize(static_cast<size_t>(out.width) * out.height * 4);
  rows.resize(out.height);
  for (int y = 0; y < out.height; ++y) rows[y] = out.rgba.data() + static_cast<size_t>(y) * out.width * 4;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  *image = std::move(out);
  return "";
}

}  // namespace furrow
