#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "raster/exr_write.hpp"
#include "raster/image.hpp"
#include "raster_test_util.hpp"

using namespace deform;
using namespace deform::test;

namespace {
// Write raw channels with OpenImageIO directly: the files the reader must understand, made by an
// independent writer.
void oiio_write(const std::string& path, int w, int h, int nc, OIIO::TypeDesc fmt, const float* data,
                bool unassociated = true) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  OIIO::ImageSpec spec(w, h, nc, fmt);
  if (nc == 4 || nc == 2) spec.alpha_channel = nc - 1;
  if (unassociated) spec.attribute("oiio:UnassociatedAlpha", 1);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, data));
  REQUIRE(out->close());
}

void expect_input_error(const std::string& path) {
  try {
    read_image(path);
    FAIL("read_image accepted " << path);
  } catch (const InputError& e) {
    CHECK(e.exit_code() == kExitBadJob);
    CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("read_image premultiplies the unassociated alpha of an 8-bit PNG") {
  const ScratchDir scratch("raster-read_png");
  const std::string dir = scratch.string();
  // values k/255 are exact in 8 bits; premultiplied expectation computed by hand: c * a
  const float px[8] = {255 / 255.f, 102 / 255.f, 0, 51 / 255.f, 10 / 255.f, 20 / 255.f, 30 / 255.f, 1};
  oiio_write(dir + "/a.png", 2, 1, 4, OIIO::TypeDesc::UINT8, px);
  const Image img = read_image(dir + "/a.png");
  REQUIRE(img.width == 2);
  REQUIRE(img.height == 1);
  const float a = 51 / 255.f;
  CHECK(img.rgba[0] == Approx(1.0f * a).margin(1e-6));
  CHECK(img.rgba[1] == Approx(102 / 255.f * a).margin(1e-6));
  CHECK(img.rgba[2] == 0.0f);
  CHECK(img.rgba[3] == Approx(a).margin(1e-6));
  CHECK(img.rgba[4] == Approx(10 / 255.f).margin(1e-6));
  CHECK(img.rgba[7] == 1.0f);
}

TEST_CASE("read_image expands grey to RGB and gives opaque alpha without an alpha channel") {
  const ScratchDir scratch("raster-read_grey");
  const std::string dir = scratch.string();
  const float g[3] = {0, 128 / 255.f, 1};
  oiio_write(dir + "/g.png", 3, 1, 1, OIIO::TypeDesc::UINT8, g, false);
  const Image img = read_image(dir + "/g.png");
  REQUIRE(img.width == 3);
  for (int x = 0; x < 3; ++x) {
    for (int c = 0; c < 3; ++c) CHECK(img.pixel(x, 0)[c] == Approx(g[x]).margin(1e-6));
    CHECK(img.pixel(x, 0)[3] == 1.0f);
  }
  // skimage's camera.png is 8-bit grey, 512 x 512; chelsea is RGB; horse is a silhouette with alpha
  const Image cam = read_image(skimage_image("camera.png"));
  CHECK(cam.width == 512);
  CHECK(cam.height == 512);
  CHECK(cam.pixel(100, 100)[0] == cam.pixel(100, 100)[2]);
  CHECK(cam.pixel(100, 100)[3] == 1.0f);
  const Image cat = read_image(skimage_image("chelsea.png"));
  CHECK(cat.width == 451);
  CHECK(cat.height == 300);
}

TEST_CASE("read_image of skimage's horse premultiplies its partly transparent pixels") {
  // horse.png is RGBA with alpha down to 110/255; the oracle is OpenImageIO's raw unassociated read
  const std::string path = skimage_image("horse.png");
  const Image horse = read_image(path);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  REQUIRE(in);
  REQUIRE(in->spec().nchannels == 4);
  std::vector<float> raw(size_t(horse.width) * horse.height * 4);
  REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, raw.data()));
  int partial = 0;
  for (int i = 0; i < horse.width * horse.height; ++i) {
    const float a = raw[4 * i + 3];
    partial += a < 1.0f;
    for (int c = 0; c < 3; ++c) REQUIRE(horse.rgba[4 * i + c] == Approx(raw[4 * i + c] * a).margin(1e-6));
    REQUIRE(horse.rgba[4 * i + 3] == a);
  }
  CHECK(partial > 0);
}

TEST_CASE("read_image refuses missing, empty, garbage and NaN images with InputError naming the file") {
  const ScratchDir scratch("raster-read_bad");
  const std::string dir = scratch.string();
  expect_input_error(dir + "/missing.png");
  { std::ofstream(dir + "/empty.png"); }
  expect_input_error(dir + "/empty.png");
  { std::ofstream(dir + "/garbage.png") << "this is not a PNG file at all, just text\n"; }
  expect_input_error(dir + "/garbage.png");
  { std::ofstream(dir + "/garbage.exr") << "\x76\x2f\x31\x01 truncated EXR magic"; }
  expect_input_error(dir + "/garbage.exr");
  float px[8] = {0.5f, 0.5f, 0.5f, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1};
  oiio_write(dir + "/nan.exr", 2, 1, 4, OIIO::TypeDesc::FLOAT, px, false);
  expect_input_error(dir + "/nan.exr");
  px[4] = std::numeric_limits<float>::infinity();
  oiio_write(dir + "/inf.exr", 2, 1, 4, OIIO::TypeDesc::FLOAT, px, false);
  expect_input_error(dir + "/inf.exr");
}

TEST_CASE("write_exr is byte-identical across runs and round-trips float and half values") {
  const ScratchDir scratch("raster-exr_roundtrip");
  const std::string dir = scratch.string();
  Image img = read_image(skimage_image("astronaut.png"));
  img.pixel(3, 4)[0] = 0.123456789f;  // not representable in 8 bits
  set_thread_count(1);
  write_exr(dir + "/a.exr", img);
  set_thread_count(2);
  write_exr(dir + "/b.exr", img);  // other thread count for OpenEXR's compression pool, same bytes
  set_thread_count(0);
  CHECK(read_file_bytes(dir + "/a.exr") == read_file_bytes(dir + "/b.exr"));

  ExrOptions full;
  full.half = false;
  write_exr(dir + "/f.exr", img, full);
  const Image f = read_image(dir + "/f.exr");
  REQUIRE(f.width == img.width);
  REQUIRE(f.height == img.height);
  CHECK(f.rgba == img.rgba);  // float is exact

  const Image h = read_image(dir + "/a.exr");
  REQUIRE(h.rgba.size() == img.rgba.size());
  double worst = 0;
  for (size_t i = 0; i < img.rgba.size(); ++i)
    worst = std::max(worst, std::abs(double(h.rgba[i]) - img.rgba[i]) / std::max(1e-3, double(img.rgba[i])));
  CHECK(worst <= 1.0 / 1024);  // half has an 11-bit significand

  // no temporary left behind, fixed metadata
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 3);
  auto in = OIIO::ImageInput::open(dir + "/a.exr");
  REQUIRE(in);
  CHECK(in->spec().get_string_attribute("DateTime") == "1970:01:01 00:00:00");
  CHECK(in->spec().get_string_attribute("Software").empty());
  CHECK(in->spec().get_string_attribute("compression") == "zip");
  CHECK(in->spec().format == OIIO::TypeDesc::HALF);
}

TEST_CASE("write_exr sets the data window inside the display window, and read_image places it back") {
  const ScratchDir scratch("raster-exr_windows");
  const std::string dir = scratch.string();
  Image img(10, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) {
      float* p = img.pixel(x, y);
      p[0] = x * 0.1f, p[1] = y * 0.1f, p[2] = 0.5f, p[3] = 1;
    }
  ExrOptions opt;
  opt.half = false;
  opt.display_width = 40, opt.display_height = 30;
  opt.data_x = 5, opt.data_y = 7;
  write_exr(dir + "/w.exr", img, opt);
  {
    auto in = OIIO::ImageInput::open(dir + "/w.exr");
    REQUIRE(in);
    const OIIO::ImageSpec& s = in->spec();
    CHECK(s.x == 5);
    CHECK(s.y == 7);
    CHECK(s.width == 10);
    CHECK(s.height == 8);
    CHECK(s.full_x == 0);
    CHECK(s.full_y == 0);
    CHECK(s.full_width == 40);
    CHECK(s.full_height == 30);
  }
  const Image back = read_image(dir + "/w.exr");
  REQUIRE(back.width == 40);
  REQUIRE(back.height == 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const bool inside = x >= 5 && x < 15 && y >= 7 && y < 15;
      for (int c = 0; c < 4; ++c)
        REQUIRE(back.pixel(x, y)[c] == (inside ? img.pixel(x - 5, y - 7)[c] : 0.0f));
    }

  // crop_transparent: the data window shrinks to the covered pixels, the display window stays
  Image sparse(50, 40);
  sparse.pixel(12, 30)[3] = 0.25f;
  sparse.pixel(20, 9)[3] = 1.0f;
  ExrOptions crop;
  crop.crop_transparent = true;
  write_exr(dir + "/c.exr", sparse, crop);
  auto in = OIIO::ImageInput::open(dir + "/c.exr");
  REQUIRE(in);
  CHECK(in->spec().x == 12);
  CHECK(in->spec().y == 9);
  CHECK(in->spec().width == 9);
  CHECK(in->spec().height == 22);
  CHECK(in->spec().full_width == 50);
  CHECK(in->spec().full_height == 40);
  const Image cb = read_image(dir + "/c.exr");
  CHECK(cb.rgba == sparse.rgba);
}

TEST_CASE("read_image reads 16-bit grey TIFF and RGB JPEG as stored, normalised to [0,1]") {
  // oracle: OpenImageIO's own float read of the stored channels
  auto raw = [](const std::string& path, int& w, int& h, int& nc) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    w = in->spec().width, h = in->spec().height, nc = in->spec().nchannels;
    std::vector<float> v(size_t(w) * h * nc);
    REQUIRE(in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, v.data()));
    return v;
  };
  int w, h, nc;
  const std::string tif = skimage_image("chessboard_GRAY_U16.tif");
  const std::vector<float> t = raw(tif, w, h, nc);
  REQUIRE(nc == 1);
  const Image ti = read_image(tif);
  REQUIRE(ti.width == w);
  REQUIRE(ti.height == h);
  bool mid_grey = false;  // a 16-bit value that 8 bits could not hold shows the precision is kept
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 3; ++c) REQUIRE(ti.rgba[4 * i + c] == t[i]);
    REQUIRE(ti.rgba[4 * i + 3] == 1.0f);
    mid_grey |= t[i] > 0 && t[i] < 1;
  }
  CHECK(mid_grey);
  const std::string jpg = skimage_image("hubble_deep_field.jpg");
  const std::vector<float> j = raw(jpg, w, h, nc);
  REQUIRE(nc == 3);
  const Image ji = read_image(jpg);
  REQUIRE(ji.width == 1000);
  REQUIRE(ji.height == 872);
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 3; ++c) REQUIRE(ji.rgba[4 * i + c] == j[3 * i + c]);
    REQUIRE(ji.rgba[4 * i + 3] == 1.0f);
  }
}
