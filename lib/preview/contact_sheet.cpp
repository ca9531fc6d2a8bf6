// Contact sheets (contact_sheet.hpp).
#include "preview/contact_sheet.hpp"

#include <algorithm>
#include <string>
#include <cmath>

#include "core/error.hpp"

namespace deform {
namespace {
constexpr int kGap = 4;  ///< pixels between tiles and around the sheet
}

SheetGrid contact_sheet_grid(int count) {
  SheetGrid g;
  if (count <= 0) return g;
  g.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  while ((g.columns - 1) * (g.columns - 1) >= count) --g.columns;  // exact for perfect squares
  while (g.columns * g.columns < count) ++g.columns;
  g.rows = (count + g.columns - 1) / g.columns;
  return g;
}

int contact_sheet_label_height(int tile_height) { return std::max(14, tile_height / 8); }

void contact_sheet_tile_origin(int count, int w, int h, int i, int& x, int& y) {
  const SheetGrid g = contact_sheet_grid(count);
  const int cell_h = h + contact_sheet_label_height(h) + kGap;
  x = kGap + (i % g.columns) * (w + kGap);
  y = kGap + (i / g.columns) * cell_h;
}

void contact_sheet_size(int count, int w, int h, long& width, long& height) {
  const SheetGrid g = contact_sheet_grid(count);
  width = kGap + static_cast<long>(g.columns) * (w + kGap);
  height = kGap + static_cast<long>(g.rows) * (h + contact_sheet_label_height(h) + kGap);
}

Rgba8Image contact_sheet_canvas(int count, int w, int h) {
  long sw = 0, sh = 0;
  contact_sheet_size(count, w, h, sw, sh);
  if (count < 1 || count > kMaxContactSheetFrames || w < 1 || h < 1 || sw * sh > kMaxContactSheetPixels)
    throw InternalError("contact_sheet_canvas", "a sheet beyond the documented bounds");
  return Rgba8Image(static_cast<int>(sw), static_cast<int>(sh), 255, 255, 255, 255);
}

void place_contact_tile(Rgba8Image& sheet, int count, int i, const Rgba8Image& tile, const std::string& label, bool labelled) {
  const int w = tile.width, h = tile.height;
  long sw = 0, sh = 0;
  contact_sheet_size(count, w, h, sw, sh);
  if (sw != sheet.width || sh != sheet.height || i < 0 || i >= count)
    throw InternalError("place_contact_tile", "a tile of another size than the sheet's, or an index out of range");
  int x0 = 0, y0 = 0;
  contact_sheet_tile_origin(count, w, h, i, x0, y0);
  for (int y = 0; y < h; ++y) std::copy_n(tile.pixel(0, y), 4 * static_cast<size_t>(w), sheet.pixel(x0, y0 + y));
  if (!labelled) return;
  const int label_h = contact_sheet_label_height(h);
  const std::uint8_t ink[3] = {0, 0, 0};
  draw_text(sheet, x0 + 2, y0 + h + label_h - label_h / 5, label, std::max(10, label_h * 3 / 4), ink);
}

Rgba8Image contact_sheet(const std::vector<Rgba8Image>& tiles, const std::vector<std::string>& labels, bool labelled) {
  const int n = static_cast<int>(tiles.size());
  if (n < 1 || labels.size() != tiles.size()) throw InternalError("contact_sheet", "no tiles, or not one label per tile");
  Rgba8Image sheet = contact_sheet_canvas(n, tiles[0].width, tiles[0].height);
  for (int i = 0; i < n; ++i) place_contact_tile(sheet, n, i, tiles[i], labels[i], labelled);
  return sheet;
}

}  // namespace deform
