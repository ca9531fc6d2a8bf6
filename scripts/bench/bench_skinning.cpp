// Skinning benchmark: precompute and per-frame timings of the Poisson skinning (thesis section
// 2.3.2, eq. 2.3) on the human and on CGAL's armadillo, and quality of Poisson vs LBS vs DQS on a
// twisted cylinder and the human sequence. Prints markdown table rows (medians over repeats).
//
//   bench_skinning [--repeats N] [--frames N] [--threads N] [--armadillo FILE.off]
//
// Without --armadillo the mesh is extracted from /usr/share/doc/libcgal-dev/data.tar.gz
// (member data/meshes/armadillo.off, package libcgal-demo) into a temporary folder.
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/dmat_io.hpp"
#include "armadillo_rig.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/conditioning.hpp"
#include "skinning/deformation_quality.hpp"
#include "skinning/handles.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/poisson_stitch.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeletal_deformer.hpp"

using namespace deform;
using Clock = std::chrono::steady_clock;

namespace {
int g_repeats = 5, g_frames = 50;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double time_median(const std::function<void()>& f, int repeats) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(ms_since(t0));
  }
  return median(t);
}
void row(const std::string& set, const std::string& what, double value, const std::string& unit,
         const std::string& note = "") {
  std::printf("| skinning | %s | %s | %.4g | %s | %s |\n", set.c_str(), what.c_str(), value, unit.c_str(), note.c_str());
  std::fflush(stdout);
}

struct Rig {
  std::string name;
  TriMesh mesh;
  Skeleton skel;
  Eigen::VectorXi handles;
  std::vector<BoneTransforms> poses;  // frames to time
};

// Precompute and per-frame timings of one rig.
void time_rig(const Rig& r) {
  const std::string n = r.name + " (" + std::to_string(r.mesh.V.rows()) + " V, " + std::to_string(r.mesh.F.rows()) +
                        " F, " + std::to_string(r.skel.bone_count()) + " bones)";
  Eigen::SparseMatrix<double> L;
  row(n, "cotangent Laplacian", time_median([&] { L = cotangent_laplacian(r.mesh); }, g_repeats), "ms");
  InfluenceFields fields;
  row(n, "harmonic fields (factor + #B solves)",
      time_median([&] { fields = influence_fields(r.mesh, L, r.handles, r.skel.bone_count()); }, g_repeats), "ms");
  SparseWeights fw;
  const double tfw = time_median([&] { fw = face_fields(r.mesh.F, fields.W, 0.95); }, g_repeats);
  row(n, "face fields + truncation 0.95", tfw, "ms",
      "mean " + std::to_string(double(fw.bone.size()) / fw.rows()).substr(0, 4) + " bones/face");
  const int root = default_root_bone(r.skel.bone_parent, r.handles);
  const std::vector<int> pins = handle_vertices(r.handles, root);
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    const std::string m = mode == PinMode::kRootHandle ? "root-handle" : "translation";
    std::unique_ptr<PoissonStitcher> ps;
    const double tps = time_median([&] { ps = std::make_unique<PoissonStitcher>(r.mesh, L, pins, mode); }, g_repeats);
    row(n, "Poisson precompute+factor (" + m + ")", tps, "ms", "factor nnz " + std::to_string(ps->factor_nonzeros()));
    std::vector<double> tb, tr, ts, tt;
    double worst_res = 0;
    for (int rep = 0; rep < g_repeats; ++rep)
      for (const BoneTransforms& T : r.poses) {
        const auto t0 = Clock::now();
        const auto S = blend_rotations(fw, bone_rotations(T));
        const auto t1 = Clock::now();
        const Eigen::MatrixXd b = ps->divergence(S);
        const auto t2 = Clock::now();
        const Eigen::MatrixXd X = ps->solve(S, ps->rigid_pin_targets(T[root]));
        const auto t3 = Clock::now();
        tb.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        tr.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        ts.push_back(std::chrono::duration<double, std::milli>(t3 - t2).count());
        tt.push_back(std::chrono::duration<double, std::milli>((t1 - t0) + (t3 - t2)).count());
        if (rep == 0) {
          PoissonStats st;
          ps->solve(S, ps->rigid_pin_targets(T[root]), &st);
          worst_res = std::max(worst_res, st.relative_residual);
        }
      }
    row(n, "per frame: blend rotations (" + m + ")", median(tb), "ms");
    row(n, "per frame: divergence RHS (" + m + ")", median(tr), "ms");
    row(n, "per frame: RHS + back-substitution (" + m + ")", median(ts), "ms");
    row(n, "per frame: total blend + RHS + solve (" + m + ")", median(tt), "ms",
        std::to_string(r.poses.size()) + " frames x " + std::to_string(g_repeats));
    row(n, "worst relative residual (" + m + ")", worst_res, "");
  }
  // Eigen's own SimplicialLDLT::solve on the same reduced matrix: the reason for the 3-column kernel.
  {
    std::vector<int> idx(r.mesh.V.rows(), 0);
    for (int p : pins) idx[p] = -1;
    int k = 0;
    for (auto& i : idx) i = i < 0 ? -1 : k++;
    std::vector<Eigen::Triplet<double>> t;
    for (int j = 0; j < L.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        if (idx[it.row()] >= 0 && idx[j] >= 0) t.emplace_back(idx[it.row()], idx[j], it.value());
    Eigen::SparseMatrix<double> A(k, k);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    row(n, "Eigen SimplicialLDLT factor only (root-handle)", time_median([&] { ldlt.compute(A); }, g_repeats), "ms");
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(k, 3);
    Eigen::MatrixXd X;
    row(n, "Eigen SimplicialLDLT::solve, 3 columns (reference)", time_median([&] { X = ldlt.solve(B); }, 5 * g_repeats),
        "ms");
  }
  const SparseWeights vw = truncate_weights(fields.W, 1.0);
  std::vector<double> tl, td;
  for (const BoneTransforms& T : r.poses) {
    auto t0 = Clock::now();
    const Eigen::MatrixXd a = linear_blend_skinning(r.mesh.V, vw, T);
    tl.push_back(ms_since(t0));
    t0 = Clock::now();
    const Eigen::MatrixXd b = dual_quaternion_skinning(r.mesh.V, vw, T);
    td.push_back(ms_since(t0));
  }
  row(n, "per frame: LBS", median(tl), "ms");
  row(n, "per frame: DQS", median(td), "ms");
  Conditioning c;
  const double tc = time_median([&] { c = reduced_laplacian_conditioning(L, pins); }, 1);
  row(n, "reduced Laplacian lambda_min (root handle pinned)", c.lambda_min, "");
  row(n, "reduced Laplacian lambda_max", c.lambda_max, "");
  row(n, "reduced Laplacian condition ratio", c.ratio, "", "Spectra, " + std::to_string(tc).substr(0, 6) + " ms");
}

// Quality figures of the three methods for one pose.
void quality(const std::string& set, const std::string& pose, const SkeletalDeformer& d, const BoneTransforms& T,
             const std::vector<Eigen::Vector3d>* unwrapped) {
  const double v0 = signed_volume(d.rest().V, d.rest().F);
  const Eigen::MatrixXd P = d.pose(T, nullptr, unwrapped), B = d.linear_blend(T), Q = d.dual_quaternion(T);
  for (auto [name, X] : {std::pair<std::string, const Eigen::MatrixXd*>{"poisson", &P}, {"lbs", &B}, {"dqs", &Q}}) {
    row(set, pose + " " + name + ": volume ratio", signed_volume(*X, d.rest().F) / v0, "");
    row(set, pose + " " + name + ": min edge-length ratio", min_edge_length_ratio(d.rest().V, *X, d.rest().F), "");
  }
}

Rig load_set(const std::string& name, const std::string& dir) {
  Rig r;
  r.name = name;
  r.mesh = read_mesh(dir + "/rest.obj");
  r.skel = make_skeleton(read_tgf(dir + "/skeleton.tgf"));
  r.handles = handles_from_values(read_dmat(dir + "/handles.dmat"), static_cast<int>(r.mesh.V.rows()),
                                  r.skel.bone_count());
  return r;
}

// The armadillo with a synthetic skeleton: a root bone at the centroid with a torso handle, and one
// bone from the centroid to each extremity (hands: extreme x; feet: lowest y on either side; the
// top: highest y), each with a sphere handle. Poses swing each limb about an axis across it.
Rig armadillo(const std::string& path) {
  Rig r;
  r.name = "armadillo";
  r.mesh = read_mesh(path);
  const Eigen::MatrixXd& V = r.mesh.V;
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const Eigen::RowVector3d c = V.colwise().mean();
  const std::vector<Eigen::RowVector3d> ends = bench::armadillo_extremities(V);
  Eigen::MatrixXd J(2 + ends.size(), 3);
  J.row(0) = c;
  J.row(1) = c + Eigen::RowVector3d(0, 0.05 * diag, 0);
  for (size_t e = 0; e < ends.size(); ++e) J.row(2 + e) = ends[e];
  Eigen::MatrixXi B(1 + ends.size(), 2);
  B.row(0) << 0, 1;
  for (size_t e = 0; e < ends.size(); ++e) B.row(1 + e) << 0, static_cast<int>(2 + e);
  r.skel = make_skeleton(J, B);
  std::vector<HandleSelector> sel;
  HandleSelector torso;
  torso.bone = 0;
  torso.centre = c.transpose();
  torso.radius = 0.16 * diag;
  sel.push_back(torso);
  for (size_t e = 0; e < ends.size(); ++e) {
    HandleSelector s;
    s.bone = static_cast<int>(1 + e);
    s.centre = ends[e].transpose();
    s.radius = 0.08 * diag;
    sel.push_back(s);
  }
  r.handles = handles_from_selectors(V, sel, r.skel.bone_count());
  return r;
}

std::vector<BoneTransforms> swing_poses(const Skeleton& s, int frames) {
  std::vector<BoneTransforms> out;
  for (int f = 0; f < frames; ++f) {
    std::vector<Eigen::Quaterniond> q(s.bone_count(), Eigen::Quaterniond::Identity());
    for (int b = 1; b < s.bone_count(); ++b) {
      const Eigen::Vector3d dir = (s.joints.row(s.bones(b, 1)) - s.joints.row(s.bones(b, 0))).transpose().normalized();
      const Eigen::Vector3d axis = dir.cross(Eigen::Vector3d(0, 0, 1)).normalized();
      q[b] = Eigen::AngleAxisd(0.7 * std::sin(2 * M_PI * f / frames + b), axis);
    }
    out.push_back(forward_kinematics(s, q));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 1;
  std::string arm;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--repeats") g_repeats = std::atoi(argv[a + 1]);
    else if (k == "--frames") g_frames = std::atoi(argv[a + 1]);
    else if (k == "--threads") threads = std::atoi(argv[a + 1]);
    else if (k == "--armadillo") arm = argv[a + 1];
  }
  set_thread_count(threads);
  std::printf("| module | data | measurement | median | unit | notes |\n|---|---|---|---|---|---|\n");
  row("setup", "threads", threads, "", "repeats " + std::to_string(g_repeats));
  const std::string data = std::string(DEFORM_DATA) + "/skinning";
  try {
    // Timings: the human with its own animation.
    Rig human = load_set("human", data + "/context-aware");
    const Eigen::MatrixXd Q = read_dmat(data + "/context-aware/pose.dmat");
    const int nf = pose_frame_count(Q, human.skel.bone_count());
    for (int f = 0; f < nf; f += std::max(1, nf / g_frames))
      human.poses.push_back(forward_kinematics(human.skel, pose_frame(Q, human.skel.bone_count(), f)));
    time_rig(human);
    // Timings: the armadillo.
    if (arm.empty()) arm = bench::extract_armadillo();
    if (!arm.empty()) {
      Rig a = armadillo(arm);
      a.poses = swing_poses(a.skel, g_frames);
      time_rig(a);
    }
    // Quality: cylinder twisted about its second bone's axis by 180 and 360 degrees (rotation
    // vectors, unwrapped for Poisson), and the human sequence.
    {
      Rig cyl = load_set("cylinder", data + "/cylinder");
      const SkeletalDeformer d(cyl.mesh, cyl.skel, cyl.handles, SkinningOptions{0.95, PinMode::kRootHandle, -1});
      const Eigen::Vector3d axis =
          (cyl.skel.joints.row(cyl.skel.bones(1, 1)) - cyl.skel.joints.row(cyl.skel.bones(1, 0))).transpose().normalized();
      for (double deg : {90.0, 180.0, 360.0}) {
        Eigen::MatrixXd rv = Eigen::MatrixXd::Zero(cyl.skel.bone_count(), 3);
        rv.row(1) = axis.transpose() * deg * M_PI / 180;
        const auto hints = unwrapped_rotation_vectors(cyl.skel, rv);
        const BoneTransforms T = forward_kinematics(cyl.skel, quaternions_from_rotation_vectors(rv));
        quality("cylinder", "twist " + std::to_string(int(deg)) + " deg", d, T, &hints);
      }
      const Eigen::MatrixXd QT = read_dmat(data + "/cylinder/pose_target.dmat");
      quality("cylinder", "pose_target (bend)", d, forward_kinematics(cyl.skel, pose_frame(QT, 2, 0)), nullptr);
    }
    {
      Rig h = load_set("human", data + "/context-aware");
      const SkeletalDeformer d(h.mesh, h.skel, h.handles, SkinningOptions{0.95, PinMode::kRootHandle, -1});
      const double v0 = signed_volume(h.mesh.V, h.mesh.F);
      double vmin[3] = {1e300, 1e300, 1e300}, vmax[3] = {0, 0, 0}, emin[3] = {1e300, 1e300, 1e300};
      for (int f = 0; f < nf; ++f) {
        const BoneTransforms T = forward_kinematics(h.skel, pose_frame(Q, h.skel.bone_count(), f));
        const Eigen::MatrixXd X[3] = {d.pose(T), d.linear_blend(T), d.dual_quaternion(T)};
        for (int m = 0; m < 3; ++m) {
          const double v = signed_volume(X[m], h.mesh.F) / v0;
          vmin[m] = std::min(vmin[m], v);
          vmax[m] = std::max(vmax[m], v);
          emin[m] = std::min(emin[m], min_edge_length_ratio(h.mesh.V, X[m], h.mesh.F));
        }
      }
      const char* names[3] = {"poisson", "lbs", "dqs"};
      for (int m = 0; m < 3; ++m) {
        row("human 394 frames", std::string(names[m]) + ": volume ratio min", vmin[m], "");
        row("human 394 frames", std::string(names[m]) + ": volume ratio max", vmax[m], "");
        row("human 394 frames", std::string(names[m]) + ": min edge-length ratio", emin[m], "");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_skinning: %s\n", e.what());
    return 1;
  }
  return 0;
}
