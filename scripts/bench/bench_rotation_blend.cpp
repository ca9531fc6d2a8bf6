// The per-face rotation blend (thesis section 2.3.2) with its blended faces two at a time
// (blend_rotations, blended_face_rotation_pair) beside the same sums one face at a time
// (blended_face_rotation: the route before the pairing, the same bits), in one run.
//
//   bench_rotation_blend [--repeats N]
//
// Fields: animation_with_skeleton.fbx's shape (2112 faces, 14 bones, every face 3 to 5 bones, as its
// asset weights) and a harmonic-like one (a third of the faces one bone). Prints markdown rows:
// ns per face, medians of N repeats of 200 blends each.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "skinning/blended_face_rotation.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"

using namespace deform;
using Clock = std::chrono::steady_clock;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

SparseWeights field(int faces, int bones, int min_bones, int max_bones, std::mt19937_64& g) {
  SparseWeights w;
  std::uniform_real_distribution<double> u(0.05, 1);
  for (int f = 0; f < faces; ++f) {
    const int k = min_bones + static_cast<int>(g() % (max_bones - min_bones + 1));
    std::vector<double> h(k);
    double t = 0;
    for (double& x : h) t += (x = u(g));
    std::sort(h.begin(), h.end(), std::greater<double>());
    for (int i = 0; i < k; ++i) {
      w.bone.push_back((f / 7 + 3 * i) % bones);
      w.weight.push_back(h[i] / t);
    }
    w.offset.push_back(static_cast<int>(w.bone.size()));
  }
  return w;
}

// The one-face route: each blended face's sum as blend_rotations forms it, then blended_face_rotation.
std::vector<Eigen::Matrix3d> one_at_a_time(const SparseWeights& w, const std::vector<Eigen::Quaterniond>& q) {
  const int nb = static_cast<int>(q.size()), nf = w.rows();
  std::vector<Eigen::Vector3d> rel(static_cast<size_t>(nb) * nb);
  for (int a = 0; a < nb; ++a)
    for (int b = 0; b < nb; ++b) rel[static_cast<size_t>(a) * nb + b] = rotation_vector_from_quaternion(q[a].conjugate() * q[b]);
  std::vector<Eigen::Matrix3d> R(nf);
  for (int f = 0; f < nf; ++f) {
    const int e0 = w.offset[f], e1 = w.offset[f + 1], d = w.bone[e0];
    if (e1 - e0 == 1) {
      R[f] = q[d].toRotationMatrix();
      continue;
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0;
    for (int e = e0; e < e1; ++e) total += w.weight[e];
    for (int e = e0 + 1; e < e1; ++e) sum += w.weight[e] * rel[static_cast<size_t>(d) * nb + w.bone[e]];
    R[f] = blended_face_rotation(q[d], sum, total);
  }
  return R;
}
}  // namespace

int main(int argc, char** argv) {
  int repeats = 15;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--repeats") repeats = std::max(1, std::atoi(argv[++i]));
  set_thread_count(1);
  std::mt19937_64 g(5);
  std::normal_distribution<double> n;
  std::vector<Eigen::Quaterniond> q(14);
  for (auto& r : q) r = Eigen::Quaterniond(n(g), n(g), n(g), n(g)).normalized();
  struct Case {
    const char* name;
    SparseWeights w;
  };
  const Case cases[] = {{"asset-like, 3-5 bones per face", field(2112, 14, 3, 5, g)},
                        {"harmonic-like, 1-3 bones per face", field(2112, 14, 1, 3, g)}};
  std::printf("| field (2112 faces, 14 bones) | one face at a time ns/face | blend_rotations (pairs) ns/face | ratio | same bits |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    std::vector<double> t_one, t_pair;
    bool same = true;
    for (int r = 0; r < repeats; ++r) {
      std::vector<Eigen::Matrix3d> A, B;
      auto t0 = Clock::now();
      for (int i = 0; i < 200; ++i) A = one_at_a_time(c.w, q);
      auto t1 = Clock::now();
      for (int i = 0; i < 200; ++i) B = blend_rotations(c.w, q);
      auto t2 = Clock::now();
      t_one.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / 200 / c.w.rows());
      t_pair.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / 200 / c.w.rows());
      for (int f = 0; f < c.w.rows(); ++f) same = same && std::memcmp(A[f].data(), B[f].data(), sizeof(double) * 9) == 0;
    }
    const double a = median(t_one), b = median(t_pair);
    std::printf("| %s | %.1f | %.1f | %.2f | %s |\n", c.name, a, b, b / a, same ? "yes" : "NO");
  }
  return 0;
}
