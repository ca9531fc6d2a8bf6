// The picture outputs of the command line (docs/DESIGN.md section 5): `diff --image` (verdicts and
// exit codes unchanged, bad folders and scales refused), `export weights -o W.ply` (Fig. 2.1
// colours at the handles), `export coords -o DIR` (Cauchy-Green reproduction, |k| = |re + i im|, the
// pictures on g(Omega) of a similarity) and `export derivative` (g' of a similarity is its factor, for
// every method that offers it; the pictures hold PlanarMethod::derivative at the pixel centres).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/colour_map.hpp"
#include "mesh/dmat_io.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_pictures.hpp"
#include "raster/image.hpp"
#include "raster/image_io.hpp"
#include "raster/image_io_plugin.hpp"
#include "support/coloured_ply.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// An EXR as stored (float channels), read through deform's OpenImageIO plugin.
deform::StoredImage read_exr(const fs::path& p) {
  deform::StoredImage s;
  std::string why;
  REQUIRE(deform::image_io_plugin().read_buffer(p.string(), s, why) == deform::ImageIoStatus::kOk);
  return s;
}

float at(const deform::StoredImage& s, int x, int y, int c) {
  return s.data[(static_cast<size_t>(y) * s.width + x) * s.channels + c];
}

/// A 100 x 100 square cage, Cauchy-Green, frame 1 at rest and frame 2 the similarity z -> a z + b.
std::string square_job(const ScratchDir& dir, std::complex<double> a, std::complex<double> b,
                       const std::string& method = "cauchy-green") {
  const std::vector<std::complex<double>> cage{{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  json rest = json::array(), moved = json::array();
  for (const auto& z : cage) {
    rest.push_back({z.real(), z.imag()});
    const std::complex<double> w = a * z + b;
    moved.push_back({w.real(), w.imag()});
  }
  json j = {{"kind", "planar"},
            {"method", method},
            {"cage", {{"points", rest}}},
            {"density", 10},
            {"keys", {{{"frame", 1}, {"cage", rest}}, {{"frame", 2}, {"cage", moved}}}},
            {"output", {{"mesh", (dir / "m.####.obj").string()}}}};
  const fs::path p = dir / (method + "-job.json");
  deform::write_text_atomic(p.string(), j.dump(1));
  return p.string();
}

std::string cache_of(const ScratchDir& dir) { return "--cache " + (dir / "cache").string() + " "; }

}  // namespace

TEST_CASE("diff --image: verdicts, figures and exit codes unchanged; pictures listed in the JSON") {
  const ScratchDir dir("cli-diff-image");
  deform::write_text_atomic((dir / "a.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  deform::write_text_atomic((dir / "b.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0.25\nf 1 2 3\n");
  const std::string ab = (dir / "a.obj").string() + " " + (dir / "b.obj").string();
  for (const char* thresholds : {"", " --warn 0.1 --fail 1", " --fail 1 --warn 1"}) {
    const CliResult plain = run_deform("diff --json " + ab + thresholds);
    const CliResult pic = run_deform("-q diff --json " + ab + thresholds + " --image " + (dir / "p").string());
    CHECK(plain.code == pic.code);
    json jp = json::parse(plain.out), ji = json::parse(pic.out);
    REQUIRE(ji.contains("pictures"));
    CHECK(ji["pictures"][0]["path"] == (dir / "p/a.obj.diff.ply").string());
    ji.erase("pictures");
    CHECK(jp == ji);
  }
  CHECK(run_deform("diff " + ab).code == 2);
  CHECK(run_deform("diff " + ab + " --image " + (dir / "q").string()).code == 2);
  CHECK(fs::exists(dir / "q/a.obj.diff.ply"));
  // the same bytes for one and two threads
  CHECK(run_deform("--threads 1 diff " + ab + " --image " + (dir / "t1").string()).code == 2);
  CHECK(run_deform("--threads 2 diff " + ab + " --image " + (dir / "t2").string()).code == 2);
  CHECK(bytes_of(dir / "t1/a.obj.diff.ply") == bytes_of(dir / "t2/a.obj.diff.ply"));
  // the preview beside each PLY: a 1024-pixel picture, the same bytes for one and two threads, and
  // another picture for a pair where nothing moved (all one colour, and no figure in the caption)
  REQUIRE(fs::exists(dir / "q/a.obj.diff.png"));
  const deform::Image moved = deform::read_image((dir / "q/a.obj.diff.png").string());
  CHECK(moved.width == 1024);
  CHECK(moved.height == 1024);
  CHECK(bytes_of(dir / "t1/a.obj.diff.png") == bytes_of(dir / "t2/a.obj.diff.png"));
  CHECK(run_deform("diff " + (dir / "a.obj").string() + " " + (dir / "a.obj").string() + " --image " +
                   (dir / "same").string()).code == 0);
  CHECK(bytes_of(dir / "same/a.obj.diff.png") != bytes_of(dir / "q/a.obj.diff.png"));
}

TEST_CASE("diff --image refuses a file as the folder, an unmakeable folder and a bad --scale") {
  const ScratchDir dir("cli-diff-image-bad");
  deform::write_text_atomic((dir / "a.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string aa = (dir / "a.obj").string() + " " + (dir / "a.obj").string();
  CliResult r = run_deform("diff " + aa + " --image " + (dir / "a.obj").string());
  CHECK(r.code == 6);
  CHECK(has(r.out, "is a file, not a folder"));
  r = run_deform("diff " + aa + " --image /proc/version/pictures");
  CHECK(r.code == 6);
  CHECK(has(r.out, "--image /proc/version/pictures"));
  r = run_deform("diff " + aa + " --image " + (dir / "p").string() + " --scale 0");
  CHECK(r.code == 5);
  CHECK(has(r.out, "no positive finite factor"));
  CHECK(run_deform("diff " + aa + " --image " + (dir / "p").string() + " --scale nan").code == 5);
  r = run_deform("diff " + aa + " --scale 2");
  CHECK(r.code == 5);
  CHECK(has(r.out, "--image"));
  CHECK_FALSE(fs::exists(dir / "p"));
}

TEST_CASE("export weights -o W.ply: a handle vertex of bone b has bone b's colour; --bone colours one weight") {
  const ScratchDir dir("cli-weights-ply");
  const fs::path config = deform_test::kConfigsDir / "cylinder-twist-lbs.json";
  const std::string job = config.string();
  REQUIRE(run_deform(cache_of(dir) + "export weights " + job + " -o " + (dir / "w.dmat").string()).code == 0);
  REQUIRE(run_deform(cache_of(dir) + "export weights " + job + " -o " + (dir / "w.ply").string()).code == 0);
  REQUIRE(run_deform(cache_of(dir) + "export weights " + job + " --bone 1 -o " + (dir / "w1.ply").string()).code == 0);
  const Eigen::MatrixXd W = deform::read_dmat((dir / "w.dmat").string());
  const Eigen::MatrixXd handles = deform::read_dmat((config.parent_path() / "../data/skinning/cylinder/handles.dmat").string());
  const deform_test::PlyVertices all = deform_test::read_ply_vertices((dir / "w.ply").string());
  const deform_test::PlyVertices one = deform_test::read_ply_vertices((dir / "w1.ply").string());
  REQUIRE(all.count == W.rows());
  REQUIRE(handles.rows() == W.rows());
  long checked = 0;
  const char* channel[3] = {"red", "green", "blue"};
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    const int b = static_cast<int>(handles(v, 0));
    if (b >= 0) {
      const Eigen::Vector3f c = deform::index_colour(b);
      for (int k = 0; k < 3; ++k) CHECK(all.props.at(channel[k])[v] == std::lround(255.0 * c[k]));
      ++checked;
    }
    const deform::Rgb8 c1 = deform::palette_colour(W(v, 1), deform::Palette::kViridis);
    for (int k = 0; k < 3; ++k) CHECK(one.props.at(channel[k])[v] == c1[k]);
    CHECK(one.props.at("weight")[v] == static_cast<float>(W(v, 1)));
    CHECK(all.props.at("weight_0")[v] == static_cast<float>(W(v, 0)));
  }
  CHECK(checked > 0);
  CliResult r = run_deform(cache_of(dir) + "export weights " + job + " --bone 7 -o " + (dir / "w7.ply").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "--bone 7: the skeleton has 2 bones"));
  r = run_deform(cache_of(dir) + "export weights " + job + " --bone 1 -o " + (dir / "w1.dmat").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "give -o a .ply or .png file"));
  CHECK(run_deform(cache_of(dir) + "export rest " + job + " --bone 1 -o " + (dir / "r.obj").string()).code == 2);
  CHECK_FALSE(fs::exists(dir / "w7.ply"));
}

// The colour of a lit pixel is its base colour times one Lambert factor, so its chromaticity (the
// colour divided by its sum) is the base colour's.
Eigen::Vector3d chromaticity(const float* rgba) {
  const Eigen::Vector3d c(rgba[0], rgba[1], rgba[2]);
  return c / std::max(c.sum(), 1e-9);
}

TEST_CASE("export weights -o W.png: the influence fields drawn in their Fig. 2.1 colours, or one bone's weight") {
  const ScratchDir dir("cli-weights-png");
  const std::string job = (deform_test::kConfigsDir / "cylinder-twist-lbs.json").string();
  for (const char* t : {"1", "2"})
    REQUIRE(run_deform(cache_of(dir) + "--threads " + std::string(t) + " export weights " + job + " -o " +
                       (dir / ("w" + std::string(t) + ".png")).string()).code == 0);
  REQUIRE(run_deform(cache_of(dir) + "export weights " + job + " --bone 1 -o " + (dir / "b1.png").string()).code == 0);
  CHECK(bytes_of(dir / "w1.png") == bytes_of(dir / "w2.png"));
  const deform::Image all = deform::read_image((dir / "w1.png").string());
  const deform::Image one = deform::read_image((dir / "b1.png").string());
  REQUIRE(all.width == 1024);
  REQUIRE(one.width == 1024);
  // Where one bone dominates, the pixel has that bone's colour: both bones' colours appear.
  for (int b = 0; b < 2; ++b) {
    const Eigen::Vector3f c = deform::index_colour(b);
    const Eigen::Vector3d want = c.cast<double>() / c.sum();
    long near = 0;
    for (size_t i = 0; i < all.rgba.size(); i += 4)
      if ((chromaticity(&all.rgba[i]) - want).norm() < 0.01) ++near;
    INFO("bone " << b);
    CHECK(near > 1000);
  }
  // One bone's weight in viridis: its ends (weight 0 and 1) both appear.
  for (double w : {0.0, 1.0}) {
    const Eigen::Vector3f c = deform::palette_colour_float(w, deform::Palette::kViridis);
    const Eigen::Vector3d want = c.cast<double>() / c.sum();
    long near = 0;
    for (size_t i = 0; i < one.rgba.size(); i += 4)
      if ((chromaticity(&one.rgba[i]) - want).norm() < 0.01) ++near;
    INFO("weight " << w);
    CHECK(near > 1000);
  }
}

TEST_CASE("export coords -o DIR: re, im, |k_j| of several functions reproduce z; on g(Omega) of a similarity") {
  const ScratchDir dir("cli-coords-pictures");
  const std::string job = square_job(dir, 2.0, {10, 5});
  const fs::path out = dir / "k";
  REQUIRE(run_deform(cache_of(dir) + "export coords " + job + " --function 0,1,2,3 --frame 2 --resolution 32 -o " +
                     out.string()).code == 0);
  const std::complex<double> cage[4] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  deform::StoredImage re[4], im[4], ab[4], re2[4], im2[4], ab2[4];
  for (int j = 0; j < 4; ++j) {
    const std::string k = "k" + std::to_string(j);
    re[j] = read_exr(out / (k + "_re.exr"));
    im[j] = read_exr(out / (k + "_im.exr"));
    ab[j] = read_exr(out / (k + "_abs.exr"));
    re2[j] = read_exr(out / (k + "_re_frame2.exr"));
    im2[j] = read_exr(out / (k + "_im_frame2.exr"));
    ab2[j] = read_exr(out / (k + "_abs_frame2.exr"));
    REQUIRE(re[j].width == 32);
    REQUIRE(re[j].channel_names == std::vector<std::string>{"Y", "mask"});
    REQUIRE(re2[j].width == 32);
  }
  const double step = 100.0 / 32;
  long inside = 0, warped = 0;
  for (int y = 1; y < 31; ++y)
    for (int x = 1; x < 31; ++x) {
      if (at(re[0], x, y, 1) != 1.0f) continue;
      ++inside;
      // linear reproduction of the Cauchy-Green coordinates: sum_j k_j = 1, sum_j k_j z_j = z
      const std::complex<double> z((x + 0.5) * step, (y + 0.5) * step);
      std::complex<double> one = 0, zz = 0;
      for (int j = 0; j < 4; ++j) {
        const std::complex<double> k(at(re[j], x, y, 0), at(im[j], x, y, 0));
        one += k;
        zz += k * cage[j];
        CHECK(at(ab[j], x, y, 0) == Approx(std::abs(k)).epsilon(1e-6));
      }
      CHECK(std::abs(one - 1.0) < 1e-5);
      CHECK(std::abs(zz - z) < 1e-3);
      // g(z) = 2 z + (10, 5) maps the source grid onto the deformed grid pixel for pixel
      if (at(re2[0], x, y, 1) != 1.0f) continue;
      ++warped;
      for (int j = 0; j < 4; ++j) {
        CHECK(at(re2[j], x, y, 0) == Approx(at(re[j], x, y, 0)).margin(1e-5));
        CHECK(at(im2[j], x, y, 0) == Approx(at(im[j], x, y, 0)).margin(1e-5));
        CHECK(at(ab2[j], x, y, 0) == Approx(std::hypot(at(re2[j], x, y, 0), at(im2[j], x, y, 0))).epsilon(1e-6));
      }
    }
  CHECK(inside > 700);
  CHECK(warped > 700);
  // |k_j| of the pictures is |re + i im| of the one-file export's channels
  REQUIRE(run_deform(cache_of(dir) + "export coords " + job + " --function 2 --resolution 32 -o " +
                     (dir / "k2.exr").string()).code == 0);
  const deform::StoredImage exr = read_exr(dir / "k2.exr");
  auto channel = [&](const char* name) {  // EXR stores its channels in its own order
    const auto it = std::find(exr.channel_names.begin(), exr.channel_names.end(), name);
    REQUIRE(it != exr.channel_names.end());
    return static_cast<int>(it - exr.channel_names.begin());
  };
  const int cre = channel("re"), cim = channel("im");
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const double r = at(exr, x, y, cre), i = at(exr, x, y, cim);
      CHECK(at(ab[2], x, y, 0) == Approx(std::sqrt(r * r + i * i)).epsilon(1e-6).margin(1e-9));
      CHECK(at(re[2], x, y, 0) == at(exr, x, y, cre));
      CHECK(at(im[2], x, y, 0) == at(exr, x, y, cim));
    }
  // one thread or two: the same bytes
  const fs::path t1 = dir / "t1", t2 = dir / "t2";
  REQUIRE(run_deform("--threads 1 " + cache_of(dir) + "export coords " + job + " --function 1 --frame 2 --resolution 32 -o " + t1.string()).code == 0);
  REQUIRE(run_deform("--threads 2 " + cache_of(dir) + "export coords " + job + " --function 1 --frame 2 --resolution 32 -o " + t2.string()).code == 0);
  for (const char* f : {"k1_re.exr", "k1_abs_frame2.exr"}) CHECK(bytes_of(t1 / f) == bytes_of(t2 / f));
  // and the difference image of two float EXRs: same bytes too
  const std::string pair = (out / "k0_re.exr").string() + " " + (out / "k1_re.exr").string();
  CHECK(run_deform("--threads 1 diff " + pair + " --image " + (dir / "d1").string()).code == 2);
  CHECK(run_deform("--threads 2 diff " + pair + " --image " + (dir / "d2").string()).code == 2);
  CHECK(bytes_of(dir / "d1/k0_re.exr.diff.exr").size() > 100);
  CHECK(bytes_of(dir / "d1/k0_re.exr.diff.exr") == bytes_of(dir / "d2/k0_re.exr.diff.exr"));
}

TEST_CASE("export coords pictures: bad function lists and frames are refused with exit 2") {
  const ScratchDir dir("cli-coords-pictures-bad");
  const std::string job = square_job(dir, 2.0, {10, 5});
  const std::string base = cache_of(dir) + "export coords " + job + " --resolution 16 ";
  CliResult r = run_deform(base + "--function 0,9 -o " + (dir / "a").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "--function 9: the job has 4 cage vertices"));
  CHECK_FALSE(fs::exists(dir / "a"));
  r = run_deform(base + "--function 0,,1 -o " + (dir / "b").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "no function index or list"));
  r = run_deform(base + "--function 0 --frame 3 -o " + (dir / "c").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "--frame 3: the job's frames are 1..2"));
  CHECK_FALSE(fs::exists(dir / "c"));
  r = run_deform(base + "--function 0,1 -o " + (dir / "d.exr").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "give -o a folder"));
  CHECK(run_deform(base + "--function 0 --frame 2 -o " + (dir / "e.exr").string()).code == 2);
  // a folder export: a file in the folder's place is refused and left alone, an existing folder is fine
  deform::write_text_atomic((dir / "f.txt").string(), "keep");
  r = run_deform(base + "--function 0 -o " + (dir / "f.txt").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "exists and is not a folder"));
  CHECK(bytes_of(dir / "f.txt") == "keep");
  fs::create_directories(dir / "g");
  CHECK(run_deform(base + "--function 0 -o " + (dir / "g").string()).code == 0);
  CHECK(fs::exists(dir / "g/k0_re.exr"));
  r = run_deform(base + "--function 0 -o " + fs::path(job).parent_path().string() + "/../" +
                 fs::path(job).parent_path().filename().string() + "/" + fs::path(job).filename().string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "exists and is not a folder"));
}

TEST_CASE("export derivative: |g'| and arg g' of a similarity key are its factor's modulus and angle") {
  const ScratchDir dir("cli-derivative");
  const std::complex<double> a = std::polar(1.5, 0.4);
  for (const char* method : {"cauchy-green", "szego"}) {
    const std::string job = square_job(dir, a, {30, -20}, method);
    const fs::path out = dir / method;
    REQUIRE(run_deform(cache_of(dir) + "export derivative " + job + " --frame 2 --resolution 32 -o " + out.string()).code == 0);
    const deform::StoredImage ab = read_exr(out / "abs_derivative_frame2.exr");
    const deform::StoredImage arg = read_exr(out / "arg_derivative_frame2.exr");
    long n = 0;
    for (int y = 2; y < 30; ++y)
      for (int x = 2; x < 30; ++x) {
        if (at(ab, x, y, 1) != 1.0f) continue;
        ++n;
        CHECK(at(ab, x, y, 0) == Approx(1.5).margin(1e-4));
        CHECK(at(arg, x, y, 0) == Approx(0.4).margin(1e-4));
      }
    CHECK(n > 600);
    // frame 1 is the rest cage: g' = 1
    REQUIRE(run_deform(cache_of(dir) + "export derivative " + job + " --resolution 32 -o " + out.string()).code == 0);
    const deform::StoredImage rest = read_exr(out / "abs_derivative_frame1.exr");
    CHECK(at(rest, 16, 16, 0) == Approx(1.0).margin(1e-4));
  }
  CliResult r = run_deform(cache_of(dir) + "export derivative " + square_job(dir, a, {0, 0}) + " --frame 0 -o " + (dir / "n").string());
  CHECK(r.code == 2);
  CHECK(has(r.out, "--frame 0"));
}

namespace {

json points_json(const std::vector<std::complex<double>>& z) {
  json a = json::array();
  for (const auto& p : z) a.push_back({p.real(), p.imag()});
  return a;
}

/// A p2p job on the 100 x 100 square: frame 1 at rest, frame 2 the controls moved by z -> a z + b.
std::string p2p_square_job(const ScratchDir& dir, std::complex<double> a, std::complex<double> b) {
  const std::vector<std::complex<double>> controls{{20, 20}, {80, 30}, {50, 70}, {25, 75}};
  std::vector<std::complex<double>> moved;
  for (const auto& c : controls) moved.push_back(a * c + b);
  json j = {{"kind", "planar"},
            {"method", "p2p"},
            {"cage", {{"points", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}},
            {"controls", points_json(controls)},
            {"density", 10},
            {"keys", {{{"frame", 1}, {"controls", points_json(controls)}}, {{"frame", 2}, {"controls", points_json(moved)}}}},
            {"output", {{"mesh", (dir / "p2p.####.obj").string()}}}};
  const fs::path p = dir / "p2p-job.json";
  deform::write_text_atomic(p.string(), j.dump(1));
  return p.string();
}

/// PlanarMethod::derivative of a job's frame at points, through the library (the export's own source).
Eigen::VectorXcd method_derivative(const std::string& job_file, int frame, const Eigen::VectorXcd& points) {
  const json j = deform_test::read_json(job_file);
  const deform::Job job = deform::parse_job(j.dump(), job_file, fs::path(job_file).parent_path().string());
  deform::PlanarInputs in = deform::load_planar_inputs(job);
  deform::Blob cached;
  // one point inside (the centroid of the first three vertices: inside every cage used here)
  in.method->precompute(Eigen::VectorXcd::Constant(1, (in.cage.z[0] + in.cage.z[1] + in.cage.z[2]) / 3.0), cached);
  json summary;
  in.method->load(cached, summary);
  return in.method->derivative(points, frame);
}

struct DerivativePictures {
  deform::StoredImage ab, arg;
  deform::PictureGrid grid;
  long inside = 0;      ///< pixels of mask 1
  bool finite = true;   ///< every value inside the mask finite
};

DerivativePictures export_derivative(const ScratchDir& dir, const std::string& job, int frame, int resolution,
                                     const std::vector<std::complex<double>>& cage) {
  const fs::path out = dir / ("d-" + fs::path(job).stem().string());
  const CliResult r = run_deform(cache_of(dir) + "export derivative " + job + " --frame " + std::to_string(frame) +
                                 " --resolution " + std::to_string(resolution) + " -o " + out.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  DerivativePictures d;
  const std::string suffix = "_frame" + std::to_string(frame) + ".exr";
  d.ab = read_exr(out / ("abs_derivative" + suffix));
  d.arg = read_exr(out / ("arg_derivative" + suffix));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& z : cage) x0 = std::min(x0, z.real()), x1 = std::max(x1, z.real()), y0 = std::min(y0, z.imag()), y1 = std::max(y1, z.imag());
  d.grid = deform::picture_grid(x0, x1, y0, y1, resolution);
  REQUIRE(d.ab.width == d.grid.width);
  REQUIRE(d.ab.height == d.grid.height);
  for (int y = 0; y < d.ab.height; ++y)
    for (int x = 0; x < d.ab.width; ++x)
      if (at(d.ab, x, y, 1) == 1.0f) {
        ++d.inside;
        d.finite = d.finite && std::isfinite(at(d.ab, x, y, 0)) && std::isfinite(at(d.arg, x, y, 0));
      }
  return d;
}

/// The pictures at some pixels inside against derivative() at their centres (float pictures: 1e-6).
void check_against_method(const DerivativePictures& d, const std::string& job, int frame,
                          const std::vector<std::pair<int, int>>& pixels) {
  Eigen::VectorXcd z(static_cast<Eigen::Index>(pixels.size()));
  for (size_t i = 0; i < pixels.size(); ++i)
    z[static_cast<Eigen::Index>(i)] = d.grid.origin + d.grid.step * std::complex<double>(pixels[i].first, pixels[i].second);
  const Eigen::VectorXcd g = method_derivative(job, frame, z);
  for (size_t i = 0; i < pixels.size(); ++i) {
    const auto [x, y] = pixels[i];
    INFO("pixel " << x << ", " << y);
    REQUIRE(at(d.ab, x, y, 1) == 1.0f);
    CHECK(at(d.ab, x, y, 0) == Approx(std::abs(g[static_cast<Eigen::Index>(i)])).epsilon(1e-6));
    CHECK(at(d.arg, x, y, 0) == Approx(std::arg(g[static_cast<Eigen::Index>(i)])).margin(1e-6));
  }
}

}  // namespace

TEST_CASE("export derivative of p2p, conformal and riemann jobs: the pictures hold derivative(), a similarity's factor") {
  const ScratchDir dir("cli-derivative-methods");
  const std::vector<std::complex<double>> square{{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  const std::complex<double> a = std::polar(1.5, 0.4);
  const std::vector<std::pair<int, int>> pixels{{5, 7}, {16, 16}, {25, 11}, {9, 27}};
  SECTION("p2p and conformal: controls or the target cage moved by z -> a z + b, g' = a") {
    json conformal = deform_test::read_json(square_job(dir, a, {30, -20}, "conformal"));
    conformal["refine"] = {{"mode", "uniform"}, {"pieces", 16}};
    const std::string conformal_job = (dir / "conformal-job.json").string();
    deform::write_text_atomic(conformal_job, conformal.dump(1));
    for (const std::string& job : {p2p_square_job(dir, a, {30, -20}), conformal_job}) {
      INFO(job);
      const DerivativePictures d = export_derivative(dir, job, 2, 32, square);
      CHECK(d.inside > 900);
      CHECK(d.finite);
      for (int y = 2; y < 30; ++y)
        for (int x = 2; x < 30; ++x) {
          if (at(d.ab, x, y, 1) != 1.0f) continue;
          CHECK(at(d.ab, x, y, 0) == Approx(1.5).margin(1e-6));
          CHECK(at(d.arg, x, y, 0) == Approx(0.4).margin(1e-6));
        }
      check_against_method(d, job, 2, pixels);
    }
  }
  SECTION("riemann: an L onto an L 1.5 times larger (configs/l-to-l-riemann.json) is the similarity, g' = 1.5") {
    json l = deform_test::read_json(deform_test::kConfigsDir / "l-to-l-riemann.json");
    l["output"] = {{"mesh", (dir / "l.####.obj").string()}};
    const std::string job = (dir / "l-job.json").string();
    deform::write_text_atomic(job, l.dump(1));
    const std::vector<std::complex<double>> L{{100, 100}, {300, 100}, {300, 200}, {200, 200}, {200, 300}, {100, 300}};
    const DerivativePictures d = export_derivative(dir, job, 1, 32, L);
    CHECK(d.inside > 600);
    CHECK(d.finite);
    // the two Riemann maps' corner singularities cancel in the similarity, up to the fits' errors
    double worst = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x)
        if (at(d.ab, x, y, 1) == 1.0f) worst = std::max(worst, std::abs(double(at(d.ab, x, y, 0)) - 1.5));
    CHECK(worst < 1e-4);  // measured: 1.5 to the float pictures' precision at every pixel
    check_against_method(d, job, 1, {{3, 3}, {5, 20}, {20, 5}, {14, 14}});
    // one thread or two: the same bytes
    for (const char* t : {"1", "2"})
      REQUIRE(run_deform("--threads " + std::string(t) + " " + cache_of(dir) + "export derivative " + job +
                         " --resolution 32 -o " + (dir / ("t" + std::string(t))).string()).code == 0);
    CHECK(bytes_of(dir / "t1/abs_derivative_frame1.exr") == bytes_of(dir / "t2/abs_derivative_frame1.exr"));
    CHECK(bytes_of(dir / "t1/arg_derivative_frame1.exr") == bytes_of(dir / "t2/arg_derivative_frame1.exr"));
  }
  SECTION("riemann inverse: the disk onto the L (configs/disk-to-l-riemann.json)") {
    json disk = deform_test::read_json(deform_test::kConfigsDir / "disk-to-l-riemann.json");
    disk["output"] = {{"mesh", (dir / "disk.####.obj").string()}};
    const std::string job = (dir / "disk-job.json").string();
    deform::write_text_atomic(job, disk.dump(1));
    std::vector<std::complex<double>> cage;
    for (const auto& p : disk["cage"]["points"]) cage.emplace_back(p[0].get<double>(), p[1].get<double>());
    const DerivativePictures d = export_derivative(dir, job, 1, 24, cage);
    CHECK(d.inside > 350);
    CHECK(d.finite);
    check_against_method(d, job, 1, {{12, 12}, {6, 10}, {17, 15}});
  }
}

TEST_CASE("export derivative of a harmonic or mls job: exit 2 at /method, naming the methods that offer it") {
  const ScratchDir dir("cli-derivative-refused");
  for (const char* config : {"horse-mls.json", "bar-triangle-harmonic.json"}) {
    INFO(config);
    const std::string job = (deform_test::kConfigsDir / config).string();
    const CliResult r = run_deform(cache_of(dir) + "export derivative " + job + " --resolution 16 -o " + (dir / "m").string());
    CHECK(r.code == 2);
    CHECK(has(r.out, config + std::string(": /method: export derivative: method '")));
    CHECK(has(r.out, "offers no derivative g' of its map"));
    CHECK(has(r.out, "cauchy-green, szego, p2p, conformal and riemann offer it"));
    CHECK_FALSE(fs::exists(dir / "m"));
  }
}
