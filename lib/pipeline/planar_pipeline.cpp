// The planar pipeline (thesis chapter 3): precompute the coordinate matrix of the shape's points
// (Cauchy-Green, with Szegő's correction matrix or the P2P solve matrix; or MLS), cached; per frame
// one complex matrix-vector product maps every point, then the image is warped and written.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/write_mesh.hpp"
#include "pipeline/planar_inputs.hpp"
#include "pipeline/triangle_quality.hpp"
#include "pipeline/prepared_job.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/map_points.hpp"
#include "planar/mls.hpp"
#include "planar/p2p.hpp"
#include "planar/szego.hpp"
#include "planar/quality.hpp"
#include "planar/triangulate_cage.hpp"
#include "raster/exr_write.hpp"
#include "raster/mip_sampler.hpp"
#include "raster/warp_image.hpp"

namespace deform {
namespace {

constexpr Eigen::Index kDerivativeSamples = 20000;

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// Why a loaded planar-coordinates entry does not fit the job, or "": every matrix of the method
// present with its type, finite, and sized against the cage (n vertices), the controls (p) and the
// entry's own point count m; face indices within the points. (A face index past the points crashed
// a run with SIGSEGV; K one column short gave wrong frames with exit 0.)
std::string planar_entry_mismatch(const Blob& b, const PlanarJob& p, int64_t n, int64_t controls) {
  using Eigen::MatrixXcd;
  std::string why = b.mismatch<MatrixXcd>("points", -1, 1);
  if (!why.empty()) return why;
  const int64_t m = b.rows("points");
  if (!(why = b.mismatch<Eigen::MatrixXi>("F", -1, 3)).empty()) return why;
  const auto F = b.view<Eigen::MatrixXi>("F");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= m)) return "entry 'F' has a face index outside the points";
  const bool mls = p.method == "mls", p2p = p.method == "p2p";
  const int64_t k_cols = (mls || p2p) ? controls : n;
  why = p.precision == "float" ? b.mismatch<Eigen::MatrixXcf>("K", m, k_cols) : b.mismatch<MatrixXcd>("K", m, k_cols);
  if (!why.empty()) return why;
  if (mls || p2p) {
    if (!(why = b.mismatch<MatrixXcd>("Kc", controls, mls ? controls : n)).empty()) return why;
  }
  if (!mls) {
    if (!(why = b.mismatch<MatrixXcd>("D1", -1, n)).empty()) return why;
    if (b.rows("D1") > m) return "entry 'D1' has more rows than there are points";
  }
  if (p.method == "szego" && !(why = b.mismatch<MatrixXcd>("M", n, n)).empty()) return why;
  if (p2p && !(why = b.mismatch<MatrixXcd>("P", n, controls)).empty()) return why;
  return "";
}

}  // namespace

PreparedJob prepare_planar(const Job& job, StageCache& cache, Stage last) {
  const PlanarJob& p = job.planar;
  auto in = std::make_shared<PlanarInputs>(load_planar_inputs(job));
  const auto t0 = std::chrono::steady_clock::now();
  // Cache key: the oriented cage, the shape source, the method and every parameter of the matrices.
  ContentHash key;
  key.add(in->cage.z.data(), sizeof(std::complex<double>) * in->cage.z.size());
  key.add(std::string_view(p.method));
  key.add(std::string_view(p.precision));
  key.add(p.density);
  key.add(p.lambda);
  key.add(p.alpha);
  key.add(static_cast<int64_t>(p.szego_samples));
  key.add(in->controls.data(), sizeof(std::complex<double>) * in->controls.size());
  if (!p.mesh.empty()) key.add_file(p.mesh);
  const Blob blob = cache.get_or_compute(kPlanarCoordinatesStage, key, [&] {
    const Heartbeat alive("planar coordinates precompute");
    Blob b;
    Eigen::VectorXcd z;
    Eigen::MatrixXi F;
    if (!p.mesh.empty()) {
      const TriMesh m = read_mesh(p.mesh);
      if (m.V.col(2).cwiseAbs().maxCoeff() > 0) throw InputError(p.mesh, "a planar mesh needs z = 0 at every vertex");
      z = m.V.col(0).cast<std::complex<double>>() + std::complex<double>(0, 1) * m.V.col(1).cast<std::complex<double>>();
      F = m.F;
      const auto inside = inside_cage(in->cage, z);
      for (Eigen::Index i = 0; i < inside.size(); ++i)
        if (!inside[i]) throw InputError(p.mesh, "vertex " + std::to_string(i) + " lies outside the cage");
    } else {
      const PlanarMesh pm = triangulate_cage(in->cage, p.density);
      z = pm.z;
      F = pm.F;
    }
    b.put("points", Eigen::MatrixXcd(z));
    b.put("F", F);
    Eigen::MatrixXcd K;
    if (p.method == "mls") {
      K = mls_coordinates(in->controls, z, p.alpha);
      b.put("Kc", Eigen::MatrixXcd(mls_coordinates(in->controls, in->controls, p.alpha)));
    } else {
      K = cauchy_green(in->cage, z);
      // |g'| figures: first-derivative coordinates at the points off the cage vertices (singular
      // there), at most kDerivativeSamples of them spread evenly: the exact |g'| range of the
      // holomorphic map, while folds of the written triangles are counted on every triangle.
      const Eigen::VectorXi off = points_off_vertices(in->cage, z);
      const Eigen::Index stride = std::max<Eigen::Index>(1, (off.size() + kDerivativeSamples - 1) / kDerivativeSamples);
      Eigen::VectorXcd zo((off.size() + stride - 1) / stride);
      for (Eigen::Index i = 0; i < zo.size(); ++i) zo[i] = z[off[i * stride]];
      b.put("D1", Eigen::MatrixXcd(cauchy_green_d1(in->cage, zo)));
      if (p.method == "szego") b.put("M", szego_matrix(in->cage, p.szego_samples));
      if (p.method == "p2p") {
        b.put("P", p2p_matrix(in->cage, in->controls, p.lambda));
        b.put("Kc", Eigen::MatrixXcd(cauchy_green(in->cage, in->controls)));
      }
    }
    // Fold the per-method matrix into the coordinates: Szegő G = C M (n columns), P2P C N (p columns),
    // so that a frame is one product with the targets alone.
    if (b.has("M")) K = K * b.get_cd("M");
    if (b.has("P")) K = K * b.get_cd("P");
    if (p.precision == "float") b.put("K", Eigen::MatrixXcf(K.cast<std::complex<float>>()));
    else b.put("K", K);
    return b;
  }, [&](const Blob& b) { return planar_entry_mismatch(b, p, in->cage.z.size(), in->controls.size()); });
  // The large matrices (K, D1) are views into the cache entry (a mapped file on a hit): a farm task
  // pays no copy of them; the small ones are copied.
  using CMap = Eigen::Map<const Eigen::MatrixXcd>;
  using FMap = Eigen::Map<const Eigen::MatrixXcf>;
  struct State {
    Blob blob;  // owns what the views point into
    Eigen::VectorXcd z;
    Eigen::MatrixXi F;
    CMap K{nullptr, 0, 0}, D1{nullptr, 0, 0};
    FMap Kf{nullptr, 0, 0};
    Eigen::MatrixXcd Kc, M, P;
    Eigen::MatrixXd uv;
    std::shared_ptr<BoundaryFit> fit;  // cage methods: Cauchy-Green limits at boundary samples
    std::shared_ptr<MipPyramid> pyramid;
  };
  auto st = std::make_shared<State>();
  st->blob = blob;
  st->z = blob.get_cd("points");
  st->F = blob.get_i("F");
  if (p.precision == "float") new (&st->Kf) FMap(blob.view<Eigen::MatrixXcf>("K"));
  else new (&st->K) CMap(blob.view<Eigen::MatrixXcd>("K"));
  if (blob.has("Kc")) st->Kc = blob.get_cd("Kc");
  if (blob.has("D1")) new (&st->D1) CMap(blob.view<Eigen::MatrixXcd>("D1"));
  if (p.method == "cauchy-green" || p.method == "szego") st->fit = std::make_shared<BoundaryFit>(make_boundary_fit(in->cage));
  if (blob.has("M")) st->M = blob.get_cd("M");
  if (blob.has("P")) st->P = blob.get_cd("P");
  st->uv.resize(st->z.size(), 2);
  st->uv.col(0) = st->z.real();
  st->uv.col(1) = st->z.imag();
  if (in->image && !job.output.image.empty()) st->pyramid = std::make_shared<MipPyramid>(build_mip_pyramid(*in->image));
  PreparedJob out;
  out.summary["method"] = p.method;
  out.summary["cage_vertices"] = in->cage.z.size();
  out.summary["cage_was_clockwise"] = in->cage.was_clockwise;
  out.summary["points"] = st->z.size();
  out.summary["triangles"] = st->F.rows();
  out.summary["precision"] = p.precision;
  out.summary["precompute_ms"] = ms_since(t0);
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  out.solve_frame = [in, st, jp](int frame) {
    const Job& job = *jp;
    const PlanarJob& p = job.planar;
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXcd target = planar_targets(job, in->cage, frame);
    // The coefficients c of g = sum_j k_j c_j: the target cage itself (Cauchy-Green), its Szegő
    // correction c = M f (3.3.1), the P2P solve c = P q (3.3.2); MLS maps by the targets directly.
    Eigen::VectorXcd c;
    if (p.method == "cauchy-green" || p.method == "mls") c = target;
    else if (p.method == "szego") c = st->M * target;
    else c = st->P * target;
    // One product of the effective coordinates (K, K M or K N: precomputed) with the frame's targets.
    const Eigen::VectorXcd w =
        p.precision == "float"
            ? Eigen::VectorXcd(map_points(st->Kf, Eigen::VectorXcf(target.cast<std::complex<float>>())).cast<std::complex<double>>())
            : map_points(st->K, target);
    nlohmann::json r;
    r["map_ms"] = ms_since(t0);
    if (!w.allFinite())
      throw RuntimeFailure(job.file + ": frame " + std::to_string(frame) + ": the map produced non-finite points");
    // Checked before any output of the frame is written: a failure inside the rasterizer came after
    // the OBJ, leaving a frame half written (targets at 1e308 did).
    if (!job.output.image.empty()) {
      Eigen::Index worst = 0;
      const double reach = w.real().cwiseAbs().cwiseMax(w.imag().cwiseAbs()).maxCoeff(&worst);
      if (reach > kMaxWarpCoordinate) {
        char at[96];
        std::snprintf(at, sizeof at, "(%.6g, %.6g)", w[worst].real(), w[worst].imag());
        throw JobError(job.file, "/keys", "frame " + std::to_string(frame) + ": the mapped shape reaches " + at +
                                              ", beyond the +-1048576 px the image warp draws; check the key targets");
      }
    }
    Eigen::MatrixXd xy(w.size(), 2);
    xy.col(0) = w.real();
    xy.col(1) = w.imag();
    nlohmann::json q = triangle_quality(st->uv, xy, st->F);
    if (st->fit) {  // distance of the mapped boundary to the target cage (Szegő's eq. 3.10 measure)
      const FitError fe = fit_error(*st->fit, target, c);
      q["fit_mean"] = fe.mean;
      q["fit_max"] = fe.max;
    } else {  // control points: how closely they meet their targets
      const Eigen::ArrayXd d = (st->Kc * c - target).array().abs();
      q["control_error_mean"] = d.mean();
      q["control_error_max"] = d.maxCoeff();
    }
    if (st->D1.size() > 0) {  // exact |g'| of the holomorphic map at the shape points
      const DerivativeRange dr = derivative_range(st->D1, c);
      q["min_abs_derivative"] = dr.min;
      q["max_abs_derivative"] = dr.max;
    }
    r["quality"] = std::move(q);
    if (!job.output.mesh.empty()) {
      Eigen::MatrixXd V = Eigen::MatrixXd::Zero(w.size(), 3);
      V.leftCols(2) = xy;
      // Texture coordinates: the source positions, normalised to the image (v up, as OBJ expects).
      Eigen::MatrixXd tex = st->uv;
      if (in->image) {
        tex.col(0) /= in->image->width;
        tex.col(1) = 1.0 - tex.col(1).array() / in->image->height;
      }
      write_mesh(expand_frame_pattern(job.output.mesh, frame), V, st->F, &tex);
    }
    if (!job.output.image.empty()) {
      const auto t1 = std::chrono::steady_clock::now();
      WarpOptions wo;
      wo.width = in->out_width;
      wo.height = in->out_height;
      wo.supersamples = p.supersamples;
      // One frame buffer per worker thread, reused frame after frame: a 2048^2 RGBA float frame is
      // 64 MB, and faulting in fresh pages each frame cost more than the rasterization.
      thread_local Image img;
      warp_image_into(*st->pyramid, st->uv, xy, st->F, wo, img);
      r["raster_ms"] = ms_since(t1);
      const auto t2 = std::chrono::steady_clock::now();
      ExrOptions eo;
      eo.half = job.output.half;
      eo.crop_transparent = true;  // data window = the pixels the shape covers, display window = the frame
      write_exr(expand_frame_pattern(job.output.image, frame), img, eo);
      r["exr_write_ms"] = ms_since(t2);
    }
    r["frame_ms"] = ms_since(t0);
    return r;
  };
  return out;
}

}  // namespace deform
