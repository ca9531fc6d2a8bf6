#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "diff/diff_verdict.hpp"
#include "diff/image_diff.hpp"
#include "diff_test_helpers.hpp"

using namespace deform;
using deform_test::ScratchDir;

namespace {
// 40 x 30 RGB image with values in [0, 1); B adds 0.125 to channel 1 of a 5 x 4 block (k = 20
// pixels) at x 10..14, y 7..10. 0.125 and the base values are exact in float, so every error is
// exactly 0.125: mean = 0.125 k / N, RMS = 0.125 sqrt(k / N) with N = 40 * 30 * 3 values.
const int W = 40, H = 30, C = 3, K = 20;
std::vector<float> base() {
  std::vector<float> px(W * H * C);
  for (int i = 0; i < W * H * C; ++i) px[i] = static_cast<float>((i * 37 % 64) / 128.0);
  return px;
}
std::vector<float> changed() {
  std::vector<float> px = base();
  for (int y = 7; y < 11; ++y)
    for (int x = 10; x < 15; ++x) px[(y * W + x) * C + 1] += 0.125f;
  return px;
}
}  // namespace

TEST_CASE("a known change of k pixels gives the closed-form mean, RMS and PSNR") {
  ScratchDir t("diff-image_known");
  deform_test::write_image(t.file("a.exr"), W, H, C, base());
  deform_test::write_image(t.file("b.exr"), W, H, C, changed());
  const ImageDiff d = diff_images(t.file("a.exr"), t.file("b.exr"), 1e-6, 1e-6);
  const double N = W * H * C;
  CHECK(d.size_equal);
  CHECK(d.channels_equal);
  CHECK(d.pixels == W * H);
  CHECK(d.max == 0.125);
  CHECK(d.max_channel == 1);
  CHECK(d.max_x >= 10);
  CHECK(d.max_x <= 14);
  CHECK(d.max_y >= 7);
  CHECK(d.max_y <= 10);
  CHECK(d.mean == Approx(0.125 * K / N).epsilon(1e-12));
  CHECK(d.rms == Approx(0.125 * std::sqrt(K / N)).epsilon(1e-12));
  CHECK(d.psnr == Approx(20 * std::log10(1.0 / (0.125 * std::sqrt(K / N)))).epsilon(1e-12));
  CHECK(d.warn_count == K);
  CHECK(d.fail_count == K);
  // identical images: zero error, infinite PSNR
  const ImageDiff same = diff_images(t.file("a.exr"), t.file("a.exr"), 1e-6, 1e-6);
  CHECK(same.max == 0);
  CHECK(same.rms == 0);
  CHECK(std::isinf(same.psnr));
}

TEST_CASE("thresholds decide pass, warn and fail as idiff does") {
  ScratchDir t("diff-image_thresholds");
  deform_test::write_image(t.file("a.exr"), W, H, C, base());
  deform_test::write_image(t.file("b.exr"), W, H, C, changed());
  DiffThresholds th;  // defaults 1e-6: any change fails
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).exit_code() == 2);
  th.fail = 0.2;
  th.warn = 0.1;  // 0.125 is over warn, under fail
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::warn);
  th.warn = 0.2;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).exit_code() == 0);
  // 20 of 1200 pixels fail (1.67 %): failpercent 2 tolerates them (still a warning), 1 does not
  th.fail = th.warn = 0.1;
  th.failpercent = 2;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::warn);
  th.failpercent = 1;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::fail);
  // hardfail overrides failpercent
  th.failpercent = 50;
  th.hardfail = 0.12;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::fail);
  // hardwarn overrides warnpercent
  th = DiffThresholds();
  th.fail = 1;
  th.warn = 0.1;
  th.warnpercent = 50;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::pass);
  th.hardwarn = 0.12;
  CHECK(diff_paths(t.file("a.exr"), t.file("b.exr"), th).verdict == Verdict::warn);
}

TEST_CASE("image sizes, NaN pixels and unreadable files") {
  ScratchDir t("diff-image_errors");
  deform_test::write_image(t.file("a.exr"), W, H, C, base());
  deform_test::write_image(t.file("small.exr"), W, H - 1, C, std::vector<float>(W * (H - 1) * C, 0.f));
  const DiffReport r = diff_paths(t.file("a.exr"), t.file("small.exr"));
  CHECK(r.verdict == Verdict::fail);
  CHECK(!r.files.at(0).image.size_equal);
  std::vector<float> nanpx = base();
  nanpx[5] = NAN;
  deform_test::write_image(t.file("nan.exr"), W, H, C, nanpx);
  const DiffReport n = diff_paths(t.file("a.exr"), t.file("nan.exr"));
  CHECK(n.files.at(0).image.nan_count == 1);
  CHECK(n.exit_code() == 2);
  t.write("garbage.png", "this is not a png");
  const DiffReport g = diff_paths(t.file("a.exr"), t.file("garbage.png"));
  CHECK(g.exit_code() == 4);
  CHECK_THAT(g.files.at(0).message, Catch::Contains("garbage.png"));
  CHECK_THROWS_AS(diff_images(t.file("a.exr"), t.file("absent.exr"), 0, 0), InputError);
  // PNG (8-bit) through the same path: identical files pass
  deform_test::write_image(t.file("p.png"), 8, 8, 3, std::vector<float>(192, 0.5f));
  CHECK(diff_paths(t.file("p.png"), t.file("p.png")).exit_code() == 0);
}

TEST_CASE("image report JSON has idiff's figures") {
  ScratchDir t("diff-image_json");
  deform_test::write_image(t.file("a.exr"), W, H, C, base());
  deform_test::write_image(t.file("b.exr"), W, H, C, changed());
  const nlohmann::json j = to_json(diff_paths(t.file("a.exr"), t.file("b.exr")));
  CHECK(j["verdict"] == "fail");
  CHECK(j["exit_code"] == 2);
  const auto& f = j["files"][0];
  CHECK(f["kind"] == "image");
  for (const char* key : {"mean", "rms", "psnr", "max", "max_pixel", "warn_count", "fail_count", "verdict"})
    CHECK(f.contains(key));
  CHECK(f["max"].get<double>() == 0.125);
  CHECK(f["max_pixel"][2] == 1);
  CHECK(f["fail_count"] == K);
  const std::string text = to_text(diff_paths(t.file("a.exr"), t.file("b.exr")));
  CHECK_THAT(text, Catch::Contains("max error 0.125") && Catch::Contains("FAIL"));
}

TEST_CASE("EXR data windows: a cropped copy of the written pixels equals the full frame") {
  // A: full 40 x 30 frame, zero except the block x 10..19, y 5..14. B: only that block stored, as a
  // 10 x 10 data window at (10, 5) of the same 40 x 30 display window. Outside a data window the
  // frame is 0, so the two are the same picture.
  ScratchDir t("diff-image_window");
  std::vector<float> full(W * H * C, 0.f), crop(10 * 10 * C);
  for (int y = 5; y < 15; ++y)
    for (int x = 10; x < 20; ++x)
      for (int c = 0; c < C; ++c) {
        const float v = 0.25f + 0.0625f * c + 0.001953125f * (x + y);
        full[(y * W + x) * C + c] = v;
        crop[((y - 5) * 10 + (x - 10)) * C + c] = v;
      }
  deform_test::write_image(t.file("full.exr"), W, H, C, full);
  {
    auto out = OIIO::ImageOutput::create(t.file("crop.exr"));
    OIIO::ImageSpec spec(10, 10, C, OIIO::TypeDesc::FLOAT);
    spec.x = 10;
    spec.y = 5;
    spec.full_x = spec.full_y = 0;
    spec.full_width = W;
    spec.full_height = H;
    out->open(t.file("crop.exr"), spec);
    out->write_image(OIIO::TypeDesc::FLOAT, crop.data());
    out->close();
  }
  const ImageDiff d = diff_images(t.file("full.exr"), t.file("crop.exr"), 1e-6, 1e-6);
  CHECK(d.size_equal);
  CHECK(d.width_b == W);
  CHECK(d.max == 0);
  CHECK(d.pixels == W * H);
  // one changed value inside the crop is found at its frame coordinates
  crop[((12 - 5) * 10 + (17 - 10)) * C + 2] += 0.5f;
  {
    auto out = OIIO::ImageOutput::create(t.file("crop2.exr"));
    OIIO::ImageSpec spec(10, 10, C, OIIO::TypeDesc::FLOAT);
    spec.x = 10;
    spec.y = 5;
    spec.full_width = W;
    spec.full_height = H;
    out->open(t.file("crop2.exr"), spec);
    out->write_image(OIIO::TypeDesc::FLOAT, crop.data());
    out->close();
  }
  const ImageDiff e = diff_images(t.file("full.exr"), t.file("crop2.exr"), 1e-6, 1e-6);
  CHECK(e.max == 0.5);
  CHECK(e.max_x == 17);
  CHECK(e.max_y == 12);
  CHECK(e.max_channel == 2);
  CHECK(e.fail_count == 1);
}

TEST_CASE("PSNR of HDR values is measured against the peak value, as OIIO's compare") {
  // 2 x 1 pixels, 1 channel: A = (4, 0), B = (4, 0.5): rms = 0.5 / sqrt 2, peak = 4
  const ImageDiff d = diff_pixels({4.f, 0.f}, {4.f, 0.5f}, 2, 1, 1, 1e-6, 1e-6);
  CHECK(d.rms == Approx(0.5 / std::sqrt(2.0)));
  CHECK(d.psnr == Approx(20 * std::log10(4.0 / (0.5 / std::sqrt(2.0)))));
  CHECK(d.max_x == 1);
  CHECK(d.warn_count == 1);
}
