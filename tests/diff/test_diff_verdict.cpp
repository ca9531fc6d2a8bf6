#include <catch2/catch.hpp>
#include <cmath>

#include "diff/diff_verdict.hpp"
#include "diff_test_helpers.hpp"
#include "mesh/obj_writer.hpp"

using namespace deform;
using deform_test::grid_mesh;
using deform_test::ScratchDir;

TEST_CASE("mesh files: a moved vertex fails by default, thresholds relax it") {
  ScratchDir t("diff-mesh_files");
  const TriMesh a = grid_mesh(6, 6, 6, 6);
  TriMesh b = a;
  b.V(10, 2) += 0.25;
  write_obj(t.file("a.obj"), a.V, a.F);
  write_obj(t.file("b.obj"), b.V, b.F);
  CHECK(diff_paths(t.file("a.obj"), t.file("a.obj")).exit_code() == 0);
  DiffReport r = diff_paths(t.file("a.obj"), t.file("b.obj"));
  CHECK(r.exit_code() == 2);
  REQUIRE(r.files.size() == 1);
  CHECK(r.files[0].mesh.max == 0.25);
  DiffThresholds th;
  th.warn = 0.1;
  th.fail = 0.3;
  CHECK(diff_paths(t.file("a.obj"), t.file("b.obj"), th).exit_code() == 1);
  th.warn = 0.3;
  CHECK(diff_paths(t.file("a.obj"), t.file("b.obj"), th).exit_code() == 0);
  // 1 of 49 vertices fails (2.04 %): failpercent 3 makes it a warning
  th = DiffThresholds();
  th.failpercent = 3;
  CHECK(diff_paths(t.file("a.obj"), t.file("b.obj"), th).exit_code() == 1);
  // an OBJ against the same mesh as binary PLY: formats do not matter
  write_ply(t.file("a.ply"), a.V, a.F);
  CHECK(diff_paths(t.file("a.obj"), t.file("a.ply")).exit_code() == 0);
}

TEST_CASE("mesh JSON keys and text summary") {
  ScratchDir t("diff-mesh_json");
  const TriMesh a = grid_mesh(6, 6, 6, 6);
  TriMesh b = a;
  b.V(10, 2) += 0.25;
  write_obj(t.file("a.obj"), a.V, a.F);
  write_obj(t.file("b.obj"), b.V, b.F);
  const DiffReport r = diff_paths(t.file("a.obj"), t.file("b.obj"));
  const nlohmann::json j = to_json(r);
  const auto& f = j["files"][0];
  for (const char* key : {"max", "mean", "rms", "max_rel_bbox", "worst_vertex", "hausdorff",
                          "normal_deviation_deg", "nan_count", "verdict"})
    CHECK(f.contains(key));
  CHECK(f["max"].get<double>() == 0.25);
  CHECK(f["worst_vertex"] == 10);
  CHECK(f["hausdorff"].get<double>() == Approx(0.25));
  CHECK(f["verdict"] == "fail");
  CHECK_THAT(to_text(r), Catch::Contains("max 0.25 at vertex 10") && Catch::Contains("FAIL"));
}

TEST_CASE("mismatched counts and NaN vertices fail; unreadable meshes give 4") {
  ScratchDir t("diff-mesh_bad");
  const TriMesh a = grid_mesh(4, 4, 4, 4), c = grid_mesh(3, 3, 3, 3);
  write_obj(t.file("a.obj"), a.V, a.F);
  write_obj(t.file("c.obj"), c.V, c.F);
  const DiffReport r = diff_paths(t.file("a.obj"), t.file("c.obj"));
  CHECK(r.exit_code() == 2);
  CHECK(!r.files[0].mesh.counts_equal);
  CHECK(to_json(r)["files"][0]["max"].is_null());  // undefined without a correspondence
  // NaN vertex: written by hand (write_obj refuses NaN), read without refusing, counted
  std::string text = deform::format_obj(a.V, a.F);
  text.replace(text.find("v 1 0 0"), 7, "v nan 0 0");
  t.write("nan.obj", text);
  const DiffReport n = diff_paths(t.file("a.obj"), t.file("nan.obj"));
  CHECK(n.exit_code() == 2);
  CHECK(n.files[0].mesh.nan_count == 1);
  CHECK(to_json(n)["files"][0]["nan_count"] == 1);
  t.write("cut.obj", "v 0 0 0\nv 1 0 0\nf 1 2");
  CHECK(diff_paths(t.file("a.obj"), t.file("cut.obj")).exit_code() == 4);
  CHECK(diff_paths(t.file("a.obj"), t.file("absent.obj")).exit_code() == 4);
  CHECK(diff_paths(t.file("a.obj"), t.string()).exit_code() == 4);  // file vs folder
  t.write("x.exr", "");
  CHECK(diff_paths(t.file("a.obj"), t.file("x.exr")).exit_code() == 4);  // mesh vs image
}

TEST_CASE("folders: pairs by name, a missing frame fails, other files are skipped") {
  ScratchDir t("diff-folders");
  const TriMesh a = grid_mesh(3, 3, 3, 3);
  for (const char* f :
       {"A/seq.0001.obj", "A/seq.0002.obj", "A/sub/seq.0003.obj", "B/seq.0001.obj", "B/sub/seq.0003.obj"}) {
    write_obj(t.file(f), a.V, a.F);
  }
  t.write("A/report.json", "{\"time\": 1}");
  t.write("B/report.json", "{\"time\": 2}");
  const DiffReport r = diff_paths(t.file("A"), t.file("B"));
  CHECK(r.exit_code() == 2);
  REQUIRE(r.files.size() == 3);
  CHECK(r.files[0].name == "seq.0001.obj");
  CHECK(r.files[0].verdict == Verdict::pass);
  CHECK(r.files[1].name == "seq.0002.obj");
  CHECK(r.files[1].kind == FileDiff::Kind::missing);
  CHECK(r.files[1].verdict == Verdict::fail);
  CHECK(r.files[2].name == "sub/seq.0003.obj");
  CHECK(r.files[2].verdict == Verdict::pass);
  CHECK(r.skipped == std::vector<std::string>{"report.json"});
  CHECK_THAT(to_text(r), Catch::Contains("only in"));
  // equal folders pass
  write_obj(t.file("B/seq.0002.obj"), a.V, a.F);
  CHECK(diff_paths(t.file("A"), t.file("B")).exit_code() == 0);
  // an unreadable frame makes the whole run 4, above the failure of another frame
  t.write("B/seq.0002.obj", "v 0 0");
  TriMesh moved = a;
  moved.V(0, 0) = 0.5;
  write_obj(t.file("B/seq.0001.obj"), moved.V, moved.F);
  const DiffReport u = diff_paths(t.file("A"), t.file("B"));
  CHECK(u.files[0].verdict == Verdict::fail);
  CHECK(u.files[1].verdict == Verdict::unreadable);
  CHECK(u.exit_code() == 4);
}
