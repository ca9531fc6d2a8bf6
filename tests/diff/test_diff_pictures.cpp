// `deform diff --image`'s pictures against independent oracles: the difference image against
// OpenImageIO's own `idiff -o D -abs [-scale K] A B` (read back by OpenImageIO), the mesh PLY against
// a distance computed here and the palette of core/colour_map.
#include <OpenImageIO/imagebuf.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/colour_map.hpp"
#include "core/error.hpp"
#include "diff/diff_pictures.hpp"
#include "diff/diff_verdict.hpp"
#include "diff_test_helpers.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_writer.hpp"
#include "support/coloured_ply.hpp"

using namespace deform;
using deform_test::ScratchDir;
namespace fs = std::filesystem;

namespace {

/// Pixels of an image read by OpenImageIO as float over its data window, and its windows.
struct Read {
  OIIO::ImageSpec spec;
  std::vector<float> px;
};

Read read_oiio(const std::string& path) {
  OIIO::ImageBuf buf(path);
  REQUIRE(buf.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  Read r;
  r.spec = buf.spec();
  r.px.resize(static_cast<size_t>(r.spec.image_pixels()) * r.spec.nchannels);
  REQUIRE(buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, r.px.data()));
  return r;
}

/// Two RGBA EXR frames with differences of many magnitudes (half storage, as deform's frames), B
/// with a smaller data window than A (as a cropped frame): idiff compares over the union.
void write_frames(const std::string& a, const std::string& b) {
  const int w = 24, h = 16;
  OIIO::ImageSpec sa(w, h, 4, OIIO::TypeDesc::HALF);
  sa.channelnames = {"R", "G", "B", "A"};
  sa.alpha_channel = 3;
  std::vector<float> pa(w * h * 4), pb;
  for (int i = 0; i < w * h * 4; ++i) pa[i] = 0.5f + 0.4f * std::sin(0.37f * i);
  auto out = OIIO::ImageOutput::create(a);
  REQUIRE(out->open(a, sa));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pa.data()));
  out->close();
  OIIO::ImageSpec sb = sa;  // data window [3, 21) x [2, 14) of the same display window
  sb.x = 3, sb.y = 2, sb.width = 18, sb.height = 12;
  sb.full_width = w, sb.full_height = h;
  for (int y = 0; y < sb.height; ++y)
    for (int x = 0; x < sb.width; ++x)
      for (int c = 0; c < 4; ++c) {
        const int i = ((y + 2) * w + x + 3) * 4 + c;
        pb.push_back(pa[i] + (x == 5 && y == 4 ? 0.25f : 1e-3f * std::cos(0.91f * i)));
      }
  out = OIIO::ImageOutput::create(b);
  REQUIRE(out->open(b, sb));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pb.data()));
  out->close();
}

void check_same_as_idiff(const ScratchDir& dir, double scale) {
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  const std::string mine = (dir / "pictures").string(), ref = (dir / "idiff.exr").string();
  const std::string cmd = "/usr/bin/idiff -q -o " + ref + " -abs" + (scale != 1 ? " -scale " + std::to_string(scale) : "") +
                          " " + a + " " + b + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(rc));
  REQUIRE(fs::exists(ref));  // idiff writes the difference whatever its verdict
  const DiffReport r = diff_paths(a, b);
  const std::vector<DiffPicture> pics = write_diff_pictures(r, {mine, scale});
  REQUIRE(pics.size() == 1);
  REQUIRE(pics[0].path == (fs::path(mine) / "a.exr.diff.exr").string());
  const Read d = read_oiio(pics[0].path), o = read_oiio(ref);
  CHECK(d.spec.format == OIIO::TypeDesc::FLOAT);
  CHECK(d.spec.x == o.spec.x);
  CHECK(d.spec.y == o.spec.y);
  CHECK(d.spec.width == o.spec.width);
  CHECK(d.spec.height == o.spec.height);
  CHECK(d.spec.full_width == o.spec.full_width);
  CHECK(d.spec.full_height == o.spec.full_height);
  CHECK(d.spec.channelnames == o.spec.channelnames);
  REQUIRE(d.px.size() == o.px.size());
  double worst = 0;
  for (size_t i = 0; i < d.px.size(); ++i) worst = std::max(worst, double(std::abs(d.px[i] - o.px[i])));
  CHECK(worst == 0.0);  // float |a - b| (times the scale) as OIIO computes it: the same floats
  // and the largest difference is the one planted, scaled
  CHECK(*std::max_element(d.px.begin(), d.px.end()) > 0.2 * scale);
}

}  // namespace

TEST_CASE("diff --image on two EXR frames writes idiff -abs's difference image, and idiff -scale's") {
  const ScratchDir dir("diff-pictures-idiff");
  write_frames((dir / "a.exr").string(), (dir / "b.exr").string());
  SECTION("scale 1") { check_same_as_idiff(dir, 1.0); }
  SECTION("scale 10") { check_same_as_idiff(dir, 10.0); }
}

TEST_CASE("diff --image of a mesh: a moved vertex has the top colour, unmoved vertices the bottom one") {
  const ScratchDir dir("diff-pictures-mesh");
  Eigen::MatrixXd V(9, 3);
  for (int i = 0; i < 9; ++i) V.row(i) << i % 3, i / 3, 0;
  Eigen::MatrixXi F(8, 3);
  int k = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      F.row(k++) << a, a + 1, a + 4;
      F.row(k++) << a, a + 4, a + 3;
    }
  Eigen::MatrixXd W = V;
  W(4, 2) += 0.3;  // the centre vertex lifted by 0.3
  W(2, 0) += 0.1;  // a corner moved by 0.1 within the plane
  fs::create_directories(dir / "A");
  fs::create_directories(dir / "B/sub");
  write_obj((dir / "A/m.obj").string(), V, F);
  fs::create_directories(dir / "A/sub");
  write_obj((dir / "A/sub/m.obj").string(), V, F);
  write_obj((dir / "B/m.obj").string(), W, F);
  write_obj((dir / "B/sub/m.obj").string(), V, F);
  const DiffReport r = diff_paths((dir / "A").string(), (dir / "B").string());
  const Verdict before = r.verdict;
  const std::vector<DiffPicture> pics = write_diff_pictures(r, {(dir / "pics").string(), 1.0});
  CHECK(r.verdict == before);
  REQUIRE(pics.size() == 2);
  CHECK(pics[0].path == (dir / "pics/m.obj.diff.ply").string());
  CHECK(pics[1].path == (dir / "pics/sub/m.obj.diff.ply").string());

  const TriMesh back = read_mesh(pics[0].path);  // deform's reader: the positions of B
  CHECK(back.V == W);
  CHECK(back.F == F);
  const deform_test::PlyVertices pv = deform_test::read_ply_vertices(pics[0].path);
  REQUIRE(pv.count == 9);
  const Rgb8 top = palette_colour(1.0, Palette::kViridis), bottom = palette_colour(0.0, Palette::kViridis);
  const Rgb8 third = palette_colour(0.1 / 0.3, Palette::kViridis);
  for (int i = 0; i < 9; ++i) {
    const double d = (W.row(i) - V.row(i)).norm();  // the displacement, computed here
    CHECK(pv.props.at("distance")[i] == Approx(d).margin(1e-7));
    const Rgb8 want = i == 4 ? top : i == 2 ? third : bottom;
    CHECK(pv.props.at("red")[i] == want[0]);
    CHECK(pv.props.at("green")[i] == want[1]);
    CHECK(pv.props.at("blue")[i] == want[2]);
  }
  REQUIRE(pv.comments.size() == 2);
  CHECK(pv.comments[1].find("FAIL: max displacement 0.3 at vertex 4") != std::string::npos);
  // an unchanged pair: every vertex at the bottom colour, not the palette's middle
  const deform_test::PlyVertices same = deform_test::read_ply_vertices(pics[1].path);
  for (int i = 0; i < 9; ++i) CHECK(same.props.at("green")[i] == bottom[1]);
}

TEST_CASE("diff --image of meshes with different counts colours B by its distance to A's surface") {
  const ScratchDir dir("diff-pictures-counts");
  Eigen::MatrixXd V(3, 3), W(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  W << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25, 0.25, 0.5;  // one vertex 0.5 above the triangle
  Eigen::MatrixXi F(1, 3), G(2, 3);
  F << 0, 1, 2;
  G << 0, 1, 2, 0, 1, 3;
  write_obj((dir / "a.obj").string(), V, F);
  write_obj((dir / "b.obj").string(), W, G);
  const DiffReport r = diff_paths((dir / "a.obj").string(), (dir / "b.obj").string());
  const std::vector<DiffPicture> pics = write_diff_pictures(r, {(dir / "p").string(), 1.0});
  REQUIRE(pics.size() == 1);
  const deform_test::PlyVertices pv = deform_test::read_ply_vertices(pics[0].path);
  CHECK(pv.props.at("distance")[3] == Approx(0.5));
  CHECK(pv.props.at("distance")[0] == 0.0);
}

TEST_CASE("diff --image: images of different sizes get no picture; a file as the folder is refused") {
  const ScratchDir dir("diff-pictures-bad");
  deform_test::write_image((dir / "a.exr").string(), 4, 4, 3, std::vector<float>(48, 0.5f));
  deform_test::write_image((dir / "b.exr").string(), 5, 4, 3, std::vector<float>(60, 0.5f));
  const DiffReport r = diff_paths((dir / "a.exr").string(), (dir / "b.exr").string());
  const std::vector<DiffPicture> pics = write_diff_pictures(r, {(dir / "p").string(), 1.0});
  REQUIRE(pics.size() == 1);
  CHECK(pics[0].path.empty());
  CHECK(pics[0].skipped.find("sizes") != std::string::npos);
  CHECK_THROWS_AS(difference_image((dir / "a.exr").string(), (dir / "b.exr").string()), InputError);
  CHECK_THROWS_AS(prepare_picture_folder((dir / "a.exr").string()), RuntimeFailure);
  CHECK_NOTHROW(prepare_picture_folder((dir / "new/deeper").string()));
  CHECK(fs::is_directory(dir / "new/deeper"));
  CHECK(fs::is_empty(dir / "new/deeper"));  // the probe is removed
}
