#pragma once
// Helpers shared by the raster tests (scratch folders, skimage data and grids: tests/support).
#include "raster/image.hpp"
#include "support/grid.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

namespace deform::test {

// The shared helpers the raster tests use by their short names.
using deform_test::GridDiagonals;
using deform_test::grid_faces;
using deform_test::grid_vertices;
using deform_test::ScratchDir;
using deform_test::skimage_image;

/// A w x h image whose every pixel is (r, g, b, a).
inline Image constant_image(int w, int h, float r, float g, float b, float a) {
  Image img(w, h);
  for (int i = 0; i < w * h; ++i) {
    img.rgba[4 * i] = r, img.rgba[4 * i + 1] = g, img.rgba[4 * i + 2] = b, img.rgba[4 * i + 3] = a;
  }
  return img;
}

}  // namespace deform::test
