// Baseline: one ARAP iteration of CGAL's Surface_mesh_deformation on the armadillo with the same
// handles as bench_skinning (a torso sphere and five extremity spheres, all handle vertices as
// control vertices moved rigidly by the same swing pose). Prints markdown rows like bench_skinning.
//
//   baseline_cgal_arap [--repeats N] [--armadillo FILE.off]
//
// CGAL's constrained matrix replaces control rows by identity rows but keeps the free rows'
// control columns, so it is NOT symmetric: its default solver is SparseLU. SimplicialLDLT (which
// reads one triangle) is timed too and its result compared, to show why it cannot be swapped in.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "armadillo_rig.hpp"
#include "mesh/mesh_io.hpp"

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VD = Mesh::Vertex_index;
using Clock = std::chrono::steady_clock;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
void row(const std::string& what, double value, const std::string& unit, const std::string& note = "") {
  std::printf("| cgal-arap | armadillo | %s | %.4g | %s | %s |\n", what.c_str(), value, unit.c_str(), note.c_str());
  std::fflush(stdout);
}

template <class Solver>
std::vector<Point> run(const Mesh& mesh0, const std::vector<int>& handle_bone, const std::vector<Eigen::Isometry3d>& T,
                       int repeats, const std::string& name) {
  using Deform = CGAL::Surface_mesh_deformation<Mesh, CGAL::Default, CGAL::Default, CGAL::ORIGINAL_ARAP, CGAL::Default,
                                                Solver>;
  std::vector<double> tpre, tdef;
  std::vector<Point> out;
  for (int r = 0; r < repeats; ++r) {
    Mesh mesh = mesh0;
    Deform d(mesh);
    d.insert_roi_vertices(vertices(mesh).begin(), vertices(mesh).end());
    for (VD v : vertices(mesh))
      if (handle_bone[v] >= 0) d.insert_control_vertex(v);
    auto t0 = Clock::now();
    const bool ok = d.preprocess();
    tpre.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!ok) {
      row(name + ": preprocess failed", 0, "");
      return {};
    }
    for (VD v : vertices(mesh))
      if (handle_bone[v] >= 0) {
        const Point& p = mesh.point(v);
        const Eigen::Vector3d q = T[handle_bone[v]] * Eigen::Vector3d(p.x(), p.y(), p.z());
        d.set_target_position(v, Point(q.x(), q.y(), q.z()));
      }
    t0 = Clock::now();
    d.deform(1, 0.0);
    tdef.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    out.clear();
    for (VD v : vertices(mesh)) out.push_back(mesh.point(v));
  }
  row(name + ": preprocess (Laplacian + factor)", median(tpre), "ms");
  row(name + ": one ARAP iteration (local rotations + 3 solves)", median(tdef), "ms");
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::string path;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--repeats") repeats = std::atoi(argv[a + 1]);
    else if (k == "--armadillo") path = argv[a + 1];
  }
  if (path.empty()) path = deform::bench::extract_armadillo();
  if (path.empty()) {
    std::fprintf(stderr, "baseline_cgal_arap: cannot extract the armadillo (package libcgal-demo)\n");
    return 1;
  }
  const deform::TriMesh tm = deform::read_mesh(path);
  const Eigen::MatrixXd& V = tm.V;
  Mesh mesh;
  for (int v = 0; v < V.rows(); ++v) mesh.add_vertex(Point(V(v, 0), V(v, 1), V(v, 2)));
  for (int f = 0; f < tm.F.rows(); ++f) mesh.add_face(VD(tm.F(f, 0)), VD(tm.F(f, 1)), VD(tm.F(f, 2)));

  // Same rig as bench_skinning's armadillo(): root at the centroid, bones to the extremities.
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const Eigen::RowVector3d c = V.colwise().mean();
  const std::vector<Eigen::RowVector3d> ends = deform::bench::armadillo_extremities(V);
  std::vector<int> bone(V.rows(), -1);
  for (int v = 0; v < V.rows(); ++v) {
    if ((V.row(v) - c).norm() <= 0.16 * diag) bone[v] = 0;
    for (size_t e = 0; e < ends.size(); ++e)
      if ((V.row(v) - ends[e]).norm() <= 0.08 * diag) bone[v] = static_cast<int>(1 + e);
  }
  // Frame 0 of bench_skinning's swing_poses: limb b swings by 0.7 sin(b) rad about dir x z at c.
  std::vector<Eigen::Isometry3d> T(1 + ends.size(), Eigen::Isometry3d::Identity());
  for (size_t e = 0; e < ends.size(); ++e) {
    const Eigen::Vector3d dir = (ends[e] - c).transpose().normalized();
    const Eigen::Vector3d axis = dir.cross(Eigen::Vector3d(0, 0, 1)).normalized();
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(0.7 * std::sin(double(1 + e)), axis).toRotationMatrix();
    t.translation() = c.transpose() - t.linear() * c.transpose();
    T[1 + e] = t;
  }
  std::printf("| module | data | measurement | median | unit | notes |\n|---|---|---|---|---|---|\n");
  row("control vertices", std::count_if(bone.begin(), bone.end(), [](int b) { return b >= 0; }), "",
      std::to_string(V.rows()) + " vertices, all in the ROI");
  using EigenMat = CGAL::Eigen_sparse_matrix<double>::EigenType;
  const auto lu = run<CGAL::Eigen_solver_traits<Eigen::SparseLU<EigenMat, Eigen::COLAMDOrdering<int>>>>(
      mesh, bone, T, repeats, "SparseLU (CGAL default)");
  const auto ldlt =
      run<CGAL::Eigen_solver_traits<Eigen::SimplicialLDLT<EigenMat>>>(mesh, bone, T, repeats, "SimplicialLDLT");
  if (!lu.empty() && lu.size() == ldlt.size()) {
    double d = 0;
    for (size_t k = 0; k < lu.size(); ++k) d = std::max(d, std::sqrt(CGAL::squared_distance(lu[k], ldlt[k])));
    row("max |LDLT - LU| / diagonal", d / diag, "", "non-zero: CGAL's system is not symmetric");
  }
  return 0;
}
