#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "mesh/tgf_io.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

using namespace deform;
using deform_test::ScratchDir;

static std::string tgf_error(const std::string& path) {
  try {
    read_tgf(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST_CASE("the hand's TGF reads despite garbage extra columns") {
  // hand/skeleton.tgf: 21 joints, 20 bones (FORMAT.md); line 2 is
  // `2 0.10546931 -0.57479244 -0.084241846 2.7982368e+199 ...`, first bone line `6 7`
  const TgfSkeleton s = read_tgf(deform_test::data_file("skinning/hand/skeleton.tgf"));
  REQUIRE(s.joints.rows() == 21);
  REQUIRE(s.bones.rows() == 20);
  CHECK(s.joints(1, 0) == 0.10546931);
  CHECK(s.joints(1, 2) == -0.084241846);
  CHECK(s.bones(0, 0) == 5);
  CHECK(s.bones(0, 1) == 6);
  CHECK(s.joints.cwiseAbs().maxCoeff() < 2.0);  // no garbage leaked into the coordinates
}

TEST_CASE("the human and cylinder TGFs have the documented bone counts") {
  CHECK(read_tgf(deform_test::data_file("skinning/context-aware/skeleton.tgf")).bones.rows() == 28);
  const TgfSkeleton c = read_tgf(deform_test::data_file("skinning/cylinder/skeleton.tgf"));
  CHECK(c.bones.rows() == 2);
  CHECK(c.joints.rows() == 3);
  CHECK(c.bones(1, 0) == 0);
  CHECK(c.bones(1, 1) == 2);
  CHECK(c.joints(2, 2) == -1.003892);
}

TEST_CASE("TGF write then read is exact") {
  ScratchDir t("tgf_roundtrip");
  TgfSkeleton s;
  s.joints.resize(3, 3);
  s.joints << 0.1, 0.2, 0.3, 1.0 / 3.0, -7e-12, 5, 1e10, 2, -0.0;
  s.bones.resize(2, 2);
  s.bones << 0, 1, 1, 2;
  write_tgf(t.file("s.tgf"), s);
  const TgfSkeleton r = read_tgf(t.file("s.tgf"));
  CHECK(r.joints == s.joints);
  CHECK(r.bones == s.bones);
}

TEST_CASE("bad TGF files are refused with file, line and problem") {
  ScratchDir t("tgf_errors");
  CHECK_THAT(tgf_error(t.write("range.tgf", "1 0 0 0\n2 1 0 0\n#\n1 3\n")),
             Catch::Contains("range.tgf: line 4: bone 0 names joint 3; the skeleton has 2 joints"));
  CHECK_THAT(tgf_error(t.write("order.tgf", "1 0 0 0\n3 1 0 0\n#\n")),
             Catch::Contains("line 2: joint index 3, expected 2"));
  CHECK_THAT(tgf_error(t.write("coord.tgf", "1 0 x 0\n#\n")),
             Catch::Contains("coordinate 'x' is not a number"));
  CHECK_THAT(tgf_error(t.write("short.tgf", "1 0 0\n#\n")), Catch::Contains("fewer than 3 coordinates"));
  CHECK_THAT(tgf_error(t.write("nosep.tgf", "1 0 0 0\n")), Catch::Contains("no `#` line"));
  CHECK_THAT(tgf_error(t.write("self.tgf", "1 0 0 0\n2 0 0 1\n#\n2 2\n")), Catch::Contains("to itself"));
  CHECK_THAT(tgf_error(t.file("missing.tgf")), Catch::Contains("missing.tgf"));
  CHECK_THAT(tgf_error(t.write("twoparents.tgf", "1 0 0 0\n2 0 0 1\n3 0 1 0\n#\n1 3\n2 3\n")),
             Catch::Contains("line 6: joint 3 is the child of bone 0 and of bone 1"));
  CHECK_THAT(tgf_error(t.write("cycle.tgf", "1 0 0 0\n2 0 0 1\n3 0 1 0\n#\n1 2\n2 3\n3 1\n")),
             Catch::Contains("cycle through joint 1"));
}
