#pragma once
// The generic contract of a planar method unit (planar_job/planar_method.hpp), checked the same way
// for every method of the registry (tests/planar_job): its fields are its own, its cache key is
// stable, its precompute loads back and fits, a row of K depends on its point alone (so that a
// blocked K gives the bytes of a whole one), and every key frame maps to finite coefficients.
#include <catch2/catch.hpp>

#include <complex>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/blob.hpp"
#include "core/error.hpp"
#include "job/job.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_methods.hpp"
#include "support/cage_points.hpp"

namespace deform_test {

inline bool same_bytes(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(std::complex<double>) * static_cast<size_t>(a.size())) == 0;
}

/// Checks the contract on the job object `j` read from `file` (relative paths against its folder).
inline void check_planar_contract(const nlohmann::json& j, const std::string& file) {
  using namespace deform;
  const std::string dir = std::filesystem::path(file).parent_path().string();
  const Job job = parse_job(j.dump(), file, dir);

  // The method reads its own fields: a field nobody reads is refused with its JSON path.
  nlohmann::json typo = j;
  typo["bogus_field"] = 1;
  CHECK_THROWS_WITH(make_planar_method(parse_job(typo.dump(), file, dir)),
                    Catch::Contains(file + ": /bogus_field: unknown field"));

  // Bound to the cage; its share of the cache key is the same for the same job.
  PlanarInputs in = load_planar_inputs(job);
  PlanarInputs again = load_planar_inputs(job);
  ContentHash h1, h2;
  in.method->hash(h1);
  again.method->hash(h2);
  CHECK(h1.hex() == h2.hex());
  CHECK(in.method->coordinate_columns() > 0);

  // The precompute loads back, its entry fits, and a block of rows is the rows of the whole K.
  const Eigen::VectorXcd z = points_inside(in.cage, 1500);
  REQUIRE(z.size() > 1024);
  Blob cached;
  in.method->precompute(z, cached);
  nlohmann::json summary;
  in.method->load(cached, summary);
  const Eigen::MatrixXcd whole = in.method->coordinates(z);
  REQUIRE(whole.rows() == z.size());
  REQUIRE(whole.allFinite());
  CHECK(in.method->cached_mismatch(cached, z.size(), whole.cols()) == "");
  CHECK(in.method->cached_mismatch(cached, z.size(), whole.cols() + 1) != "");
  for (Eigen::Index r0 = 512; r0 < z.size(); r0 += 512) {
    const Eigen::Index len = std::min<Eigen::Index>(512, z.size() - r0);
    CHECK(same_bytes(in.method->coordinates(z.segment(r0, len)), whole.middleRows(r0, len)));
  }

  // Every key frame, and the frames around them, map to finite coefficients, one per column of K.
  for (const PlanarKey& k : job.planar.keys)
    for (int frame : {k.frame - 1, k.frame, k.frame + 1}) {
      nlohmann::json quality;
      const Eigen::VectorXcd c = in.method->coefficients(frame, quality);
      CHECK(c.size() == whole.cols());
      CHECK(c.allFinite());
    }

  // Its coordinate functions export: the first one is defined somewhere inside the cage.
  REQUIRE(in.method->function_count() > 0);
  const auto& cz = in.cage.z;
  const double step = (cz.real().maxCoeff() - cz.real().minCoeff()) / 32;
  const CoordinateField field = in.method->coordinate_field(
      0, {cz.real().minCoeff() + 0.5 * step, cz.imag().minCoeff() + 0.5 * step}, step, 32, 32);
  CHECK(field.valid.count() > 0);
}

}  // namespace deform_test
