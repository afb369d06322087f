// FreeType glyphs rasterised on demand into one 8-bit coverage atlas (CPU side; the renderer
// uploads it). Glyph metrics in whole pixels so that text lands on the pixel grid, crisp.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace furrow {

// UTF-8 -> code points; malformed bytes become U+FFFD (never throws, never reads past the end).
std::vector<uint32_t> DecodeUtf8(const std::string& text);

class Font {
 public:
  struct Glyph {
    int atlas_x = 0, atlas_y = 0;  // top-left of the bitmap in the atlas
    int width = 0, height = 0;     // bitmap size, px
    int left = 0, top = 0;         // pen -> bitmap left edge; baseline -> bitmap top (up)
    int advance = 0;               // px
  };

  // Opens a TrueType/OpenType file; nullptr and a message naming the path if it cannot.
  static std::unique_ptr<Font> Open(const std::string& path, std::string* error);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  // The glyph of `code_point` at `pixel_size`, rasterised into the atlas the first time;
  // nullptr only if the atlas is full.
  const Glyph* Get(uint32_t code_point, int pixel_size);

  // Kerning between two code points (px, usually <= 0: "AV", "Te" sit closer).
  int Kerning(uint32_t left, uint32_t right, int pixel_size);

  // Advance width of a UTF-8 string with kerning, px.
  int Measure(const std::string& text, int pixel_size);
  // Distance from the baseline up to the top of capitals / down to the bottom of descenders.
  int Ascent(int pixel_size);
  int Descent(int pixel_size);

  static constexpr int kAtlasSize = 2048;
  const uint8_t* atlas() const { return atlas_.data(); }
  // Bumped whenever a glyph is added, so that the renderer knows when to upload again.
  uint64_t generation() const { return generation_; }

 private:
  Font() = default;
  void SetSize(int pixel_size);

  void* library_ = nullptr;  // FT_Library
  void* face_ = nullptr;     // FT_Face
  int current_size_ = 0;
  std::map<uint64_t, Glyph> glyphs_;  // key: pixel_size << 32 | code point
  bool has_kerning_ = false;
  std::vector<uint8_t> atlas_;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_h_ = 0;  // shelf packing cursor
  uint64_t generation_ = 0;
};

}  // namespace furrow
