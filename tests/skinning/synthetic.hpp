#pragma once
// Synthetic meshes with known answers for the skinning tests.
#include <Eigen/Core>
#include <cmath>

#include "mesh/tri_mesh.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/skeleton.hpp"
#include "support/grid.hpp"
#include <vector>

namespace deform {
namespace test {

/// Regular grid on [0,w] x [0,h] in the z=0 plane, right triangles (every cotangent weight >= 0, so
/// the discrete maximum principle holds): tests/support/grid.hpp.
using deform_test::grid_mesh;

/// Closed capped tube along z from 0 to `length`, radius r, nr vertices per ring, nz+1 rings, plus
/// two cap centres (last two vertices). Outward counter-clockwise faces.
inline TriMesh tube(int nr, int nz, double r, double length) {
  TriMesh m;
  const int rings = nz + 1, n = nr * rings;
  m.V.resize(n + 2, 3);
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < nr; ++i) {
      const double t = 2 * M_PI * i / nr;
      m.V.row(k * nr + i) << r * std::cos(t), r * std::sin(t), length * k / nz;
    }
  m.V.row(n) << 0, 0, 0;
  m.V.row(n + 1) << 0, 0, length;
  m.F.resize(2 * nr * nz + 2 * nr, 3);
  int f = 0;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nr; ++i) {
      const int a = k * nr + i, b = k * nr + (i + 1) % nr, c = a + nr, d = b + nr;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  for (int i = 0; i < nr; ++i) {
    m.F.row(f++) << n, (i + 1) % nr, i;
    m.F.row(f++) << n + 1, nz * nr + i, nz * nr + (i + 1) % nr;
  }
  return m;
}

/// The tube above (radius 0.4, length 3) with a 3-bone chain along z and its handles.
struct TubeSkeleton {
  TriMesh mesh;
  Skeleton skel;
  Eigen::VectorXi handles;  ///< #V: bone of each handle vertex (ends, and the middle if asked), -1 free
};
inline TubeSkeleton tube_skeleton(int nr, int nz, bool middle_handle = true) {
  TubeSkeleton r;
  r.mesh = tube(nr, nz, 0.4, 3.0);
  Eigen::MatrixXd J(4, 3);
  J << 0, 0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3;
  Eigen::MatrixXi B(3, 2);
  B << 0, 1, 1, 2, 2, 3;
  r.skel = make_skeleton(J, B);
  r.handles = Eigen::VectorXi::Constant(r.mesh.V.rows(), -1);
  for (int v = 0; v < r.mesh.V.rows(); ++v) {
    const double z = r.mesh.V(v, 2);
    if (z < 0.3) r.handles(v) = 0;
    if (middle_handle && z > 1.35 && z < 1.65) r.handles(v) = 1;
    if (z > 2.7) r.handles(v) = 2;
  }
  return r;
}

/// A grid with every interior vertex moved pseudo-randomly (fixed seed) so faces are skewed and some
/// are obtuse: cotangent weights of both signs.
inline TriMesh jittered_grid(int nx, int ny, double amount) {
  TriMesh m = grid_mesh(nx, ny);
  unsigned s = 12345;
  auto rnd = [&]() {
    s = s * 1103515245u + 12345u;
    return ((s >> 8) & 0xffff) / 65535.0 - 0.5;
  };
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      m.V(v, 0) += amount * rnd() / nx;
      m.V(v, 1) += amount * rnd() / ny;
      m.V(v, 2) = 0.3 * rnd() / nx;
    }
  return m;
}

/// Per-face gradients of a smooth non-rigid map of `m` (a bend by `bend` rad per unit z, z stretched
/// by `stretch_z`, y by 1 + `stretch_y` z), so every part of a Poisson solve (divergence, L_fp
/// coupling, back-substitution) carries nonzero values.
inline std::vector<Eigen::Matrix3d> bend_gradients(const TriMesh& m, double bend, double stretch_z, double stretch_y) {
  TriMesh d = m;
  for (int v = 0; v < d.V.rows(); ++v) {
    const double z = m.V(v, 2), a = bend * z;
    d.V(v, 0) = std::cos(a) * m.V(v, 0) + std::sin(a) * z;
    d.V(v, 2) = -std::sin(a) * m.V(v, 0) + std::cos(a) * z * stretch_z;
    d.V(v, 1) = m.V(v, 1) * (1 + stretch_y * z);
  }
  return deformation_gradients(m.V, d.V, m.F);
}

}  // namespace test
}  // namespace deform
