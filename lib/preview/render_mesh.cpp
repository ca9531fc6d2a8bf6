// The mesh picture (render_mesh.hpp): rasterize by bands, shade each band's visible pixels.
#include "preview/render_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/vertex_normals.hpp"
#include "preview/rasterize.hpp"

namespace deform {
namespace {

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }

/// Bilinear sample of a premultiplied image at texture coordinates (u, v), clamped at the border.
Eigen::Vector4d sample_texture(const Image& tex, double u, double v) {
  const double x = std::clamp(u * tex.width - 0.5, 0.0, tex.width - 1.0);
  const double y = std::clamp((1.0 - v) * tex.height - 0.5, 0.0, tex.height - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, tex.width - 1), y1 = std::min(y0 + 1, tex.height - 1);
  const double fx = x - x0, fy = y - y0;
  Eigen::Vector4d out = Eigen::Vector4d::Zero();
  const auto add = [&](int px, int py, double w) {
    const float* p = tex.pixel(px, py);
    out += w * Eigen::Vector4d(p[0], p[1], p[2], p[3]);
  };
  add(x0, y0, (1 - fx) * (1 - fy));
  add(x1, y0, fx * (1 - fy));
  add(x0, y1, (1 - fx) * fy);
  add(x1, y1, fx * fy);
  return out;
}

/// The finite min and max of `s` (NaN, NaN if none).
std::pair<double, double> finite_range(const Eigen::VectorXd& s) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (std::isfinite(s[i])) {
      lo = std::min(lo, s[i]);
      hi = std::max(hi, s[i]);
    }
  if (lo > hi) return {std::nan(""), std::nan("")};
  return {lo, hi};
}

/// Everything the shading of one pixel reads.
struct ShadeInputs {
  const TriMesh* mesh = nullptr;
  const PreviewOptions* opt = nullptr;
  const Eigen::VectorXd* scalar = nullptr;
  double lo = std::nan(""), hi = std::nan("");
  Eigen::Vector3d light, back;
  Eigen::MatrixXd face_normals;    ///< #F by 3 unit (flat shading)
  Eigen::MatrixXd vertex_normals;  ///< #V by 3 (Gouraud)
  std::vector<double> inv_height;  ///< 3 per face: 1 / (the face's projected height over edge k), for edges
};

Eigen::Vector3d base_colour(const ShadeInputs& in, int f, const float* b) {
  const PreviewOptions& o = *in.opt;
  const Eigen::MatrixXi& F = in.mesh->F;
  if (in.scalar) {
    const double s = b[0] * (*in.scalar)[F(f, 0)] + b[1] * (*in.scalar)[F(f, 1)] + b[2] * (*in.scalar)[F(f, 2)];
    return palette_colour_float(normalise_to_range(s, in.lo, in.hi), o.palette).cast<double>();
  }
  const Eigen::Vector3d surface(o.surface[0] / 255.0, o.surface[1] / 255.0, o.surface[2] / 255.0);
  if (o.texture && o.uv) {
    double u = 0, v = 0;
    for (int k = 0; k < 3; ++k) {
      u += b[k] * (*o.uv)(F(f, k), 0);
      v += b[k] * (*o.uv)(F(f, k), 1);
    }
    const Eigen::Vector4d t = sample_texture(*o.texture, u, v);
    return t.head<3>() + (1.0 - t[3]) * surface;  // premultiplied texture over the surface colour
  }
  return surface;
}

double lambert(const ShadeInputs& in, int f, const float* b) {
  Eigen::Vector3d n;
  if (in.opt->shading == Shading::kFlat) {
    n = in.face_normals.row(f).transpose();
  } else {
    n = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) n += b[k] * in.vertex_normals.row(in.mesh->F(f, k)).transpose();
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(in.face_normals.row(f).transpose());
  }
  // Two-sided: the side facing the viewer is lit (the face normal decides which side that is).
  if (in.face_normals.row(f).dot(in.back) < 0) n = -n;
  return kPreviewAmbient + kPreviewDiffuse * std::max(0.0, n.dot(in.light));
}

void shade_band(const ShadeInputs& in, const RasterBand& band, Rgba8Image& out, long& covered) {
  const PreviewOptions& o = *in.opt;
  for (int r = 0; r < band.rows; ++r)
    for (int x = 0; x < band.width; ++x) {
      const size_t i = static_cast<size_t>(r) * band.width + x;
      std::uint8_t* px = out.pixel(x, band.y0 + r);
      const int f = band.face[i];
      if (f < 0) continue;  // the background is already there
      ++covered;
      const float* b = &band.bary[3 * i];
      if (o.edges) {
        double d = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) d = std::min(d, b[k] / in.inv_height[3 * f + k]);
        if (d < 0.5 * o.edge_width) {
          for (int c = 0; c < 3; ++c) px[c] = o.edge_colour[c];
          continue;
        }
      }
      const Eigen::Vector3d c = base_colour(in, f, b) * (o.lit ? lambert(in, f, b) : 1.0);
      for (int k = 0; k < 3; ++k) px[k] = to_byte(c[k]);
    }
}

}  // namespace

Rgba8Image render_mesh(const TriMesh& mesh, const Camera& camera, const PreviewOptions& options,
                       const Eigen::VectorXd* vertex_scalar, PreviewStats* stats) {
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  if (mesh.V.cols() != 3 || mesh.F.cols() != 3 || (vertex_scalar && vertex_scalar->size() != nv) ||
      (options.uv && options.texture && (options.uv->rows() != nv || options.uv->cols() != 2)))
    throw InternalError("render_mesh", "mesh, scalar or texture coordinates of inconsistent sizes");
  ShadeInputs in;
  in.mesh = &mesh;
  in.opt = &options;
  in.scalar = vertex_scalar;
  in.light = preview_light(camera);
  in.back = -camera.forward;
  if (vertex_scalar) {
    const auto [lo, hi] = finite_range(*vertex_scalar);
    in.lo = std::isnan(options.scalar_min) ? lo : options.scalar_min;
    in.hi = std::isnan(options.scalar_max) ? hi : options.scalar_max;
  }
  Eigen::MatrixXd P(nv, 3);
  parallel_for(nv, 8192, [&](long b, long e) {
    for (long v = b; v < e; ++v) P.row(v) = camera.project(mesh.V.row(v).transpose()).transpose();
  });
  in.face_normals.resize(nf, 3);
  in.inv_height.assign(static_cast<size_t>(3 * nf), 0.0);
  parallel_for(nf, 4096, [&](long b, long e) {
    for (long f = b; f < e; ++f) {
      const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), p = mesh.V.row(mesh.F(f, 1)), q = mesh.V.row(mesh.F(f, 2));
      const Eigen::Vector3d n = (p - a).cross(q - a);
      const double len = n.norm();
      const Eigen::Vector3d unit = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d(-camera.forward);
      in.face_normals.row(f) = unit.transpose();
      // Distance to edge k (opposite vertex k) = b_k * h_k, h_k = 2 area / |edge k| in pixels.
      double pa[3][2];
      for (int k = 0; k < 3; ++k) {
        pa[k][0] = P(mesh.F(f, k), 0);
        pa[k][1] = P(mesh.F(f, k), 1);
      }
      const double area2 = std::abs((pa[1][0] - pa[0][0]) * (pa[2][1] - pa[0][1]) - (pa[2][0] - pa[0][0]) * (pa[1][1] - pa[0][1]));
      for (int k = 0; k < 3; ++k) {
        const int s = (k + 1) % 3, t = (k + 2) % 3;
        const double len_k = std::hypot(pa[t][0] - pa[s][0], pa[t][1] - pa[s][1]);
        in.inv_height[3 * f + k] = area2 > 0 ? len_k / area2 : 1.0;
      }
    }
  });
  if (options.shading == Shading::kGouraud) in.vertex_normals = vertex_normals(mesh.V, mesh.F);
  const Rgb8& bg = options.background;
  Rgba8Image out(camera.width, camera.height, bg[0], bg[1], bg[2], 255);
  const int bands = (camera.height + kRasterBandRows - 1) / kRasterBandRows;
  std::vector<long> covered(static_cast<size_t>(bands), 0);  // per band: summed in band order
  rasterize_bands(P, mesh.F, camera.width, camera.height, [&](const RasterBand& band) {
    shade_band(in, band, out, covered[band.y0 / kRasterBandRows]);
  });
  long total = 0;
  for (long c : covered) total += c;
  if (vertex_scalar && options.colour_bar && std::isfinite(in.lo) && std::isfinite(in.hi))
    draw_colour_bar(out, options.palette, in.lo, in.hi);
  if (stats) {
    stats->covered_pixels = total;
    stats->scalar_min = vertex_scalar ? in.lo : std::nan("");
    stats->scalar_max = vertex_scalar ? in.hi : std::nan("");
  }
  return out;
}

void draw_colour_bar(Rgba8Image& image, Palette palette, double lo, double hi) {
  if (image.width < 64 || image.height < 64) return;
  const int font = std::max(10, image.height / 48);
  const int bar_w = std::max(8, image.width / 64), bar_h = image.height / 2;
  const int x0 = std::max(4, image.width / 64), y0 = (image.height - bar_h) / 2;
  for (int y = 0; y < bar_h; ++y) {
    const Rgb8 c = palette_colour(1.0 - (y + 0.5) / bar_h, palette);
    for (int x = 0; x < bar_w; ++x) {
      std::uint8_t* p = image.pixel(x0 + x, y0 + y);
      for (int k = 0; k < 3; ++k) p[k] = c[k];
      p[3] = 255;
    }
  }
  const auto label = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  const std::uint8_t ink[3] = {0, 0, 0};
  draw_text(image, x0, y0 - font / 3, label(hi), font, ink);
  draw_text(image, x0, y0 + bar_h + font + font / 3, label(lo), font, ink);
}

}  // namespace deform
