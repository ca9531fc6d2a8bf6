#pragma once
// A contact sheet: the pictures of a sequence's frames in a grid, each labelled with its frame
// number (`deform preview --contact-sheet`).
#include <vector>

#include "raster/png_file.hpp"

namespace deform {

/// Frames on one sheet at most: `deform preview` refuses a larger sheet before it renders anything
/// (a sheet of 100,000 frames would be a picture of gigapixels; pick a range or a step: 1-100000x100).
constexpr int kMaxContactSheetFrames = 1024;

/// The grid of a sheet of `count` frames: ceil(sqrt(count)) columns, as many rows as needed.
struct SheetGrid {
  int columns = 0, rows = 0;
};
SheetGrid contact_sheet_grid(int count);

/// Pixels of the label strip under each tile for tiles `tile_height` high: max(14, tile_height / 8).
int contact_sheet_label_height(int tile_height);

/// Pixels of a sheet at most (width x height; 32 Mpixel = 128 MB): with kMaxContactSheetFrames,
/// what bounds a sheet. 1024 tiles of 128 x 128 fit, 1024 of 256 x 256 do not.
constexpr long kMaxContactSheetPixels = 32L << 20;

/// The sheet's size for `count` tiles of w x h (as contact_sheet lays them out).
void contact_sheet_size(int count, int w, int h, long& width, long& height);

/// A white sheet for `count` tiles of w x h, to be filled with place_contact_tile (so that a long
/// sequence's tiles need not be held at once).
/// @throws InternalError beyond kMaxContactSheetFrames or kMaxContactSheetPixels (callers check first)
Rgba8Image contact_sheet_canvas(int count, int w, int h);

/// Copy tile `i` of `count` into its cell of `sheet` and draw its label under it.
/// @throws InternalError for a tile of another size than the sheet was made for
void place_contact_tile(Rgba8Image& sheet, int count, int i, const Rgba8Image& tile, const std::string& label,
                        bool labelled = true);

/// Tiles in a grid (row by row, in the order given) on a white sheet, 4 pixels apart, each with its
/// label (black text in a strip below the tile). Tile (i) sits at column i % columns, row i / columns.
///
/// @param tiles   1 .. kMaxContactSheetFrames pictures of one size
/// @param labels  one per tile (the frame numbers)
/// @param labelled  false: no text (the same layout; tests compare the two)
/// @throws InternalError for mismatched sizes or counts; RuntimeFailure if a label cannot be drawn
Rgba8Image contact_sheet(const std::vector<Rgba8Image>& tiles, const std::vector<std::string>& labels, bool labelled = true);

/// Where tile `i` of a sheet of `count` tiles of size w x h lands: its top-left corner.
void contact_sheet_tile_origin(int count, int w, int h, int i, int& x, int& y);

}  // namespace deform
