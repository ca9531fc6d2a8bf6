#include "mesh/cotangent_laplacian.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace deform {

void check_faces(const TriMesh& mesh, const std::string& source) {
  const long nv = mesh.V.rows();
  if (mesh.V.cols() != 3) throw InputError(source, "vertices must have 3 coordinates");
  if (mesh.F.rows() > 0 && mesh.F.cols() != 3) throw InputError(source, "faces must be triangles");
  for (long i = 0; i < nv; ++i)
    if (!mesh.V.row(i).allFinite())
      throw InputError(source, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (long f = 0; f < mesh.F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      if (v < 0 || v >= nv)
        throw InputError(source, "face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                                     " outside 0.." + std::to_string(nv - 1));
    }
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    // Relative test: scale-free, so a millimetre mesh and a kilometre mesh are judged alike.
    const double cross = e1.cross(e2).norm();
    const double scale = std::max({e1.squaredNorm(), e2.squaredNorm(), (c - b).squaredNorm()});
    if (!(cross > kDegenerateFace * scale))
      throw InputError(source, "face " + std::to_string(f) + " (vertices " + std::to_string(mesh.F(f, 0)) +
                                   ", " + std::to_string(mesh.F(f, 1)) + ", " + std::to_string(mesh.F(f, 2)) +
                                   ") has zero area to rounding: its cotangent weights would be infinite");
  }
}

Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh, const std::string& source) {
  check_faces(mesh, source);
  const long nv = mesh.V.rows(), nf = mesh.F.rows();
  // Off-diagonal triplets plus one diagonal entry per vertex (not four per corner): half the
  // memory, and fewer fresh pages to fault in (docs/PERFORMANCE_HISTORY.md, "Mesh reading").
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(6 * nf + nv);
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(nv);
  for (long f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      // Angle at corner k is opposite the edge (i, j) of the two other corners.
      const int o = mesh.F(f, k), i = mesh.F(f, (k + 1) % 3), j = mesh.F(f, (k + 2) % 3);
      const Eigen::Vector3d u = mesh.V.row(i) - mesh.V.row(o), v = mesh.V.row(j) - mesh.V.row(o);
      // cot = cos/sin = (u.v) / |u x v|: no acos/atan, exact sign for obtuse angles.
      const double w = 0.5 * u.dot(v) / u.cross(v).norm();
      t.emplace_back(i, j, -w);
      t.emplace_back(j, i, -w);
      diag(i) += w;
      diag(j) += w;
    }
  }
  for (long v = 0; v < nv; ++v) t.emplace_back(v, v, diag(v));
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace deform
