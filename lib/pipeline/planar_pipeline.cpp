// The planar pipeline (thesis chapters 3 and 4): the job's method (planar_method.hpp, whichever it is)
// precomputes the coordinate matrix K of the shape's points, cached; per frame it maps its key to
// coefficients c and one complex matrix-vector product K c maps every point, then the image is
// warped and written. A K beyond half of --max-memory is never held: each frame evaluates it a block
// of points at a time (the frame then costs a precompute), with the same bytes as a whole K.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/parallel.hpp"
#include "core/row_blocked_product.hpp"
#include "core/output_pattern.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/write_mesh.hpp"
#include "pipeline/planar_conformal_options.hpp"
#include "pipeline/planar_inputs.hpp"
#include "pipeline/triangle_quality.hpp"
#include "pipeline/prepared_job.hpp"
#include "planar/map_points.hpp"
#include "planar/triangulate_cage.hpp"
#include "raster/exr_write.hpp"
#include "raster/mip_sampler.hpp"
#include "raster/warp_image.hpp"

namespace deform {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// Why a loaded planar-coordinates entry does not fit the job, or "": the shape's points, faces within
// them (a face index past the points crashed a run with SIGSEGV) and K with one row per point (or,
// blocked, K's shape), then the method's own matrices and K's columns (K one column short gave wrong
// frames with exit 0).
std::string planar_entry_mismatch(const Blob& b, const PlanarMethod& method, bool single, bool blocked) {
  std::string why = b.mismatch<Eigen::MatrixXcd>("points", -1, 1);
  if (!why.empty()) return why;
  const int64_t m = b.rows("points");
  if (!(why = b.mismatch<Eigen::MatrixXi>("F", -1, 3)).empty()) return why;
  const auto F = b.view<Eigen::MatrixXi>("F");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= m)) return "entry 'F' has a face index outside the points";
  int64_t s = 0;
  if (blocked) {
    if (!(why = b.mismatch<Eigen::MatrixXi>("K.shape", 1, 2)).empty()) return why;
    const auto shape = b.view<Eigen::MatrixXi>("K.shape");
    if (shape(0, 0) != m) return "entry 'K.shape' has " + std::to_string(shape(0, 0)) + " rows for " + std::to_string(m) + " points";
    s = shape(0, 1);
  } else {
    why = single ? b.mismatch<Eigen::MatrixXcf>("K", m, -1) : b.mismatch<Eigen::MatrixXcd>("K", m, -1);
    if (!why.empty()) return why;
    s = single ? b.view<Eigen::MatrixXcf>("K").cols() : b.view<Eigen::MatrixXcd>("K").cols();
  }
  return method.cached_mismatch(b, m, s);
}

// Points per block of a blocked K: a quarter of --max-memory over the threads that may each hold
// one (the double block and its float copy), in whole row blocks of the methods' products so
// that a row's bytes do not depend on the blocking (core/row_blocked_product.hpp).
Eigen::Index block_points(double columns) {
  const double per_point = std::max(1.0, columns) * (16.0 + 8.0);
  const double rows = 0.25 * memory_budget() / (double(std::max(1, thread_count())) * per_point);
  const double blocks = std::floor(rows / double(kProductRowBlock));
  return kProductRowBlock * static_cast<Eigen::Index>(std::clamp(blocks, 1.0, 1e6));
}

}  // namespace

PreparedJob prepare_planar(const Job& job, StageCache& cache, Stage last) {
  const PlanarJob& p = job.planar;
  auto in = std::make_shared<PlanarInputs>(load_planar_inputs(job));
  const auto t0 = std::chrono::steady_clock::now();
  // Cache key: the oriented cage, the shape source, the precision and the method's own parameters.
  ContentHash key;
  key.add(in->cage.z.data(), sizeof(std::complex<double>) * in->cage.z.size());
  key.add(std::string_view(p.precision));
  key.add(p.density);
  in->method->hash(key);
  if (!p.mesh.empty()) key.add_file(p.mesh);
  const bool single = p.precision == "float";
  // Held whole or in blocks: decided before the cache (the entry holds K or not) from the points
  // the shape will have, exact for a job's own mesh.
  std::optional<TriMesh> user_mesh;
  if (!p.mesh.empty()) user_mesh = read_mesh(p.mesh);
  const double points = user_mesh ? double(user_mesh->V.rows()) : in->point_estimate;
  const double k_bytes = points * in->method->coordinate_columns() * (single ? 8.0 : 16.0);
  const bool blocked = k_bytes > 0.5 * memory_budget();
  if (blocked) key.add(std::string_view("K evaluated in blocks"));
  const Blob blob = cache.get_or_compute(kPlanarCoordinatesStage, key, [&] {
    const Heartbeat alive("planar coordinates precompute");
    Blob b;
    Eigen::VectorXcd z;
    Eigen::MatrixXi F;
    if (user_mesh) {
      const TriMesh& m = *user_mesh;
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
    in->method->precompute(z, b);
    // The method's coordinates with its per-method matrices folded in (Szegő K = C M, P2P K = C N),
    // so that a frame is one product with the method's coefficients.
    nlohmann::json unused;
    in->method->load(b, unused);
    if (blocked) {
      Eigen::MatrixXi shape(1, 2);
      shape << static_cast<int>(z.size()), static_cast<int>(in->method->coordinates(z.head(std::min<Eigen::Index>(1, z.size()))).cols());
      b.put("K.shape", shape);
    } else {
      // Moved into the entry, not copied: K is most of the precompute's memory.
      if (single) b.put("K", Eigen::MatrixXcf(in->method->coordinates(z).cast<std::complex<float>>()));
      else b.put("K", in->method->coordinates(z));
    }
    return b;
  }, [&](const Blob& b) { return planar_entry_mismatch(b, *in->method, single, blocked); });
  // K is a view into the cache entry (a mapped file on a hit): a farm task pays no copy of it.
  using CMap = Eigen::Map<const Eigen::MatrixXcd>;
  using FMap = Eigen::Map<const Eigen::MatrixXcf>;
  struct State {
    Blob blob;  // owns what the views point into
    Eigen::VectorXcd z;
    Eigen::MatrixXi F;
    CMap K{nullptr, 0, 0};
    FMap Kf{nullptr, 0, 0};
    Eigen::MatrixXd uv;
    std::shared_ptr<MipPyramid> pyramid;
  };
  auto st = std::make_shared<State>();
  st->blob = blob;
  st->z = blob.get_cd("points");
  st->F = blob.get_i("F");
  Eigen::Index columns = 0;
  if (blocked) columns = blob.get_i("K.shape")(0, 1);
  else if (single) new (&st->Kf) FMap(st->blob.view<Eigen::MatrixXcf>("K")), columns = st->Kf.cols();
  else new (&st->K) CMap(st->blob.view<Eigen::MatrixXcd>("K")), columns = st->K.cols();
  const Eigen::Index block = blocked ? block_points(double(columns)) : 0;
  st->uv.resize(st->z.size(), 2);
  st->uv.col(0) = st->z.real();
  st->uv.col(1) = st->z.imag();
  if (in->image && !job.output.image.empty()) st->pyramid = std::make_shared<MipPyramid>(build_mip_pyramid(*in->image));
  PreparedJob out;
  in->method->load(blob, out.summary);
  warn_unmet_tolerance(job.file, out.summary);
  out.summary["method"] = p.method;
  out.summary["cage_vertices"] = in->cage.z.size();
  out.summary["cage_was_clockwise"] = in->cage.was_clockwise;
  out.summary["points"] = st->z.size();
  out.summary["triangles"] = st->F.rows();
  out.summary["precision"] = p.precision;
  if (blocked) {
    out.summary["coordinates_in_blocks"] = {{"points_per_block", block},
                                            {"blocks", (st->z.size() + block - 1) / block},
                                            {"whole_K_bytes", k_bytes},
                                            {"max_memory_bytes", memory_budget()}};
    log_warning(job.file + ": the coordinate matrix would take " + std::to_string(static_cast<long long>(k_bytes / 1e6)) +
                " MB, more than half of --max-memory: every frame evaluates it in blocks of " + std::to_string(block) +
                " points (each frame then costs about a precompute)");
  }
  out.summary["precompute_ms"] = ms_since(t0);
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  out.solve_frame = [in, st, jp, columns, block](int frame) {
    const Job& job = *jp;
    const PlanarJob& p = job.planar;
    const auto t0 = std::chrono::steady_clock::now();
    // The method's coefficients of the frame (its key interpolated its own way), and its figures.
    nlohmann::json q;
    const Eigen::VectorXcd c = in->method->coefficients(frame, q);
    if (c.size() != columns)
      throw RuntimeFailure(job.file + ": frame " + std::to_string(frame) + ": the method gave " + std::to_string(c.size()) +
                           " coefficients for a coordinate matrix of " + std::to_string(columns) + " columns");
    // One product of the precomputed coordinates with the frame's coefficients; blocked, the same
    // product a block of rows at a time (map_points' rows do not depend on the blocking).
    const bool single = p.precision == "float";
    const Eigen::VectorXcf cf = c.cast<std::complex<float>>();
    Eigen::VectorXcd w;
    if (block == 0) {
      w = single ? Eigen::VectorXcd(map_points(st->Kf, cf).cast<std::complex<double>>()) : map_points(st->K, c);
    } else {
      w.resize(st->z.size());
      for (Eigen::Index r0 = 0; r0 < st->z.size(); r0 += block) {
        const Eigen::Index len = std::min(block, st->z.size() - r0);
        const Eigen::MatrixXcd Kb = in->method->coordinates(st->z.segment(r0, len));
        if (single) w.segment(r0, len) = map_points(Eigen::MatrixXcf(Kb.cast<std::complex<float>>()), cf).cast<std::complex<double>>();
        else w.segment(r0, len) = map_points(Kb, c);
      }
    }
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
    q.update(triangle_quality(st->uv, xy, st->F));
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
