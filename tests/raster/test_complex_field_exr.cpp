#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "core/atomic_file.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "raster/complex_field_exr.hpp"
#include "raster_test_util.hpp"

using namespace deform;
using namespace deform::test;

TEST_CASE("complex_colour is HSV with hue = phase and value = |z| / scale") {
  // oracle: the HSV primaries and secondaries at S = V = 1
  const double pi = kPi;
  struct Case {
    double phase;
    float r, g, b;
  };
  for (const Case& k : {Case{0, 1, 0, 0}, Case{pi / 3, 1, 1, 0}, Case{2 * pi / 3, 0, 1, 0}, Case{pi, 0, 1, 1},
                        Case{-2 * pi / 3, 0, 0, 1}, Case{-pi / 3, 1, 0, 1}}) {
    float c[3];
    complex_colour(std::polar(2.0, k.phase), 2.0, c);
    INFO("phase " << k.phase);
    CHECK(c[0] == Approx(k.r).margin(1e-6));
    CHECK(c[1] == Approx(k.g).margin(1e-6));
    CHECK(c[2] == Approx(k.b).margin(1e-6));
  }
  float c[3];
  complex_colour({0.25, 0}, 1.0, c);  // a quarter of the scale: a quarter of the brightness
  CHECK(c[0] == Approx(0.25f));
  complex_colour({7, 0}, 1.0, c);  // above the scale: clamped
  CHECK(c[0] == 1.0f);
}

TEST_CASE("write_complex_field_exr stores re, im, abs, the colour map and the mask") {
  const ScratchDir scratch("raster-complex_field");
  const std::string dir = scratch.string();
  const int w = 5, h = 3;
  std::vector<std::complex<double>> v(w * h);
  std::vector<unsigned char> mask(w * h, 1);
  for (int i = 0; i < w * h; ++i) v[i] = std::complex<double>(0.1 * i - 0.3, 0.05 * (i % 4));
  mask[2] = 0;
  v[2] = std::complex<double>(NAN, 0);  // outside the mask a value may be anything
  write_complex_field_exr(dir + "/k.exr", w, h, v, mask);
  write_complex_field_exr(dir + "/k2.exr", w, h, v, mask);
  CHECK(read_file_bytes(dir + "/k.exr") == read_file_bytes(dir + "/k2.exr"));

  auto in = OIIO::ImageInput::open(dir + "/k.exr");
  REQUIRE(in);
  const OIIO::ImageSpec& s = in->spec();
  REQUIRE(s.nchannels == 7);
  std::vector<std::string> names = s.channelnames;
  auto channel = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    REQUIRE(it != names.end());
    return static_cast<int>(it - names.begin());
  };
  const int re = channel("re"), im = channel("im"), ab = channel("abs"), R = channel("R"), A = channel("A");
  CHECK(s.format == OIIO::TypeDesc::FLOAT);
  std::vector<float> px(w * h * 7);
  REQUIRE(in->read_image(0, 0, 0, 7, OIIO::TypeDesc::FLOAT, px.data()));
  for (int i = 0; i < w * h; ++i) {
    const float* p = px.data() + 7 * i;
    if (!mask[i]) {
      for (int c = 0; c < 7; ++c) CHECK(p[c] == 0.0f);
      continue;
    }
    CHECK(p[re] == float(v[i].real()));
    CHECK(p[im] == float(v[i].imag()));
    CHECK(p[ab] == float(std::abs(v[i])));
    CHECK(p[A] == 1.0f);
  }
  // the largest |z| (pixel 14, z = 1.1 + 0.1i) has phase ~0.09 rad: bright red at the 99th percentile
  CHECK(px[7 * 14 + R] == Approx(1.0f));

  CHECK_THROWS_AS(write_complex_field_exr(dir + "/bad.exr", w, h + 1, v, mask), RuntimeFailure);
  mask[2] = 1;
  CHECK_THROWS_AS(write_complex_field_exr(dir + "/bad.exr", w, h, v, mask), RuntimeFailure);
}

TEST_CASE("field colours: diverging map of Re / Im, sequential map of |z|, in the file as linear") {
  // expected: the published end colours of the maps (Moreland cool-warm, viridis)
  float c[3];
  field_colour({2, 5}, 2, FieldColours::kReal, c);  // Re = +scale: warm end
  CHECK(c[0] == Approx(0.706f));
  CHECK(c[2] == Approx(0.150f));
  field_colour({-9, 5}, 2, FieldColours::kReal, c);  // beyond -scale: clamped to the cool end
  CHECK(c[2] == Approx(0.754f));
  field_colour({5, 0}, 2, FieldColours::kImag, c);  // Im = 0: the neutral middle
  CHECK(c[0] == Approx(0.865f));
  CHECK(c[1] == Approx(0.865f));
  field_colour({0, 0}, 2, FieldColours::kAbs, c);  // viridis starts dark purple ...
  CHECK(c[0] == Approx(0.267f));
  field_colour({0, -2}, 2, FieldColours::kAbs, c);  // ... and ends yellow
  CHECK(c[1] == Approx(0.906f));

  const ScratchDir scratch("raster-complex_field_colours");
  const std::string dir = scratch.string();
  const int w = 101, h = 1;
  std::vector<std::complex<double>> v(w);
  for (int i = 0; i < w; ++i) v[i] = {i - 50.0, 0.0};  // Re from -50 to 50; the 99th percentile of |Re| is 49
  write_complex_field_exr(dir + "/re.exr", w, h, v, std::vector<unsigned char>(w, 1), FieldColours::kReal);
  auto in = OIIO::ImageInput::open(dir + "/re.exr");
  REQUIRE(in);
  std::vector<float> px(w * 7);
  REQUIRE(in->read_image(0, 0, 0, 7, OIIO::TypeDesc::FLOAT, px.data()));
  // R at Re = 0 (pixel 50) is the neutral 0.865 decoded by the sRGB curve (IEC 61966-2-1): 0.71993
  CHECK(px[7 * 50 + 0] == Approx(0.71993).epsilon(1e-4));
  CHECK(px[7 * 100 + 0] == Approx(std::pow((0.706 + 0.055) / 1.055, 2.4)).epsilon(1e-4));
}
