#include "diff/diff_pictures.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "diff/triangle_tree.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/ply_writer.hpp"
#include "preview/camera.hpp"
#include "preview/render_mesh.hpp"
#include "raster/png_file.hpp"
#include "raster/exr_file.hpp"

namespace fs = std::filesystem;

namespace deform {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string upper(const char* s) {
  std::string u = s;
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

/// Distance of every vertex of b to the surface of a (NaN for a non-finite vertex).
Eigen::VectorXd surface_distances(const TriMesh& a, const TriMesh& b) {
  Eigen::VectorXd d(b.V.rows());
  if (a.F.rows() == 0 || a.F.minCoeff() < 0 || a.F.maxCoeff() >= a.V.rows()) {
    d.setConstant(std::numeric_limits<double>::quiet_NaN());
    return d;
  }
  const TriangleTree tree(a.V, a.F);
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) {
    const Eigen::Vector3d p = b.V.row(i);
    d[i] = p.allFinite() ? std::sqrt(tree.squared_distance(p)) : std::numeric_limits<double>::quiet_NaN();
  }
  return d;
}

}  // namespace

ColouredMesh mesh_distance_colours(const TriMesh& a, const TriMesh& b, const MeshDiff& d, Verdict verdict) {
  ColouredMesh out;
  out.mesh = b;
  const bool paired = a.V.rows() == b.V.rows();
  if (paired) {
    out.value.resize(b.V.rows());
    for (Eigen::Index i = 0; i < b.V.rows(); ++i)
      out.value[i] = a.V.row(i).allFinite() && b.V.row(i).allFinite() ? (b.V.row(i) - a.V.row(i)).norm()
                                                                       : std::numeric_limits<double>::quiet_NaN();
    out.quantity = "displacement |b_i - a_i|";
  } else {
    out.value = surface_distances(a, b);
    out.quantity = "distance of b_i to the surface of A";
  }
  out.lo = 0;
  out.hi = 0;
  for (Eigen::Index i = 0; i < out.value.size(); ++i)
    if (std::isfinite(out.value[i])) out.hi = std::max(out.hi, out.value[i]);
  out.rgb.resize(b.V.rows(), 3);
  for (Eigen::Index i = 0; i < out.value.size(); ++i) {
    // hi = 0: nothing moved, every vertex at the bottom of the bar (not normalise_to_range's 0.5)
    const double v = out.value[i];
    const double t = std::isnan(v) ? v : out.hi > 0 ? normalise_to_range(v, out.lo, out.hi) : 0.0;
    const Rgb8 c = palette_colour(t, out.palette);
    for (int k = 0; k < 3; ++k) out.rgb(i, k) = c[static_cast<size_t>(k)];
  }
  out.caption = upper(verdict_name(verdict)) + ": ";
  if (d.counts_equal && d.worst_vertex >= 0)
    out.caption += "max displacement " + fmt(d.max) + " at vertex " + std::to_string(d.worst_vertex) + ", hausdorff " +
                   fmt(d.hausdorff);
  else if (d.counts_equal)
    out.caption += "no vertex moved";
  else
    out.caption += "vertices " + std::to_string(d.vertices_a) + " / " + std::to_string(d.vertices_b) +
                   ", hausdorff " + fmt(d.hausdorff);
  return out;
}

void prepare_picture_folder(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw RuntimeFailure("--image " + dir + ": is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure("--image " + dir + ": cannot make the folder: " + ec.message());
  const fs::path probe = fs::path(dir) / ".deform-diff-probe";
  {
    std::ofstream f(probe);
    if (!f) throw RuntimeFailure("--image " + dir + ": cannot write into the folder (permission denied?)");
  }
  fs::remove(probe, ec);
}

namespace {

void write_difference_exr(const std::string& path, const DifferenceImage& d) {
  ExrLayout layout;
  layout.width = d.width;
  layout.height = d.height;
  layout.x = d.x;
  layout.y = d.y;
  layout.display_width = d.full_width;
  layout.display_height = d.full_height;
  layout.half = false;  // idiff's difference is float: keep every bit of it
  layout.channels = d.channel_names;
  layout.alpha_channel = d.alpha_channel;
  const long c = static_cast<long>(d.channel_names.size());
  write_exr_channels(path, layout, d.data.data(), c * static_cast<long>(sizeof(float)),
                     c * d.width * static_cast<long>(sizeof(float)));
}

/// PLY of the coloured mesh. Preview hook: a rendered PNG of the same ColouredMesh (its colours,
/// colour bar lo..hi and caption) belongs next to this file, written from the same struct.
void write_mesh_difference_ply(const std::string& path, const ColouredMesh& m) {
  std::vector<PlyScalar> scalars{{"distance", m.value}};
  const std::vector<std::string> comments{
      "deform diff: vertex colours = viridis of the " + m.quantity + ", " + fmt(m.lo) + " .. " + fmt(m.hi),
      "deform diff: " + m.caption};
  write_coloured_ply(path, m.mesh.V, m.mesh.F, m.rgb, scalars, comments);
}

/// Preview of the coloured mesh: B seen broadside (broadside_view, docs/DESIGN.md section 5.8), Gouraud
/// shaded, coloured by the distance with the PLY's range (a colour bar with its end values), and the
/// verdict's figure as a caption at the bottom.
void write_mesh_difference_png(const std::string& path, const ColouredMesh& m) {
  constexpr int kSize = 1024;
  const Eigen::Vector3d lo = m.mesh.V.colwise().minCoeff(), hi = m.mesh.V.colwise().maxCoeff();
  const Camera camera = frame_box(lo, hi, kSize, kSize, broadside_view(lo, hi));
  PreviewOptions options;
  options.palette = m.palette;
  options.scalar_min = m.lo;
  // hi = lo (nothing moved): every vertex takes the palette's first colour, as in the PLY.
  options.scalar_max = m.hi > m.lo ? m.hi : m.lo + 1;
  Rgba8Image picture = render_mesh(m.mesh, camera, options, &m.value);
  const std::uint8_t ink[3] = {0, 0, 0};
  draw_text(picture, 12, kSize - 14, m.caption, 16, ink);
  write_png(path, picture);
}

DiffPicture mesh_picture(const FileDiff& f, const std::string& path) {
  DiffPicture p{f.name, "", ""};
  MeshReadOptions opt;
  opt.check = false;
  const TriMesh a = read_mesh(f.path_a, opt);
  const TriMesh b = read_mesh(f.path_b, opt);
  if (!b.V.allFinite()) {
    p.skipped = "B has a NaN or infinite vertex: no PLY of it";
    return p;
  }
  const ColouredMesh m = mesh_distance_colours(a, b, f.mesh, f.verdict);
  fs::create_directories(fs::path(path).parent_path());
  write_mesh_difference_ply(path, m);
  if (m.mesh.V.rows() > 0) write_mesh_difference_png(path.substr(0, path.size() - 4) + ".png", m);
  p.path = path;
  return p;
}

DiffPicture image_picture(const FileDiff& f, const std::string& path, double scale) {
  DiffPicture p{f.name, "", ""};
  if (!f.image.size_equal || !f.image.channels_equal) {
    p.skipped = "sizes or channel counts differ: no difference image";
    return p;
  }
  const DifferenceImage d = difference_image(f.path_a, f.path_b, scale);
  fs::create_directories(fs::path(path).parent_path());
  write_difference_exr(path, d);
  p.path = path;
  return p;
}

}  // namespace

std::vector<DiffPicture> write_diff_pictures(const DiffReport& report, const DiffPictureOptions& options) {
  std::vector<DiffPicture> out;
  for (const FileDiff& f : report.files) {
    if (f.kind != FileDiff::Kind::mesh && f.kind != FileDiff::Kind::image) continue;
    const std::string base = (fs::path(options.dir) / f.name).string();
    if (f.kind == FileDiff::Kind::mesh)
      out.push_back(mesh_picture(f, base + ".diff.ply"));
    else
      out.push_back(image_picture(f, base + ".diff.exr", options.scale));
  }
  return out;
}

}  // namespace deform
