// `deform preview` end to end: PNG frames and a contact sheet of a skeletal run, the same bytes for
// --threads 1 and 2; colouring by distance to another run and by an influence field; a planar frame
// by |f'| and by its conformal distortion, and a PLY planar frame textured as its OBJ; and each bad
// input's exit code and message (nothing written on a refusal).
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using namespace deform_test;
using nlohmann::json;

namespace {

std::string bytes(const fs::path& p) { return deform::read_file_bytes(p.string()); }

/// cylinder-twist-lbs run for frames 1-3 into `dir`; @return the job file
std::string run_cylinder(const fs::path& dir) {
  const std::string job = write_config_copy(relocated_config(kConfigsDir / "cylinder-twist-lbs.json"), {{"mesh", "x.obj"}}, dir, "frame");
  const CliResult r = run_deform("-q run '" + job + "' --frames 1-3 --cache '" + (dir / "cache").string() + "'");
  INFO(r.out);
  REQUIRE(r.code == 0);
  return job;
}

}  // namespace

TEST_CASE("preview: frames and a contact sheet, the same bytes for 1 and 2 threads") {
  const fs::path dir = fresh_dir("cli-preview");
  const std::string job = run_cylinder(dir);
  const std::string cache = " --cache '" + (dir / "cache").string() + "'";
  for (const char* threads : {"1", "2"}) {
    const std::string out = (dir / (std::string("t") + threads)).string();
    const CliResult r = run_deform(std::string("-q --threads ") + threads + " preview '" + job + "' --frames 1-3 --size 160x120 --edges"
                                   " --camera 30,20 -o '" + out + "/p.####.png' --contact-sheet '" + out + "/sheet.png' --tile 64x48" + cache);
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  for (const char* f : {"p.0001.png", "p.0002.png", "p.0003.png", "sheet.png"}) {
    REQUIRE(fs::exists(dir / "t1" / f));
    CHECK(bytes(dir / "t1" / f) == bytes(dir / "t2" / f));
  }
  CHECK(bytes(dir / "t1" / "p.0001.png") != bytes(dir / "t1" / "p.0003.png"));  // the twist shows
  // Coloured by the distance to another run (itself: 0 everywhere) and by bone 0's influence field.
  for (const std::string colour : {"distance:" + (dir / "frame.####.obj").string(), std::string("influence:0"), std::string("edge-ratio")}) {
    const CliResult r = run_deform("-q preview '" + job + "' --frames 2 --size 96x96 --colour-by '" + colour + "' -o '" +
                                   (dir / "c.png").string() + "'" + cache);
    INFO(colour << "\n" << r.out);
    CHECK(r.code == 0);
    CHECK(fs::exists(dir / "c.png"));
    fs::remove(dir / "c.png");
  }
}

TEST_CASE("preview: bad inputs get exit 2 and a message naming the problem; nothing is written") {
  const fs::path dir = fresh_dir("cli-preview-bad");
  const std::string job = run_cylinder(dir);
  const std::string cache = " --cache '" + (dir / "cache").string() + "'";
  const auto refused = [&](const std::string& args, const std::string& says) {
    const CliResult r = run_deform("-q preview '" + job + "' " + args + cache);
    INFO(args << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, says));
  };
  refused("--frames 1-3", "nothing to write");
  refused("--frames 1-3 -o '" + (dir / "one.png").string() + "'", "need a frame token");
  refused("--frames 1 -o /proc/deform-no-such/p.png", "cannot write into /proc/deform-no-such");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --camera 0,0,1,1e6,1e6,0", "the camera sees no face");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --size 0x10", "--size 0x10");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --size 99999x10", "--size 99999x10");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --camera 1,2,0", "zoom");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --colour-by curvature", "offers none, distance:FILE, edge-ratio, influence:ARG");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --colour-by influence:99", "influence:99");
  refused("--frames 1 -o '" + (dir / "p.png").string() + "' --range 2,1", "--range 2,1");
  refused("--frames 4 -o '" + (dir / "p.png").string() + "'", "frame.0004.obj");  // not written: the run stopped at 3
  CHECK(!fs::exists(dir / "p.png"));
  CHECK(!fs::exists(dir / "one.png"));
}

TEST_CASE("preview: a contact sheet of 100,000 frames is refused before any work") {
  const fs::path dir = fresh_dir("cli-preview-sheet");
  json j = relocated_config(kConfigsDir / "cylinder-twist-lbs.json");
  j["poses"]["keys"][2]["frame"] = 100000;
  const std::string job = write_config_copy(j, {{"mesh", "x.obj"}}, dir, "frame");
  const CliResult r = run_deform("-q preview '" + job + "' --contact-sheet '" + (dir / "sheet.png").string() + "' --cache '" +
                                 (dir / "cache").string() + "'");
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(has(r.out, "100000 frames; a sheet holds at most 1024"));
  CHECK(!fs::exists(dir / "sheet.png"));
  // A planar job's preview without a source image would draw the untextured triangulation; a job
  // without mesh output has nothing to draw: refused naming /output.
  json p = relocated_config(kConfigsDir / "horse-cauchy-green.json");
  const std::string pjob = write_config_copy(p, {{"image", "x.exr"}}, dir, "planar");
  const CliResult q = run_deform("-q preview '" + pjob + "' -o '" + (dir / "p.####.png").string() + "'");
  CHECK(q.code == 2);
  CHECK(has(q.out, "/output: preview draws the written frame meshes"));
}

TEST_CASE("preview: a planar frame beside its source; a planar job without an image draws untextured, refuses --side-by-side") {
  const fs::path dir = fresh_dir("cli-preview-planar");
  const std::string cache = " --cache '" + (dir / "cache").string() + "'";
  json with = relocated_config(kConfigsDir / "horse-cauchy-green.json");
  json without = with;
  without.erase("image");
  const std::string job = write_config_copy(with, {{"mesh", "x.obj"}}, dir, "with");
  const std::string bare = write_config_copy(without, {{"mesh", "x.obj"}}, dir, "without");
  for (const std::string& j : {job, bare}) {
    const CliResult r = run_deform("-q run '" + j + "' --frames 12" + cache);
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  for (const char* threads : {"1", "2"}) {
    const CliResult r = run_deform(std::string("-q --threads ") + threads + " preview '" + job + "' --frames 12 --size 120x100 --side-by-side -o '" +
                                   (dir / (std::string("sbs") + threads + ".png")).string() + "'" + cache);
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  CHECK(bytes(dir / "sbs1.png") == bytes(dir / "sbs2.png"));
  const CliResult plain = run_deform("-q preview '" + bare + "' --frames 12 --size 80x80 -o '" + (dir / "bare.png").string() + "'" + cache);
  CHECK(plain.code == 0);
  CHECK(fs::exists(dir / "bare.png"));
  const CliResult refused = run_deform("-q preview '" + bare + "' --frames 12 --side-by-side -o '" + (dir / "no.png").string() + "'" + cache);
  CHECK(refused.code == 2);
  CHECK(has(refused.out, "/image: --side-by-side shows the source image"));
  CHECK(!fs::exists(dir / "no.png"));
}

TEST_CASE("preview: a planar frame coloured by |f'| and by its conformal distortion, the same bytes for 1 and 2 threads; a PLY frame textured as its OBJ") {
  const fs::path dir = fresh_dir("cli-preview-planar-colours");
  const std::string cache = " --cache '" + (dir / "cache").string() + "'";
  const json horse = relocated_config(kConfigsDir / "horse-cauchy-green.json");
  const std::string job = write_config_copy(horse, {{"mesh", "x.obj"}}, dir, "obj");
  const std::string pjob = write_config_copy(horse, {{"mesh", "x.ply"}}, dir, "ply");
  for (const std::string& j : {job, pjob}) {
    const CliResult r = run_deform("-q run '" + j + "' --frames 12" + cache);
    INFO(r.out);
    REQUIRE(r.code == 0);
  }
  /// `deform [global] preview J [options]` of frame 12 into DIR/name; @return its bytes
  const auto picture = [&](const std::string& j, const std::string& global, const std::string& options, const std::string& name) {
    const CliResult r = run_deform("-q " + global + " preview '" + j + "' --frames 12 --size 120x100 " + options + " -o '" +
                                   (dir / name).string() + "'" + cache);
    INFO(global << " " << options << "\n" << r.out);
    REQUIRE(r.code == 0);
    return bytes(dir / name);
  };
  std::string coloured[2];
  for (int c = 0; c < 2; ++c) {
    const std::string colour = c == 0 ? "abs-derivative" : "distortion";
    INFO(colour);
    coloured[c] = picture(job, "--threads 1", "--colour-by " + colour, colour + "1.png");
    CHECK(coloured[c] == picture(job, "--threads 2", "--colour-by " + colour, colour + "2.png"));
    // The PLY frame has the OBJ's vertices (to the files' precision) and faces: the same colours.
    CHECK(coloured[c] == picture(pjob, "--threads 2", "--colour-by " + colour, colour + "ply.png"));
  }
  // A planar job's edge-length ratio is against its rest triangulation (it has no rest mesh).
  const std::string ratio = picture(job, "--threads 1", "--colour-by edge-ratio", "ratio1.png");
  CHECK(ratio == picture(job, "--threads 2", "--colour-by edge-ratio", "ratio2.png"));
  CHECK(ratio == picture(pjob, "--threads 2", "--colour-by edge-ratio", "ratio-ply.png"));
  CHECK(ratio != coloured[0]);
  CHECK(ratio != coloured[1]);
  const std::string textured = picture(job, "", "", "tex.png");
  CHECK(textured != coloured[0]);
  CHECK(coloured[0] != coloured[1]);
  // A PLY frame carries no texture coordinates: textured through the rest positions, as the OBJ's vt.
  CHECK(picture(pjob, "", "", "tex-ply.png") == textured);
  CHECK(picture(pjob, "", "--side-by-side", "tex-ply-sbs.png") == picture(job, "", "--side-by-side", "tex-sbs.png"));
  CHECK(picture(pjob, "", "--no-texture", "plain-ply.png") != textured);
  // Refusals: a skeletal job has no planar map; an unknown name lists the planar ones; a frame mesh
  // of other vertices than the rest triangulation.
  const std::string skeletal = run_cylinder(dir / "skeletal");
  for (const char* colour : {"abs-derivative", "distortion"}) {
    const CliResult r = run_deform("-q preview '" + skeletal + "' --frames 1 -o '" + (dir / "no.png").string() + "' --colour-by " + colour +
                                   " --cache '" + (dir / "skeletal" / "cache").string() + "'");
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, std::string("--colour-by ") + colour));
    CHECK(has(r.out, "(planar jobs only); a skeletal job offers none, distance:FILE, edge-ratio, influence:ARG"));
  }
  const CliResult unknown = run_deform("-q preview '" + job + "' --frames 12 -o '" + (dir / "no.png").string() + "' --colour-by curl" + cache);
  CHECK(unknown.code == 2);
  CHECK(has(unknown.out, "a planar job offers none, distance:FILE, edge-ratio, abs-derivative, distortion"));
  deform::write_text_atomic((dir / "obj.0012.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const CliResult other = run_deform("-q preview '" + job + "' --frames 12 -o '" + (dir / "no.png").string() + "' --colour-by distortion" + cache);
  INFO(other.out);
  CHECK(other.code == 2);
  CHECK(has(other.out, "obj.0012.obj"));
  CHECK(has(other.out, "has 3 vertices, the rest triangulation"));
  CHECK(!fs::exists(dir / "no.png"));
}
