// The planar precompute stage (planar_coordinates_stage.hpp).
#include "planar_job/planar_coordinates_stage.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/parallel.hpp"
#include "core/row_blocked_product.hpp"
#include "mesh/mesh_io.hpp"
#include "planar/grid_mesh.hpp"
#include "planar/triangulate_cage.hpp"

namespace deform {
namespace {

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

/// The points and faces of a job's own 2D mesh, checked: z = 0 and every vertex inside the cage.
void user_mesh_points(const std::string& file, const TriMesh& m, const Cage& cage, Eigen::VectorXcd& z, Eigen::MatrixXi& F) {
  if (m.V.col(2).cwiseAbs().maxCoeff() > 0) throw InputError(file, "a planar mesh needs z = 0 at every vertex");
  z = m.V.col(0).cast<std::complex<double>>() + std::complex<double>(0, 1) * m.V.col(1).cast<std::complex<double>>();
  F = m.F;
  const auto inside = inside_cage(cage, z);
  for (Eigen::Index i = 0; i < inside.size(); ++i)
    if (!inside[i]) throw InputError(file, "vertex " + std::to_string(i) + " lies outside the cage");
}

/// The entry on a cache miss: points, faces, the method's matrices, and K whole (or its shape only).
Blob compute_entry(const Job& job, const PlanarInputs& in, const std::optional<TriMesh>& user_mesh, bool single,
                   bool blocked) {
  const Heartbeat alive("planar coordinates precompute");
  Blob b;
  Eigen::VectorXcd z;
  Eigen::MatrixXi F;
  if (user_mesh) {
    user_mesh_points(job.planar.mesh, *user_mesh, in.cage, z, F);
  } else if (in.whole_image) {
    const PlanarMesh pm = grid_mesh(in.image->width, in.image->height, job.planar.density);
    z = pm.z;
    F = pm.F;
  } else {
    const PlanarMesh pm = triangulate_cage(in.cage, job.planar.density);
    z = pm.z;
    F = pm.F;
  }
  b.put("points", Eigen::MatrixXcd(z));
  b.put("F", F);
  in.method->precompute(z, b);
  // The method's coordinates with its per-method matrices folded in (Szegő K = C M, P2P K = C N),
  // so that a frame is one product with the method's coefficients.
  nlohmann::json unused;
  in.method->load(b, unused);
  // A method that maps the points itself (maps_directly: MLS rigid) keeps a K of no columns.
  const bool direct = in.method->maps_directly();
  if (blocked) {
    Eigen::MatrixXi shape(1, 2);
    shape << static_cast<int>(z.size()), direct ? 0 : static_cast<int>(in.method->coordinates(z.head(std::min<Eigen::Index>(1, z.size()))).cols());
    b.put("K.shape", shape);
  } else {
    // Moved into the entry, not copied: K is most of the precompute's memory.
    if (direct && single) b.put("K", Eigen::MatrixXcf(z.size(), 0));
    else if (direct) b.put("K", Eigen::MatrixXcd(z.size(), 0));
    else if (single) b.put("K", Eigen::MatrixXcf(in.method->coordinates(z).cast<std::complex<float>>()));
    else b.put("K", in.method->coordinates(z));
  }
  return b;
}

}  // namespace

std::shared_ptr<PlanarCoordinates> planar_coordinates(const Job& job, const PlanarInputs& in, StageCache& cache) {
  const PlanarJob& p = job.planar;
  ContentHash key;
  key.add(in.cage.z.data(), sizeof(std::complex<double>) * in.cage.z.size());
  key.add(std::string_view(p.precision));
  key.add(p.density);
  in.method->hash(key);
  if (!p.mesh.empty()) key.add_file(p.mesh);
  // The same rectangle given as a cage is triangulated by CGAL, not gridded: a different shape.
  if (in.whole_image) key.add(std::string_view("whole image grid"));
  auto st = std::make_shared<PlanarCoordinates>();
  st->single = p.precision == "float";
  // Held whole or in blocks: decided before the cache (the entry holds K or not) from the points
  // the shape will have, exact for a job's own mesh.
  std::optional<TriMesh> user_mesh;
  if (!p.mesh.empty()) user_mesh = read_mesh(p.mesh);
  const double points = user_mesh ? double(user_mesh->V.rows()) : in.point_estimate;
  st->k_bytes = points * in.method->coordinate_columns() * (st->single ? 8.0 : 16.0);
  st->blocked = st->k_bytes > 0.5 * memory_budget();
  if (st->blocked) key.add(std::string_view("K evaluated in blocks"));
  const std::string inputs = "method " + p.method + ", cage of " + std::to_string(in.cage.z.size()) + " vertices, " +
                             (in.whole_image ? "whole image, " : "") + (p.mesh.empty() ? "density " + std::to_string(p.density) : std::string("the job's mesh")) +
                             ", " + p.precision + (st->blocked ? ", K in blocks" : "");
  st->blob = cache.get_or_compute(
      kPlanarCoordinatesStage, key, inputs, [&] { return compute_entry(job, in, user_mesh, st->single, st->blocked); },
      [&](const Blob& b) { return planar_entry_mismatch(b, *in.method, st->single, st->blocked); });
  st->z = st->blob.get_cd("points");
  st->F = st->blob.get_i("F");
  if (st->blocked) st->columns = st->blob.get_i("K.shape")(0, 1);
  else if (st->single) new (&st->Kf) PlanarCoordinates::FMap(st->blob.view<Eigen::MatrixXcf>("K")), st->columns = st->Kf.cols();
  else new (&st->K) PlanarCoordinates::CMap(st->blob.view<Eigen::MatrixXcd>("K")), st->columns = st->K.cols();
  st->block = st->blocked ? block_points(double(st->columns)) : 0;
  return st;
}

}  // namespace deform
