#include "render/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

namespace furrow {

std::vector<uint32_t> DecodeUtf8(const std::string& text) {
  std::vector<uint32_t> out;
  out.reserve(text.size());
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    int extra = 0;
    uint32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      cp = c & 0x1F;
      extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      cp = c & 0x0F;
      extra = 2;
    } else if ((c & 0xF8) == 0xF0) {
      cp = c & 0x07;
      extra = 3;
    } else {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= n || (s[i + k] & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    if (!ok) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += extra + 1;
  }
  return out;
}

std::unique_ptr<Font> Font::Open(const std::string& path, std::string* error) {
  std::unique_ptr<Font> font(new Font());
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0) {
    if (error) *error = "FreeType could not be initialised";
    return nullptr;
  }
  font->library_ = lib;
  FT_Face face = nullptr;
  if (path.empty() || FT_New_Face(lib, path.c_str(), 0, &face) != 0) {
    if (error) {
      *error = "cannot open the font '" + path +
               "' (DejaVu Sans: apt-get install fonts-dejavu-core)";
    }
    return nullptr;
  }
  font->face_ = face;
  font->has_kerning_ = FT_HAS_KERNING(face);
  font->atlas_.assign(static_cast<size_t>(kAtlasSize) * kAtlasSize, 0);
  return font;
}

Font::~Font() {
  if (face_) FT_Done_Face(static_cast<FT_Face>(face_));
  if (library_) FT_Done_FreeType(static_cast<FT_Library>(library_));
}

void Font::SetSize(int pixel_size) {
  if (pixel_size == current_size_) return;
  FT_Set_Pixel_Sizes(static_cast<FT_Face>(face_), 0, pixel_size);
  current_size_ = pixel_size;
}

const Font::Glyph* Font::Get(uint32_t code_point, int pixel_size) {
  pixel_size = std::clamp(pixel_size, 4, 256);
  const uint64_t key = (static_cast<uint64_t>(pixel_size) << 32) | code_point;
  auto it = glyphs_.find(key);
  if (it != glyphs_.end()) return &it->second;

  SetSize(pixel_size);
  FT_Face face = static_cast<FT_Face>(face_);
  Glyph g;
  if (FT_Load_Char(face, code_point, FT_LOAD_RENDER) == 0) {
    const FT_Bitmap& bm = face->glyph->bitmap;
    g.width = static_cast<int>(bm.width);
    g.height = static_cast<int>(bm.rows);
    g.left = face->glyph->bitmap_left;
    g.top = face->glyph->bitmap_top;
    g.advance = static_cast<int>((face->glyph->advance.x + 32) >> 6);
    if (g.width > 0 && g.height > 0) {
      // Shelf packing with a 1 px gap so that neighbours never bleed into each other.
      if (shelf_x_ + g.width + 1 > kAtlasSize) {
        shelf_x_ = 0;
        shelf_y_ += shelf_h_ + 1;
        shelf_h_ = 0;
      }
      if (shelf_y_ + g.height + 1 > kAtlasSize || g.width + 1 > kAtlasSize) return nullptr;
      g.atlas_x = shelf_x_;
      g.atlas_y = shelf_y_;
      for (int row = 0; row < g.height; ++row) {
        const uint8_t* src = bm.buffer + row * bm.pitch;
        std::copy(src, src + g.width,
                  atlas_.data() + static_cast<size_t>(shelf_y_ + row) * kAtlasSize + shelf_x_);
      }
      shelf_x_ += g.width + 1;
      shelf_h_ = std::max(shelf_h_, g.height);
      ++generation_;
    }
  }
  return &glyphs_.emplace(key, g).first->second;
}

int Font::Kerning(uint32_t left, uint32_t right, int pixel_size) {
  if (!has_kerning_ || left == 0) return 0;
  SetSize(std::clamp(pixel_size, 4, 256));
  FT_Face face = static_cast<FT_Face>(face_);
  FT_Vector k = {0, 0};
  if (FT_Get_Kerning(face, FT_Get_Char_Index(face, left), FT_Get_Char_Index(face, right),
                     FT_KERNING_DEFAULT, &k) != 0) {
    return 0;
  }
  return static_cast<int>((k.x + 32) >> 6);
}

int Font::Measure(const std::string& text, int pixel_size) {
  int w = 0;
  uint32_t prev = 0;
  for (uint32_t cp : DecodeUtf8(text)) {
    w += Kerning(prev, cp, pixel_size);
    if (const Glyph* g = Get(cp, pixel_size)) w += g->advance;
    prev = cp;
  }
  return w;
}

int Font::Ascent(int pixel_size) {
  const Glyph* g = Get('H', pixel_size);
  return g ? g->top : pixel_size * 3 / 4;
}

int Font::Descent(int pixel_size) {
  const Glyph* g = Get('g', pixel_size);
  return g ? std::max(0, g->height - g->top) : pixel_size / 4;
}

}  // namespace furrow
