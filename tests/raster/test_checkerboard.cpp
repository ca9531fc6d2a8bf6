// The generated checkerboard (raster/checkerboard.hpp) against its definition, read off the pixels:
// runs of one colour along a row and a column are whole squares of the stated side, neighbours
// alternate, the top-left square is dark, every pixel is opaque, and the bytes repeat.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "raster/checkerboard.hpp"

using namespace deform;

namespace {
bool dark(const Image& im, int x, int y) { return im.pixel(x, y)[0] < 0.1f; }

// Lengths of the runs of one colour along row y (along_x) or column x.
std::vector<int> runs(const Image& im, int at, bool along_x) {
  std::vector<int> r;
  const int n = along_x ? im.width : im.height;
  bool last = !dark(im, along_x ? 0 : at, along_x ? at : 0);
  for (int i = 0; i < n; ++i) {
    const bool d = dark(im, along_x ? i : at, along_x ? at : i);
    if (r.empty() || d != last) r.push_back(0);
    ++r.back();
    last = d;
  }
  return r;
}
}  // namespace

TEST_CASE("a checkerboard has n squares of side width / n across, alternating, dark at the top left, opaque") {
  const Image im = checkerboard_image(200, 130, 10);  // squares of 20 px: 10 across, 6.5 down
  REQUIRE(im.width == 200);
  REQUIRE(im.height == 130);
  CHECK(dark(im, 0, 0));
  CHECK(!dark(im, 20, 0));
  CHECK(!dark(im, 0, 20));
  CHECK(dark(im, 20, 20));
  for (int y : {0, 19, 20, 77, 129}) CHECK(runs(im, y, true) == std::vector<int>(10, 20));
  for (int x : {0, 45, 199}) CHECK(runs(im, x, false) == std::vector<int>{20, 20, 20, 20, 20, 20, 10});
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const float* p = im.pixel(x, y);
      REQUIRE(p[3] == 1.0f);
      for (int c = 0; c < 3; ++c) REQUIRE((p[c] > 0 && p[c] <= 1));
      if (dark(im, x, y)) REQUIRE((p[0] == p[1] && p[1] == p[2]));
    }
  // Light squares shade: warmer (more red) at the left, brighter green at the bottom.
  CHECK(im.pixel(30, 5)[0] > im.pixel(190, 5)[0]);
  CHECK(im.pixel(30, 125)[1] > im.pixel(30, 5)[1]);
  CHECK(checkerboard_image(200, 130, 10).rgba == im.rgba);
}

TEST_CASE("a checkerboard whose side does not divide the width cuts its squares at pixel centres") {
  const Image im = checkerboard_image(10, 3, 3);  // side 10/3: centres 0.5-2.5, 3.5-6.5, 7.5-9.5
  CHECK(runs(im, 0, true) == std::vector<int>{3, 4, 3});
  const Image one = checkerboard_image(7, 7, 7);  // 1-pixel squares: every neighbour differs
  for (int y = 0; y + 1 < 7; ++y)
    for (int x = 0; x + 1 < 7; ++x) {
      CHECK(dark(one, x, y) != dark(one, x + 1, y));
      CHECK(dark(one, x, y) != dark(one, x, y + 1));
    }
}

TEST_CASE("checkerboard_image refuses arguments outside its contract as an internal error") {
  CHECK_THROWS_AS(checkerboard_image(0, 10, 1), InternalError);
  CHECK_THROWS_AS(checkerboard_image(10, 0, 1), InternalError);
  CHECK_THROWS_AS(checkerboard_image(10, 10, 0), InternalError);
  CHECK_THROWS_AS(checkerboard_image(10, 10, 11), InternalError);
}
