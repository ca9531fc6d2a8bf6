#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

using namespace deform;
using deform_test::ScratchDir;

static std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST_CASE("DMAT is read column-major as FORMAT.md specifies") {
  // hand-written file: 3 columns, 2 rows, column 0 = (1,2), column 1 = (3,4), column 2 = (5,6)
  ScratchDir t("dmat_colmajor");
  const auto p = t.write("a.dmat", "3 2\n1\n2\n3 4\n5\t6\n");
  const Eigen::MatrixXd M = read_dmat(p);
  REQUIRE(M.rows() == 2);
  REQUIRE(M.cols() == 3);
  CHECK(M(0, 0) == 1);
  CHECK(M(1, 0) == 2);
  CHECK(M(0, 1) == 3);
  CHECK(M(1, 1) == 4);
  CHECK(M(0, 2) == 5);
  CHECK(M(1, 2) == 6);
}

TEST_CASE("DMAT write then read is bit-exact, including awkward doubles") {
  ScratchDir t("dmat_roundtrip");
  Eigen::MatrixXd M(4, 3);
  M << 0.1, 1.0 / 3.0, -2.5e-310, std::nextafter(1.0, 2.0), 6.02214076e23, -0.0,
      std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 123456789.123456789, -1e-300, 7,
      M_PI;
  write_dmat(t.file("m.dmat"), M);
  const Eigen::MatrixXd R = read_dmat(t.file("m.dmat"));
  REQUIRE(R.rows() == 4);
  REQUIRE(R.cols() == 3);
  REQUIRE(std::memcmp(R.data(), M.data(), sizeof(double) * 12) == 0);
  write_dmat(t.file("b.dmat"), M, /*binary=*/true);
  const Eigen::MatrixXd B = read_dmat(t.file("b.dmat"));
  REQUIRE(B.rows() == 4);
  REQUIRE(std::memcmp(B.data(), M.data(), sizeof(double) * 12) == 0);
}

TEST_CASE("the shared skinning DMAT files read with the documented shapes") {
  // counts from data/skinning/FORMAT.md: 18,453 human vertices, 28 bones, 394 frames
  const Eigen::MatrixXd H = read_dmat(deform_test::data_file("skinning/context-aware/handles.dmat"));
  CHECK(H.rows() == 18453);
  CHECK(H.cols() == 1);
  CHECK(H.minCoeff() == -1);
  CHECK(H.maxCoeff() == 27);
  const Eigen::MatrixXd P = read_dmat(deform_test::data_file("skinning/context-aware/pose.dmat"));
  CHECK(P.cols() == 4);
  CHECK(P.rows() == 28 * 394);
  // every row a unit quaternion: an independent check that the column-major order is right
  // (row-major reading would mix the components of different quaternions)
  CHECK((P.rowwise().norm().array() - 1.0).abs().maxCoeff() < 1e-5);
}

TEST_CASE("libigl's binary DMAT variant is read") {
  // written by hand the way libigl's writeDMAT.cpp does with ascii=false: "0 0\n", "cols rows\n",
  // then fwrite of the column-major doubles
  ScratchDir t("dmat_binary");
  const double v[6] = {1.5, -2, 3, 4, 5, 6.25};
  {
    std::ofstream f(t.file("b.dmat"), std::ios::binary);
    f << "0 0\n2 3\n";
    f.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  const Eigen::MatrixXd M = read_dmat(t.file("b.dmat"));
  // and deform's binary writer gives the same bytes as the hand-made file
  write_dmat(t.file("w.dmat"), M, /*binary=*/true);
  std::ifstream a(t.file("b.dmat"), std::ios::binary), b(t.file("w.dmat"), std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(a), {}) ==
        std::string(std::istreambuf_iterator<char>(b), {}));
  REQUIRE(M.rows() == 3);
  REQUIRE(M.cols() == 2);
  CHECK(M(0, 0) == 1.5);
  CHECK(M(1, 0) == -2);
  CHECK(M(0, 1) == 4);
  CHECK(M(2, 1) == 6.25);
}

TEST_CASE("bad DMAT files are refused with the file and the problem named") {
  ScratchDir t("dmat_errors");
  CHECK_THAT(
      message_of([&] { read_dmat(t.write("few.dmat", "2 2\n1 2 3\n")); }),
      Catch::Contains("few.dmat") && Catch::Contains("has 3 numbers") && Catch::Contains("announces 4"));
  CHECK_THAT(message_of([&] { read_dmat(t.write("tok.dmat", "1 3\n1\nabc\n3\n")); }),
             Catch::Contains("tok.dmat: line 3: 'abc' is not a number"));
  CHECK_THAT(message_of([&] { read_dmat(t.write("nan.dmat", "2 1\n1\nnan\n")); }),
             Catch::Contains("nan.dmat") && Catch::Contains("row 0, column 1") && Catch::Contains("nan"));
  CHECK_THAT(message_of([&] { read_dmat(t.write("neg.dmat", "-1 3\n")); }),
             Catch::Contains("neg.dmat: DMAT header: negative column count -1"));
  CHECK_THAT(message_of([&] { read_dmat(t.write("many.dmat", "1 1\n1 2\n")); }),
             Catch::Contains("more than the 1 numbers"));
  CHECK_THAT(message_of([&] { read_dmat(t.write("empty.dmat", "")); }),
             Catch::Contains("empty.dmat: DMAT header: missing column count"));
  CHECK_THAT(message_of([&] { read_dmat(t.file("absent.dmat")); }), Catch::Contains("absent.dmat"));
  CHECK_THROWS_AS(write_dmat(t.file("w.dmat"), Eigen::MatrixXd::Constant(1, 1, NAN)), RuntimeFailure);
}
