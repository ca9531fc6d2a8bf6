// OpenImageIO is the image I/O plugin's (lib/raster/image_io_plugin.hpp), loaded only by a process
// that reads or writes an image: the start, `validate`, a skeletal run and a mesh diff never load it
// (the dynamic loader's own list of the libraries it maps is the oracle), an image job and an image
// diff do, and a missing plugin is a clear failure (exit 1) naming where it was looked for, with
// nothing written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_shell;
using deform_test::ScratchDir;
using nlohmann::json;

namespace {

const std::string kData = DEFORM_DATA "/skinning";

std::string write_job(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(1));
  return path;
}

std::string hand_job(const fs::path& dir) {
  return write_job(dir, {{"kind", "skeletal"},
                         {"rest", kData + "/hand/rest.obj"},
                         {"skeleton", kData + "/hand/skeleton.tgf"},
                         {"handles", kData + "/hand/handles.dmat"},
                         {"poses", {{"dmat", kData + "/hand/pose.dmat"}}},
                         {"output", {{"mesh", (dir / "hand.####.obj").string()}}}});
}

std::string planar_job(const fs::path& dir) {
  const fs::path config = deform_test::kConfigsDir / "horse-cauchy-green.json";
  json j = deform_test::relocated_config(config);
  j["density"] = 32;
  j["supersamples"] = 1;
  j["output"] = {{"image", (dir / "h.####.exr").string()}, {"mesh", (dir / "h.####.obj").string()}};
  return write_job(dir, j);
}

// `deform ARGS` with the loader listing every library it maps (LD_DEBUG=files, on stderr).
CliResult traced(const std::string& args) { return run_shell("LD_DEBUG=files " DEFORM_EXE " " + args); }

bool loads_oiio(const CliResult& r) { return has(r.out, "libOpenImageIO"); }

}  // namespace

TEST_CASE("the start, validate, a skeletal run and a mesh diff do not load OpenImageIO; an image job and diff do") {
  const ScratchDir dir("image-io-plugin-lazy");
  CliResult r = traced("--version");
  REQUIRE(r.code == 0);
  CHECK(has(r.out, "calling init"));  // the trace works: a test that cannot fail otherwise
  CHECK(!loads_oiio(r));
  const std::string hand = hand_job(dir);
  r = traced("-q validate " + hand);
  CHECK(r.code == 0);
  CHECK(!loads_oiio(r));
  r = traced("-q run " + hand + " --frames 1");
  INFO(r.out.substr(0, 2000));
  CHECK(r.code == 0);
  CHECK(!loads_oiio(r));
  const std::string mesh = (dir / "hand.0001.obj").string();
  r = traced("diff " + mesh + " " + mesh);  // a mesh diff
  CHECK(r.code == 0);
  CHECK(!loads_oiio(r));
  r = traced("-q run " + planar_job(dir) + " --frames 1");
  CHECK(r.code == 0);
  CHECK(loads_oiio(r));
  CHECK(has(r.out, "libdeform_image_io.so"));
  const std::string image = (dir / "h.0001.exr").string();
  r = traced("diff " + image + " " + image);  // an image diff
  CHECK(r.code == 0);
  CHECK(loads_oiio(r));
}

TEST_CASE("without the plugin an image job fails with exit 1 naming where it looked, a mesh job runs") {
  const ScratchDir dir("image-io-plugin-missing");
  const std::string missing = (dir / "nowhere/libdeform_image_io.so").string();
  const std::string env = "DEFORM_IMAGE_IO=" + missing + " ";
  CliResult r = run_shell(env + DEFORM_EXE " -q run " + planar_job(dir) + " --frames 1");
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK(has(r.out, "cannot load the image I/O plugin"));
  CHECK(has(r.out, missing + ": not found"));
  CHECK(!fs::exists(dir / "h.0001.exr"));
  r = run_shell(env + DEFORM_EXE " -q run " + hand_job(dir) + " --frames 1");
  CHECK(r.code == 0);
  CHECK(fs::is_regular_file(dir / "hand.0001.obj"));
}
