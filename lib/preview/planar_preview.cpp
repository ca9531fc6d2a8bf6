// A planar frame beside its source (planar_preview.hpp).
#include "preview/planar_preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/error.hpp"

namespace deform {

void draw_polyline(Rgba8Image& image, const Camera& camera, const Eigen::MatrixXd& points, bool closed, const Rgb8& colour) {
  const Eigen::Index n = points.rows();
  const auto plot = [&](double x, double y) {
    // A 2 x 2 block of pixels around the point: the line is 2 pixels wide.
    const double fx = std::floor(x - 0.5), fy = std::floor(y - 0.5);
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double px = fx + dx, py = fy + dy;
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        std::uint8_t* p = image.pixel(static_cast<int>(px), static_cast<int>(py));
        for (int c = 0; c < 3; ++c) p[c] = colour[c];
        p[3] = 255;
      }
  };
  for (Eigen::Index i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const Eigen::Vector3d a = camera.project(points.row(i).transpose());
    const Eigen::Vector3d b = camera.project(points.row((i + 1) % n).transpose());
    if (!a.allFinite() || !b.allFinite()) continue;
    // Clip the sample count: a segment far outside the picture is not walked pixel by pixel.
    const double len = std::min(std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y())), 4.0 * (image.width + image.height));
    const int steps = static_cast<int>(std::ceil(len)) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      plot(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()));
    }
  }
}

namespace {

/// The edges of one face, in face order (planar_job/boundary_crossings.hpp has the same for the
/// planar pipeline, a module this one cannot depend on).
Eigen::MatrixXi one_face_edges(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::array<int, 2>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (count[{std::min(a, b), std::max(a, b)}] == 1) edges.push_back({a, b});
    }
  Eigen::MatrixXi E(static_cast<Eigen::Index>(edges.size()), 2);
  for (size_t i = 0; i < edges.size(); ++i) E.row(static_cast<Eigen::Index>(i)) << edges[i][0], edges[i][1];
  return E;
}

}  // namespace

Rgba8Image planar_side_by_side(const Image& source, const Eigen::MatrixXd& cage, const TriMesh& frame,
                               const Eigen::MatrixXd* uv, const Camera& camera, const PreviewOptions& options) {
  if (source.width <= 0 || source.height <= 0) throw InternalError("planar_side_by_side", "an empty source image");
  const Rgb8 cage_colour{{220, 30, 30}};
  PreviewOptions o = options;
  o.lit = false;
  o.colour_bar = false;
  // Left: the source as a textured rectangle [0, w] x [0, h] (texture v up: the top row is v = 1).
  TriMesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, 0, source.width, 0, 0, source.width, source.height, 0, 0, source.height, 0;
  quad.F.resize(2, 3);
  quad.F << 0, 1, 2, 0, 2, 3;
  Eigen::MatrixXd quad_uv(4, 2);
  quad_uv << 0, 1, 1, 1, 1, 0, 0, 0;
  PreviewOptions left_opt = o;
  left_opt.edges = false;
  left_opt.uv = &quad_uv;
  left_opt.texture = &source;
  Rgba8Image left = render_mesh(quad, camera, left_opt);
  draw_polyline(left, camera, cage, true, cage_colour);
  // Right: the warped triangulation, its wireframe, the image of the cage's boundary.
  PreviewOptions right_opt = o;
  right_opt.edges = true;
  right_opt.uv = uv;
  right_opt.texture = uv ? &source : nullptr;
  Rgba8Image right = render_mesh(frame, camera, right_opt);
  const Eigen::MatrixXi E = one_face_edges(frame.F);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    Eigen::MatrixXd seg(2, 3);
    seg.row(0) = frame.V.row(E(e, 0));
    seg.row(1) = frame.V.row(E(e, 1));
    draw_polyline(right, camera, seg, false, cage_colour);
  }
  Rgba8Image out(2 * camera.width, camera.height);
  for (int y = 0; y < camera.height; ++y) {
    std::copy_n(left.pixel(0, y), 4 * static_cast<size_t>(camera.width), out.pixel(0, y));
    std::copy_n(right.pixel(0, y), 4 * static_cast<size_t>(camera.width), out.pixel(camera.width, y));
  }
  return out;
}

}  // namespace deform
