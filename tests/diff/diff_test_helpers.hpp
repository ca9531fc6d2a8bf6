#pragma once
// Synthetic images with known differences for the diff tests (scratch folders and grids: tests/support).
#include <OpenImageIO/imageio.h>

#include <string>
#include <vector>

#include "support/grid.hpp"
#include "support/scratch.hpp"

namespace deform_test {

/// Write a float image with OpenImageIO (EXR keeps float values exactly).
inline void write_image(const std::string& path, int w, int h, int c, const std::vector<float>& px) {
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(w, h, c, OIIO::TypeDesc::FLOAT);
  out->open(path, spec);
  out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  out->close();
}

}  // namespace deform_test
