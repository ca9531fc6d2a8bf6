#include "planar_job/planar_inputs.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "planar/derivative_sample.hpp"
#include "planar/grid_mesh.hpp"
#include "planar_job/planar_methods.hpp"
#include "raster/checkerboard.hpp"

namespace deform {
namespace {
constexpr double kMaxShapePoints = 2e7;

std::string gigabytes(double bytes) {
  char t[32];
  if (bytes < 1e9) std::snprintf(t, sizeof t, "%.0f MB", bytes / 1e6);
  else std::snprintf(t, sizeof t, "%.1f GB", bytes / 1e9);
  return t;
}
/// A job without "cage": its method must map without one, and the domain is the whole image, read
/// here (its size is the grid's).
bool has_source_image(const PlanarJob& p) { return !p.image.empty() || p.checkerboard.width > 0; }

/// The source image: a file, or a generated checkerboard (no file; like a file's pixels it enters no
/// stage's cache key, since no cached stage depends on the image: frames warp it afresh).
Image load_source_image(const PlanarJob& p) {
  const CheckerboardSource& cb = p.checkerboard;
  return p.image.empty() ? checkerboard_image(cb.width, cb.height, cb.squares) : read_image(p.image);
}

std::string source_name(const PlanarJob& p) { return p.image.empty() ? std::string("the checkerboard") : p.image; }

void bind_whole_image(const Job& job, PlanarInputs& in) {
  if (in.method->needs_cage()) throw JobError(job.file, "/cage", "required field is missing");
  if (!has_source_image(job.planar))
    throw JobError(job.file, "/image",
                   "a job without a \"cage\" warps its whole image: give \"image\" or \"checkerboard\" (or a \"cage\")");
  in.image = load_source_image(job.planar);
  const double w = in.image->width, h = in.image->height;
  Eigen::VectorXcd frame(4);
  frame << std::complex<double>(0, 0), std::complex<double>(w, 0), std::complex<double>(w, h), std::complex<double>(0, h);
  in.cage = make_cage(frame, job.file + ": the image " + source_name(job.planar));
  in.method->bind_image_frame(in.cage);
}

}  // namespace

Eigen::VectorXcd read_cage_obj(const std::string& path) {
  std::istringstream in(read_file_bytes(path));
  std::vector<std::complex<double>> v;
  std::vector<int> order;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y;
      if (!(ls >> x >> y) || !std::isfinite(x) || !std::isfinite(y))
        throw InputError(path, "line " + std::to_string(lineno) + ": expected finite 'v x y [z]'");
      v.emplace_back(x, y);
    } else if (tag == "l" && order.empty()) {
      std::string tok;
      while (ls >> tok) {
        // An index is a positive integer (optionally `i/t`); std::stoi threw an uncaught "stoi" on `nan`.
        const std::string digits = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        errno = 0;
        const long i = std::strtol(digits.c_str(), &end, 10);
        if (digits.empty() || *end != '\0' || errno == ERANGE || i < 1 || i > 1000000000)
          throw InputError(path, "line " + std::to_string(lineno) + ": bad polyline index '" + tok + "'");
        order.push_back(static_cast<int>(i) - 1);
      }
      if (order.size() > 1 && order.front() == order.back()) order.pop_back();  // closed polyline
    }
  }
  if (order.empty())
    for (size_t i = 0; i < v.size(); ++i) order.push_back(static_cast<int>(i));
  Eigen::VectorXcd z(static_cast<Eigen::Index>(order.size()));
  for (size_t i = 0; i < order.size(); ++i) {
    if (order[i] < 0 || order[i] >= static_cast<int>(v.size()))
      throw InputError(path, "polyline index " + std::to_string(order[i] + 1) + " out of range");
    z[static_cast<Eigen::Index>(i)] = v[static_cast<size_t>(order[i])];
  }
  if (z.size() < 3) throw InputError(path, "a cage needs at least 3 vertices, found " + std::to_string(z.size()));
  return z;
}

PlanarInputs load_planar_inputs(const Job& job) {
  const PlanarJob& p = job.planar;
  PlanarInputs in;
  in.method = make_planar_method(job);
  in.whole_image = p.cage.size() == 0 && p.cage_obj.empty();
  if (in.whole_image) {
    bind_whole_image(job, in);
  } else {
    const Eigen::VectorXcd pts = p.cage_obj.empty() ? p.cage : read_cage_obj(p.cage_obj);
    in.cage = make_cage(pts, p.cage_obj.empty() ? job.file + ": /cage/points" : p.cage_obj);
    in.method->bind(in.cage);
  }
  // A triangulation with longest edge h has about area / (0.433 h^2) vertices, each a row of K. Beyond
  // memory, K is evaluated in blocks of points (prepare_planar, --max-memory); the points themselves,
  // their triangles and the derivative samples are held whole, so their count is bounded here.
  if (p.mesh.empty() && in.whole_image) {
    in.point_estimate = grid_mesh_points(in.image->width, in.image->height, p.density);
    if (!(in.point_estimate <= kMaxShapePoints)) {
      char m[200];
      std::snprintf(m, sizeof m, "a %.6g px grid over the %d x %d image has about %.3g points; the limit is 2e7 points: "
                    "use a larger density", p.density, in.image->width, in.image->height, in.point_estimate);
      throw JobError(job.file, "/density", m);
    }
  } else if (p.mesh.empty()) {
    // The triangulation keeps every cage vertex (a 20,000-vertex cage has 20,000 points at any density).
    // The boundary is refined to the density too: a long thin cage (one vertex at x = 2e9) has few
    // interior points but 1e8 on its boundary, refused by the triangulation with no file named.
    double perimeter = 0;
    for (Eigen::Index j = 0; j < in.cage.z.size(); ++j) perimeter += std::abs(in.cage.z[(j + 1) % in.cage.z.size()] - in.cage.z[j]);
    in.point_estimate = std::abs(signed_area(in.cage.z)) / (0.433 * p.density * p.density) + perimeter / p.density +
                        double(in.cage.z.size());
    if (!(in.point_estimate <= kMaxShapePoints)) {
      // %g: a cage at 1e150 px or a density of 1e-300 has 1e300 points, past any integer type (once
      // printed as -9223372036854775808)
      char m[200];
      std::snprintf(m, sizeof m, "a %.6g px triangulation of this cage has about %.3g points; the limit is 2e7 points: "
                    "use a larger density", p.density, in.point_estimate);
      throw JobError(job.file, "/density", m);
    }
  }
  // What is held whole whatever the blocking: the derivative coordinates of up to kDerivativeSamples
  // (20,000) points and
  // the method's matrices (Szego's M is n by n), each about s columns wide. A 20,000-vertex cage
  // needs 13 GB of them; it once passed an estimate without them and was killed for memory.
  const double columns = in.method->coordinate_columns();
  const double samples = p.mesh.empty() ? std::min(in.point_estimate, double(kDerivativeSamples)) : double(kDerivativeSamples);
  // The chapter-4 methods add their boundary least-squares systems (k samples by s functions) and the
  // boundary-fit matrices their frames keep, larger than the rest for a cage of many vertices.
  const double held = (samples + columns) * columns * 16.0 + in.method->precompute_bytes();
  if (held > 0.5 * memory_budget())
    throw JobError(job.file, "/cage", "a cage of " + std::to_string(in.cage.z.size()) + " vertices (" +
                                          std::to_string(static_cast<long long>(columns)) +
                                          " coordinate functions) needs about " + gigabytes(held) +
                                          " of boundary systems, derivative samples and method matrices, more than half of --max-memory (" +
                                          gigabytes(memory_budget()) + ")");
  if (has_source_image(p) && !in.whole_image) {
    in.image = load_source_image(p);
    const std::string source = source_name(p);
    const double w = in.image->width, h = in.image->height;
    const auto& z = in.cage.z;
    const double x0 = z.real().minCoeff(), x1 = z.real().maxCoeff(), y0 = z.imag().minCoeff(), y1 = z.imag().maxCoeff();
    if (x1 <= 0 || y1 <= 0 || x0 >= w || y0 >= h)
      throw JobError(job.file, "/cage", "the cage lies outside the image " + source + " (" +
                                            std::to_string(in.image->width) + " x " + std::to_string(in.image->height) + ")");
    if (x0 < 0 || y0 < 0 || x1 > w || y1 > h) log_warning(job.file + ": /cage extends beyond the image; outside is transparent");
  }
  in.out_width = job.output.width > 0 ? job.output.width : (in.image ? in.image->width : 0);
  in.out_height = job.output.height > 0 ? job.output.height : (in.image ? in.image->height : 0);
  if (!job.output.image.empty() && (in.out_width <= 0 || in.out_height <= 0))
    throw JobError(job.file, "/output/size", "an image output without a source image needs a size [width, height]");
  return in;
}

}  // namespace deform
