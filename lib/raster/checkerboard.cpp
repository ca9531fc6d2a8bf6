#include "raster/checkerboard.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace deform {

Image checkerboard_image(int width, int height, int squares) {
  if (width < 1 || height < 1 || squares < 1 || squares > width)
    throw InternalError("checkerboard_image", std::to_string(width) + " x " + std::to_string(height) + " px with " +
                        std::to_string(squares) + " squares across");
  Image im(width, height);
  const double side = double(width) / double(squares);
  for (int y = 0; y < height; ++y) {
    const double cy = y + 0.5;
    const long row = static_cast<long>(std::floor(cy / side));
    const float v = static_cast<float>(cy / height);  // 0 at the top, 1 at the bottom
    for (int x = 0; x < width; ++x) {
      const double cx = x + 0.5;
      const long col = static_cast<long>(std::floor(cx / side));
      const float u = static_cast<float>(cx / width);  // 0 at the left, 1 at the right
      float* p = im.pixel(x, y);
      if ((row + col) % 2 == 0) {
        p[0] = p[1] = p[2] = 0.06f;
      } else {
        p[0] = 0.95f - 0.45f * u;
        p[1] = 0.55f + 0.4f * v;
        p[2] = 0.5f + 0.45f * u;
      }
      p[3] = 1.0f;
    }
  }
  return im;
}

}  // namespace deform
