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

/// round(255 v) for v clamped to [0, 1] (half up; no libm call per pixel).
std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(255.0 * std::clamp(v, 0.0, 1.0) + 0.5); }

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

/// What the shading reads of one face, gathered once so that a pixel touches one record.
struct FaceShade {
  double n[3];       ///< unit face normal (world), turned towards the viewer (two-sided lighting)
  double corner[9];  ///< Gouraud: the vertex normals at corners 0, 1, 2, turned alike
  double s[3];       ///< the scalar at the corners
  double uv[6];      ///< texture coordinates at the corners
  double rgb[9];     ///< per-vertex colours at the corners (PreviewOptions::vertex_colours)
  double h[3];       ///< projected height over edge k (pixels): distance to edge k = b_k h_k
};

/// Everything the shading of one pixel reads.
struct ShadeInputs {
  const PreviewOptions* opt = nullptr;
  bool scalar = false, textured = false, coloured = false;
  double lo = std::nan(""), hi = std::nan("");
  Eigen::Vector3d light, surface;
  std::vector<FaceShade> faces;
};

Eigen::Vector3d base_colour(const ShadeInputs& in, const FaceShade& fs, const float* b) {
  const PreviewOptions& o = *in.opt;
  if (in.scalar) {
    const double s = b[0] * fs.s[0] + b[1] * fs.s[1] + b[2] * fs.s[2];
    return palette_colour_float(normalise_to_range(s, in.lo, in.hi), o.palette).cast<double>();
  }
  if (in.coloured)
    return Eigen::Vector3d(b[0] * fs.rgb[0] + b[1] * fs.rgb[3] + b[2] * fs.rgb[6],
                           b[0] * fs.rgb[1] + b[1] * fs.rgb[4] + b[2] * fs.rgb[7],
                           b[0] * fs.rgb[2] + b[1] * fs.rgb[5] + b[2] * fs.rgb[8]);
  if (in.textured) {
    const double u = b[0] * fs.uv[0] + b[1] * fs.uv[2] + b[2] * fs.uv[4];
    const double v = b[0] * fs.uv[1] + b[1] * fs.uv[3] + b[2] * fs.uv[5];
    const Eigen::Vector4d t = sample_texture(*o.texture, u, v);
    return t.head<3>() + (1.0 - t[3]) * in.surface;  // premultiplied texture over the surface colour
  }
  return in.surface;
}

double lambert(const ShadeInputs& in, const FaceShade& fs, const float* b) {
  Eigen::Vector3d n(fs.n[0], fs.n[1], fs.n[2]);
  if (in.opt->shading == Shading::kGouraud) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) g += b[k] * Eigen::Vector3d(fs.corner[3 * k], fs.corner[3 * k + 1], fs.corner[3 * k + 2]);
    const double len = g.norm();
    if (len > 0) n = g / len;
  }
  return kPreviewAmbient + kPreviewDiffuse * std::max(0.0, n.dot(in.light));
}

void shade_band(const ShadeInputs& in, const RasterBand& band, Rgba8Image& out, long& covered) {
  const PreviewOptions& o = *in.opt;
  for (int r = 0; r < band.rows; ++r) {
    std::uint8_t* row = out.pixel(0, band.y0 + r);
    for (int x = 0; x < band.width; ++x) {
      const size_t i = static_cast<size_t>(r) * band.width + x;
      const int f = band.face[i];
      if (f < 0) continue;  // the background is already there
      ++covered;
      std::uint8_t* px = row + 4 * static_cast<size_t>(x);
      const FaceShade& fs = in.faces[f];
      const float* b = &band.bary[3 * i];
      if (o.edges) {
        const double d = std::min({b[0] * fs.h[0], b[1] * fs.h[1], b[2] * fs.h[2]});
        if (d < 0.5 * o.edge_width) {
          for (int c = 0; c < 3; ++c) px[c] = o.edge_colour[c];
          continue;
        }
      }
      const Eigen::Vector3d c = base_colour(in, fs, b) * (o.lit ? lambert(in, fs, b) : 1.0);
      for (int k = 0; k < 3; ++k) px[k] = to_byte(c[k]);
    }
  }
}

/// Gather face f's shading record.
void gather_face(const TriMesh& mesh, const Eigen::MatrixXd& P, const Eigen::MatrixXd* VN, const Eigen::VectorXd* scalar,
                 const Eigen::MatrixXd* uv, const Eigen::MatrixXf* rgb, const Eigen::Vector3d& back, long f,
                 FaceShade& out) {
  int v[3];
  for (int k = 0; k < 3; ++k) v[k] = mesh.F(f, k);
  const Eigen::Vector3d a = mesh.V.row(v[0]), p = mesh.V.row(v[1]), q = mesh.V.row(v[2]);
  const Eigen::Vector3d n = (p - a).cross(q - a);
  const double len = n.norm();
  Eigen::Vector3d unit = len > 0 ? Eigen::Vector3d(n / len) : back;
  // Two-sided: the side facing the viewer is lit (the face normal decides which side that is).
  const double side = unit.dot(back) < 0 ? -1.0 : 1.0;
  unit *= side;
  for (int c = 0; c < 3; ++c) out.n[c] = unit[c];
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) out.corner[3 * k + c] = VN ? side * (*VN)(v[k], c) : unit[c];
    out.s[k] = scalar ? (*scalar)[v[k]] : 0.0;
    out.uv[2 * k] = uv ? (*uv)(v[k], 0) : 0.0;
    out.uv[2 * k + 1] = uv ? (*uv)(v[k], 1) : 0.0;
    for (int c = 0; c < 3; ++c) out.rgb[3 * k + c] = rgb ? static_cast<double>((*rgb)(v[k], c)) : 0.0;
  }
  const double area2 = std::abs((P(v[1], 0) - P(v[0], 0)) * (P(v[2], 1) - P(v[0], 1)) -
                                (P(v[2], 0) - P(v[0], 0)) * (P(v[1], 1) - P(v[0], 1)));
  for (int k = 0; k < 3; ++k) {
    const int s = v[(k + 1) % 3], t = v[(k + 2) % 3];
    const double ex = P(t, 0) - P(s, 0), ey = P(t, 1) - P(s, 1), edge = std::sqrt(ex * ex + ey * ey);
    out.h[k] = edge > 0 ? area2 / edge : 0.0;
  }
}

}  // namespace

Rgba8Image render_mesh(const TriMesh& mesh, const Camera& camera, const PreviewOptions& options,
                       const Eigen::VectorXd* vertex_scalar, PreviewStats* stats) {
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  if (mesh.V.cols() != 3 || mesh.F.cols() != 3 || (vertex_scalar && vertex_scalar->size() != nv) ||
      (options.uv && options.texture && (options.uv->rows() != nv || options.uv->cols() != 2)) ||
      (options.vertex_colours && (options.vertex_colours->rows() != nv || options.vertex_colours->cols() != 3)))
    throw InternalError("render_mesh", "mesh, scalar or texture coordinates of inconsistent sizes");
  if (nf > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv))
    throw InternalError("render_mesh", "a face names a vertex out of range");
  ShadeInputs in;
  in.opt = &options;
  in.scalar = vertex_scalar != nullptr;
  in.textured = options.texture && options.uv;
  in.coloured = !in.scalar && options.vertex_colours;
  in.light = preview_light(camera);
  in.surface = Eigen::Vector3d(options.surface[0], options.surface[1], options.surface[2]) / 255.0;
  if (vertex_scalar) {
    const auto [lo, hi] = finite_range(*vertex_scalar);
    in.lo = std::isnan(options.scalar_min) ? lo : options.scalar_min;
    in.hi = std::isnan(options.scalar_max) ? hi : options.scalar_max;
  }
  Eigen::MatrixXd P(nv, 3);
  parallel_for(nv, 8192, [&](long b, long e) {
    for (long v = b; v < e; ++v) P.row(v) = camera.project(mesh.V.row(v).transpose()).transpose();
  });
  Eigen::MatrixXd VN;
  if (options.shading == Shading::kGouraud && options.lit) VN = vertex_normals(mesh.V, mesh.F);
  in.faces.resize(static_cast<size_t>(nf));
  const Eigen::Vector3d back = -camera.forward;
  parallel_for(nf, 4096, [&](long b, long e) {
    for (long f = b; f < e; ++f)
      gather_face(mesh, P, VN.rows() ? &VN : nullptr, vertex_scalar, in.textured ? options.uv : nullptr,
                  in.coloured ? options.vertex_colours : nullptr, back, f, in.faces[f]);
  });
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
