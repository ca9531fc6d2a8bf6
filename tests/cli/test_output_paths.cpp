// Output paths that must not be written (issue 17): an existing path that is not a regular file (a
// FIFO, a device node, a folder) would be replaced by the atomic rename, and `export -o` onto one of
// the job's inputs would overwrite it. Both are refused with exit 2 naming the path and the field or
// option, for frames, the report, `export -o` and `report merge -o`. FIFOs and device nodes are made
// in a scratch folder, never under /dev.
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_deform.hpp"
#include "core/atomic_file.hpp"

namespace fs = std::filesystem;
using deform_test::fresh_dir;
using deform_test::CliResult;
using deform_test::run_deform;
using deform_test::has;
using nlohmann::json;

namespace {
const std::string kHand = DEFORM_DATA "/skinning/hand";


// The hand job on copies of its inputs in `dir` (an export that overwrote one must not touch data/).
std::string hand_job_on_copies(const fs::path& dir, const std::string& report = "out/report.json") {
  for (const char* f : {"rest.obj", "skeleton.tgf", "handles.dmat", "pose.dmat"}) fs::copy_file(kHand + "/" + f, dir / f);
  const json j{{"kind", "skeletal"},
               {"rest", "rest.obj"},
               {"skeleton", "skeleton.tgf"},
               {"handles", "handles.dmat"},
               {"poses", {{"dmat", "pose.dmat"}}},
               {"output", {{"mesh", "out/hand.####.obj"}, {"report", report}}}};
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(2));
  return path;
}

bool still_fifo(const fs::path& p) { return fs::is_fifo(fs::symlink_status(p)); }
}  // namespace

TEST_CASE("a FIFO or a folder at a frame's or the report's path is refused, not replaced") {
  const fs::path dir = fresh_dir("cli-outputs-run");
  const std::string job = hand_job_on_copies(dir);
  fs::create_directories(dir / "out");
  REQUIRE(::mkfifo((dir / "out/hand.0002.obj").c_str(), 0600) == 0);
  for (const char* cmd : {"run", "validate"}) {
    const CliResult r = run_deform(std::string(cmd) + " " + job + (std::string(cmd) == "run" ? " --frames 1-3" : ""));
    INFO(cmd << ": " << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/output/mesh: the output " + (dir / "out/hand.0002.obj").string() + " exists and is a FIFO"));
  }
  CHECK(still_fifo(dir / "out/hand.0002.obj"));
  CHECK_FALSE(fs::exists(dir / "out/hand.0001.obj"));  // refused before the first frame
  fs::remove(dir / "out/hand.0002.obj");

  REQUIRE(::mkfifo((dir / "out/report.json").c_str(), 0600) == 0);
  const CliResult rep = run_deform("-q run " + job + " --frames 1");
  CHECK(rep.code == 2);
  CHECK(has(rep.out, "/output/report: the output " + (dir / "out/report.json").string() + " exists and is a FIFO"));
  CHECK(still_fifo(dir / "out/report.json"));
  // --report names another path: the same check holds for it.
  fs::create_directories(dir / "folder.json");
  const CliResult folder = run_deform("-q run " + job + " --frames 1 --report " + (dir / "folder.json").string());
  CHECK(folder.code == 2);
  CHECK(has(folder.out, "exists and is a folder"));
  CHECK(fs::is_directory(dir / "folder.json"));
}

TEST_CASE("a private device node at an output path is refused, not replaced") {
  const fs::path dir = fresh_dir("cli-outputs-device");
  const std::string job = hand_job_on_copies(dir);
  fs::create_directories(dir / "out");
  // A character device with /dev/null's numbers, made here (needs CAP_MKNOD; skipped without it).
  const fs::path node = dir / "out/report.json";
  if (::mknod(node.c_str(), S_IFCHR | 0600, makedev(1, 3)) != 0) {
    WARN("mknod not permitted here: the device-node case is covered by the FIFO cases only");
    return;
  }
  const CliResult r = run_deform("-q run " + job + " --frames 1");
  CHECK(r.code == 2);
  CHECK(has(r.out, "/output/report: the output " + node.string() + " exists and is a device node"));
  CHECK(fs::is_character_file(fs::symlink_status(node)));
  const CliResult e = run_deform("-q export weights " + job + " -o " + node.string());
  CHECK(e.code == 2);
  CHECK(has(e.out, "export -o " + node.string() + ": exists and is a device node"));
  CHECK(fs::is_character_file(fs::symlink_status(node)));
}

TEST_CASE("export -o and report merge -o refuse a FIFO; export -o refuses the job's inputs") {
  const fs::path dir = fresh_dir("cli-outputs-export");
  const std::string job = hand_job_on_copies(dir);
  const fs::path fifo = dir / "w.dmat";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const CliResult e = run_deform("-q export weights " + job + " -o " + fifo.string());
  INFO(e.out);
  CHECK(e.code == 2);
  CHECK(has(e.out, "export -o " + fifo.string() + ": exists and is a FIFO"));
  CHECK(still_fifo(fifo));

  // Every input the job reads, as the job names it and through `..`: refused, left as it was.
  fs::create_directories(dir / "out");
  for (const std::string& input : {std::string("handles.dmat"), std::string("rest.obj"), std::string("job.json"),
                                   std::string("out/../pose.dmat")}) {
    const fs::path target = dir / input;
    const std::string before = deform::read_file_bytes(target.string());
    const CliResult r = run_deform("-q export weights " + job + " -o " + target.string());
    INFO(input << ": " << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, "export -o " + target.string() + ": is the input "));
    CHECK(deform::read_file_bytes(target.string()) == before);
  }
  const CliResult anchors = run_deform("-q export anchors " + job + " -o " + (dir / "skeleton.tgf").string());
  CHECK(anchors.code == 2);
  CHECK(has(anchors.out, "is the input"));
  CHECK(run_deform("-q export weights " + job + " -o " + (dir / "w-out.dmat").string()).code == 0);

  REQUIRE(run_deform("-q run " + job + " --frames 1-2").code == 0);
  const fs::path merged = dir / "merged.json";
  REQUIRE(::mkfifo(merged.c_str(), 0600) == 0);
  const CliResult m = run_deform("report merge -o " + merged.string() + " " + (dir / "out/report.json").string());
  CHECK(m.code == 2);
  CHECK(has(m.out, "report merge -o " + merged.string() + ": exists and is a FIFO"));
  CHECK(still_fifo(merged));
}
