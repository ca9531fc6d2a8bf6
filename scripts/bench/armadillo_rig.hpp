#pragma once
// The armadillo test rig shared by bench_skinning and baseline_cgal_arap (and mirrored by
// data-gen/armadillo_rig.py for configs/armadillo-poisson.json): CGAL's armadillo from Debian's
// libcgal-demo, a root at the vertex centroid and one bone to each extremity.
#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace deform::bench {

/// Extract data/meshes/armadillo.off from libcgal-demo's data.tar.gz into a temporary folder.
/// @return the file, or "" if the package is missing
inline std::string extract_armadillo() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "deform_bench_skinning";
  std::filesystem::create_directories(dir);
  const std::string cmd = "tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C '" + dir.string() +
                          "' data/meshes/armadillo.off";
  if (std::system(cmd.c_str()) != 0) return {};
  return (dir / "data/meshes/armadillo.off").string();
}

/// The rig's extremities: hands (extreme x), head (highest y), feet (lowest y on either side of the
/// centroid), in that order.
///
/// @param V  #V by 3 armadillo vertices
/// @return   5 points
inline std::vector<Eigen::RowVector3d> armadillo_extremities(const Eigen::MatrixXd& V) {
  const Eigen::RowVector3d c = V.colwise().mean();
  Eigen::Index i;
  std::vector<Eigen::RowVector3d> ends;
  V.col(0).minCoeff(&i);
  ends.push_back(V.row(i));
  V.col(0).maxCoeff(&i);
  ends.push_back(V.row(i));
  V.col(1).maxCoeff(&i);
  ends.push_back(V.row(i));
  for (int side : {-1, 1}) {
    double best = 1e300;
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if ((V(v, 0) - c(0)) * side > 0 && V(v, 1) < best) {
        best = V(v, 1);
        i = v;
      }
    ends.push_back(V.row(i));
  }
  return ends;
}

}  // namespace deform::bench
