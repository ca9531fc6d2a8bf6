#include "planar_job/planar_pictures.hpp"

#include <cmath>
#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "planar_job/planar_coordinates_stage.hpp"
#include "planar_job/planar_frame.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_kind.hpp"
#include "raster/value_image_exr.hpp"
#include "raster/warp_image.hpp"

namespace fs = std::filesystem;

namespace deform {

PictureGrid picture_grid(double x0, double x1, double y0, double y1, int resolution) {
  PictureGrid g;
  g.step = std::max(x1 - x0, y1 - y0) / resolution;
  if (!(g.step > 0)) g.step = 1;  // a degenerate box (all points on a line): one pixel per unit
  g.width = std::max(1, static_cast<int>(std::ceil((x1 - x0) / g.step)));
  g.height = std::max(1, static_cast<int>(std::ceil((y1 - y0) / g.step)));
  g.origin = std::complex<double>(x0 + 0.5 * g.step, y0 + 0.5 * g.step);
  return g;
}

namespace {

PictureGrid box_grid(const Eigen::VectorXcd& z, int resolution) {
  return picture_grid(z.real().minCoeff(), z.real().maxCoeff(), z.imag().minCoeff(), z.imag().maxCoeff(), resolution);
}

/// The frame of --frame, checked against the job's frames; the first frame without --frame.
int picked_frame(const Job& job, const ExportRequest& request) {
  const auto [first, last] = planar_frame_span(job);
  if (!request.has_frame) return first;
  if (request.frame < first || request.frame > last)
    throw JobError(job.file, "", "--frame " + std::to_string(request.frame) + ": the job's frames are " +
                                     std::to_string(first) + ".." + std::to_string(last));
  return request.frame;
}

std::string in_dir(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

/// The three pictures re, im, |.| of one complex field (mask = coverage), named PREFIX_re.exr ...
void write_parts(const std::string& dir, const std::string& prefix, const std::string& suffix, int w, int h,
                 const std::vector<std::complex<double>>& v, const std::vector<float>& mask) {
  const size_t n = v.size();
  std::vector<float> re(n), im(n), ab(n);
  for (size_t i = 0; i < n; ++i) {
    re[i] = static_cast<float>(v[i].real());
    im[i] = static_cast<float>(v[i].imag());
    ab[i] = static_cast<float>(std::abs(v[i]));
  }
  write_value_exr(in_dir(dir, prefix + "_re" + suffix + ".exr"), w, h, re, mask);
  write_value_exr(in_dir(dir, prefix + "_im" + suffix + ".exr"), w, h, im, mask);
  write_value_exr(in_dir(dir, prefix + "_abs" + suffix + ".exr"), w, h, ab, mask);
}

/// The frame's mapped triangulation: source points z, faces F, mapped points w = g(z).
struct MappedShape {
  Eigen::VectorXcd z, w;
  Eigen::MatrixXi F;
};

MappedShape map_frame(const Job& job, PlanarInputs& in, StageCache& cache, int frame) {
  const std::shared_ptr<PlanarCoordinates> st = planar_coordinates(job, in, cache);
  nlohmann::json summary, quality;
  in.method->load(st->blob, summary);
  const Eigen::VectorXcd c = in.method->coefficients(frame, quality);
  MappedShape m{st->z, map_planar_shape(*st, *in.method, c), st->F};
  if (!m.w.allFinite())
    throw RuntimeFailure(job.file + ": frame " + std::to_string(frame) + ": the map produced non-finite points");
  return m;
}

/// Pixel coordinates of points on a grid (pixel (x, y) has its centre at origin + step * (x, y)).
Eigen::MatrixXd to_pixels(const Eigen::VectorXcd& p, const PictureGrid& g) {
  Eigen::MatrixXd xy(p.size(), 2);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const std::complex<double> q = (p[i] - g.origin) / g.step;
    xy(i, 0) = q.real() + 0.5;
    xy(i, 1) = q.imag() + 0.5;
  }
  return xy;
}

/// A source-grid field pushed through the map: the grid image (re, im in R, G; the mask in A) warped
/// by the mapped triangulation onto the grid `dst`, un-premultiplied; coverage into `mask`.
std::vector<std::complex<double>> warp_field(const CoordinateField& f, const PictureGrid& src, const MappedShape& m,
                                             const PictureGrid& dst, std::vector<float>& mask) {
  Image img(f.width, f.height);
  for (Eigen::Index i = 0; i < f.value.size(); ++i)
    if (f.valid[i]) {
      float* p = img.rgba.data() + 4 * i;
      p[0] = static_cast<float>(f.value[i].real());
      p[1] = static_cast<float>(f.value[i].imag());
      p[3] = 1;
    }
  WarpOptions wo;
  wo.width = dst.width;
  wo.height = dst.height;
  wo.filter = Filter::kBilinear;  // values, not a picture to antialias: the nearest source samples
  const Image out = warp_image(img, to_pixels(m.z, src), to_pixels(m.w, dst), m.F, wo);
  const size_t n = static_cast<size_t>(dst.width) * dst.height;
  std::vector<std::complex<double>> v(n);
  mask.assign(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const float* p = out.rgba.data() + 4 * i;
    if (!(p[3] > 0)) continue;
    v[i] = std::complex<double>(double(p[0]) / p[3], double(p[1]) / p[3]);
    mask[i] = p[3];
  }
  return v;
}

std::vector<float> valid_mask(const CoordinateField& f) {
  std::vector<float> mask(static_cast<size_t>(f.valid.size()));
  for (Eigen::Index i = 0; i < f.valid.size(); ++i) mask[static_cast<size_t>(i)] = f.valid[i] ? 1.0f : 0.0f;
  return mask;
}

}  // namespace

void export_planar_coord_pictures(const Job& job, StageCache& cache, const ExportRequest& request) {
  PlanarInputs in = load_planar_inputs(job);
  const int count = in.method->function_count();
  const std::vector<int> functions = request.functions.empty() ? std::vector<int>{request.function} : request.functions;
  for (int j : functions)
    if (j < 0 || j >= count)
      throw JobError(job.file, "", "--function " + std::to_string(j) + ": the job has " + std::to_string(count) + " " +
                                       in.method->function_noun() + " (0.." + std::to_string(count - 1) + ")");
  const int frame = picked_frame(job, request);  // checked before anything is written
  const PictureGrid src = box_grid(in.cage.z, request.resolution);
  MappedShape mapped;
  PictureGrid dst;
  if (request.has_frame) {
    mapped = map_frame(job, in, cache, frame);
    dst = box_grid(mapped.w, request.resolution);  // within resolution pixels: inside the warp's reach
  }
  fs::create_directories(request.path);
  for (int j : functions) {
    const CoordinateField f = in.method->coordinate_field(j, src.origin, src.step, src.width, src.height);
    std::vector<std::complex<double>> values(f.value.data(), f.value.data() + f.value.size());
    const std::string prefix = "k" + std::to_string(j);
    write_parts(request.path, prefix, "", src.width, src.height, values, valid_mask(f));
    if (!request.has_frame) continue;
    std::vector<float> mask;
    const std::vector<std::complex<double>> warped = warp_field(f, src, mapped, dst, mask);
    write_parts(request.path, prefix, "_frame" + std::to_string(frame), dst.width, dst.height, warped, mask);
  }
}

void export_planar_derivative(const Job& job, StageCache& cache, const ExportRequest& request) {
  PlanarInputs in = load_planar_inputs(job);
  const int frame = picked_frame(job, request);
  if (!in.method->offers_derivative())
    throw JobError(job.file, "/method",
                   "export derivative: method '" + job.planar.method +
                       "' offers no derivative g' of its map (no holomorphic function of z); the methods "
                       "cauchy-green, szego, p2p, conformal and riemann offer it");
  const std::shared_ptr<PlanarCoordinates> st = planar_coordinates(job, in, cache);
  nlohmann::json summary;
  in.method->load(st->blob, summary);
  const PictureGrid g = box_grid(in.cage.z, request.resolution);
  const CoordinateField f = field_on_grid(in.cage, g.origin, g.step, g.width, g.height,
                                          [&](const Eigen::VectorXcd& p) { return in.method->derivative(p, frame); });
  const size_t n = static_cast<size_t>(f.value.size());
  std::vector<float> ab(n, 0.0f), arg(n, 0.0f), mask(n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const std::complex<double> d = f.value[static_cast<Eigen::Index>(i)];
    if (!f.valid[static_cast<Eigen::Index>(i)] || !std::isfinite(d.real()) || !std::isfinite(d.imag())) continue;
    ab[i] = static_cast<float>(std::abs(d));
    arg[i] = static_cast<float>(std::arg(d));
    mask[i] = 1;
  }
  fs::create_directories(request.path);
  const std::string suffix = "_frame" + std::to_string(frame) + ".exr";
  write_value_exr(in_dir(request.path, "abs_derivative" + suffix), g.width, g.height, ab, mask);
  write_value_exr(in_dir(request.path, "arg_derivative" + suffix), g.width, g.height, arg, mask);
}

}  // namespace deform
