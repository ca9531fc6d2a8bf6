// Inputs found by the libFuzzer targets of tests/fuzz (scripts/hardening.sh), each once a crash or an
// exception other than deform::Error; now a clear refusal naming the file.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"
#include "support/scratch.hpp"

using namespace deform;
using deform_test::ScratchDir;

namespace {
// The message of the deform::Error that reading `path` throws ("" if it reads; any other exception
// type escapes and fails the test).
template <typename Read>
std::string refusal(const Read& read) {
  try {
    read();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("fuzz finds: mesh headers announcing more elements than the file can hold are refused") {
  ScratchDir t("fuzz_regressions");
  // fuzz_off_reader: a face count of 2.2e11 reserved 2.7 TB before reading (bad_alloc / length_error)
  const std::string off = t.write("huge.off", "OFF\n# tiny\n8 222222222222 0\n0 p 03 1 3 2\n");
  CHECK_THAT(refusal([&] { read_mesh(off); }), Catch::Contains("huge.off"));
  const std::string off2 = t.write("huge2.off", "OFF\n9223372036854775807 1 0\n0 0 0\n");
  CHECK_THAT(refusal([&] { read_mesh(off2); }), Catch::Contains("huge2.off"));
  // the same shape of header in PLY
  const std::string ply = t.write("huge.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 4000000000000\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n0 0 0\n");
  CHECK_THAT(refusal([&] { read_mesh(ply); }), Catch::Contains("huge.ply") && Catch::Contains("exceeds"));
}

TEST_CASE("fuzz finds: a DMAT header announcing more numbers than the file holds is refused") {
  ScratchDir t("fuzz_regressions_dmat");
  // fuzz_dmat_reader: `3 240817152871` allocated 5.8 TB (bad_alloc) before reading a number
  const std::string dmat = t.write("huge.dmat", "3 240817152871\n0.5\n1\n");
  CHECK_THAT(refusal([&] { read_dmat(dmat); }), Catch::Contains("huge.dmat") && Catch::Contains("truncated"));
  // a header that fits the file still reads, and a short body is still reported as such
  CHECK(read_dmat(t.write("ok.dmat", "2 1\n0.5\n1\n")).size() == 2);
  CHECK_THAT(refusal([&] { read_dmat(t.write("short.dmat", "2 2\n0.5 1 2\n")); }), Catch::Contains("has 3 numbers"));
}

TEST_CASE("fuzz finds: a PLY list length that is no whole number the file can hold is refused") {
  ScratchDir t("fuzz_regressions_ply_list");
  // fuzz_ply_reader (CI run of d753873): a face list whose count property is a float, 1e30, overflowed
  // the cast to long (UBSan float-cast-overflow) before any entry was read
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list float int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string huge = t.write("huge_list.ply", header + "1e30 0 1 2\n");
  CHECK_THAT(refusal([&] { read_mesh(huge); }), Catch::Contains("huge_list.ply") && Catch::Contains("length"));
  const std::string frac = t.write("frac_list.ply", header + "2.5 0 1 2\n");
  CHECK_THAT(refusal([&] { read_mesh(frac); }), Catch::Contains("frac_list.ply") && Catch::Contains("whole number"));
  // the same file with a proper length reads
  CHECK(read_mesh(t.write("ok_list.ply", header + "3 0 1 2\n")).F.rows() == 1);
}

TEST_CASE("fuzz finds: a PLY element of a huge count is refused or skipped at once, not looped over") {
  ScratchDir t("fuzz_regressions_ply_count");
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  // fuzz_ply_reader (timeout): an element "verte(" of 10942424502450 items without properties was
  // iterated item by item; with a property it is more than the file can hold
  const std::string empty = t.write("empty_items.ply", head + "element verte( 10942424502450\n" + face + body);
  CHECK(read_mesh(empty).V.rows() == 3);
  const std::string huge = t.write("huge_items.ply", head + "element extra 10942424502450\nproperty float w\n" + face + body);
  CHECK_THAT(refusal([&] { read_mesh(huge); }), Catch::Contains("huge_items.ply") && Catch::Contains("exceeds"));
}

TEST_CASE("fuzz finds: a binary DMAT header whose product overflows is refused") {
  ScratchDir t("fuzz_regressions_dmat_binary");
  // fuzz_dmat_reader (UBSan mul-overflow): binary marker `0 0`, then `100 555555555555555555`: the
  // size check multiplied the counts, and the wrapped product could pass it
  const std::string big = t.write("overflow.dmat", "0 0\n100 555555555555555555\n" + std::string(64, '\0'));
  CHECK_THAT(refusal([&] { read_dmat(big); }), Catch::Contains("overflow.dmat") && Catch::Contains("announces"));
  // an empty matrix of many columns reads at once
  CHECK(read_dmat(t.write("empty.dmat", "0 0\n1000000000000000000 0\n")).size() == 0);
  // a proper binary DMAT still reads
  std::string two = "0 0\n1 2\n";
  const double v[2] = {1.5, -2.0};
  two.append(reinterpret_cast<const char*>(v), sizeof v);
  const Eigen::MatrixXd M = read_dmat(t.write("two.dmat", two));
  CHECK(M.rows() == 2);
  CHECK(M(1, 0) == -2.0);
}
