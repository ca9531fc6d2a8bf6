// `deform preview` (preview_output.hpp).
#include "pipeline/preview_output.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_texcoords.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/job_kinds.hpp"
#include "pipeline/run_job.hpp"
#include "preview/contact_sheet.hpp"
#include "preview/planar_preview.hpp"
#include "preview/planar_vertex_scalars.hpp"
#include "preview/vertex_scalars.hpp"
#include "raster/image.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

/// Refuse an output before any work: an input, a non-regular file, a folder that cannot be written.
void check_preview_target(const Job& job, const std::string& path, const std::string& option) {
  check_export_output(job, path, option);
  fs::path dir = fs::absolute(fs::path(path)).parent_path();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || ::access(dir.c_str(), W_OK) != 0)
    throw InputError(path, option + ": cannot write into " + dir.string() + (ec ? ": " + ec.message() : std::string()));
}

TriMesh read_written_frame(const std::string& pattern, int frame, const std::string& whose) {
  const std::string file = expand_frame_pattern(pattern, frame);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(file, "frame " + std::to_string(frame) + "'s mesh is missing: " + whose);
  MeshReadOptions opt;
  opt.check = false;  // a deformed frame may have a degenerate face
  return read_mesh(file, opt);
}

/// How the frames are coloured, resolved once before rendering.
struct Colouring {
  enum Kind { kNone, kDistance, kEdgeRatio, kField, kAbsDerivative, kDistortion } kind = kNone;
  std::string other;           ///< distance: the other run's pattern (or one file)
  Eigen::VectorXd field;       ///< a kind's field (per rest vertex)
  bool planar_rest = false;    ///< edge-ratio: against the planar rest triangulation (no rest mesh)
  /// |f'| and the conformal distortion are of a planar map of the rest triangulation; so is a planar
  /// job's edge-length ratio
  bool needs_planar_rest() const { return kind == kAbsDerivative || kind == kDistortion || planar_rest; }
};

Colouring resolve_colouring(const Job& job, StageCache& cache, const PreviewScene& scene, const std::string& spec) {
  Colouring c;
  const size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon), arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (spec == "none" || spec.empty()) return c;
  if (name == "distance") {
    if (arg.empty()) throw InputError("", "--colour-by distance:FILE: name another run's frame meshes (a pattern with ####)");
    c.kind = Colouring::kDistance;
    c.other = arg;
    return c;
  }
  const JobKind& kind = job_kind(job);
  if (spec == "edge-ratio") {
    // A planar job's frames map its rest triangulation (not the scene's cage): compared with that.
    if (scene.F.rows() == 0 && !kind.preview_planar_rest)
      throw InputError("", "--colour-by edge-ratio: a " + job.kind + " job has no rest mesh to compare the frames' edges with");
    c.kind = Colouring::kEdgeRatio;
    c.planar_rest = scene.F.rows() == 0;
    return c;
  }
  std::string offered = "none, distance:FILE, edge-ratio";
  if (kind.preview_planar_rest) offered += ", abs-derivative, distortion";
  for (const JobPreviewField& f : kind.preview_fields) offered += std::string(", ") + f.name + ":ARG";
  if (spec == "abs-derivative" || spec == "distortion") {
    if (!kind.preview_planar_rest)
      throw InputError("", "--colour-by " + spec + ": " + (spec == "distortion" ? "the conformal distortion" : "|f'|") +
                               " is of a planar frame's map (planar jobs only); a " + job.kind + " job offers " + offered);
    c.kind = spec == "distortion" ? Colouring::kDistortion : Colouring::kAbsDerivative;
    return c;
  }
  for (const JobPreviewField& f : kind.preview_fields) {
    if (name == f.name) {
      c.kind = Colouring::kField;
      c.field = f.values(job, cache, arg);
      return c;
    }
  }
  throw InputError("", "--colour-by " + spec + ": a " + job.kind + " job offers " + offered);
}

/// Whether frame mesh `m` maps the planar rest triangulation (the same vertex count and faces).
bool maps_planar_rest(const PlanarPreviewRest& rest, const TriMesh& m) { return m.V.rows() == rest.V.rows() && m.F == rest.F; }

/// Texture coordinates of a planar frame mesh without its own: the rest positions normalised to the
/// source image, v up, exactly as a planar frame's OBJ writes them as its vt (planar_job/planar_frame.cpp).
/// @return  #V by 2
Eigen::MatrixXd rest_texcoords(const PlanarPreviewRest& rest, const Image& source) {
  Eigen::MatrixXd uv(rest.V.rows(), 2);
  uv.col(0) = rest.V.col(0) / static_cast<double>(source.width);
  uv.col(1) = 1.0 - rest.V.col(1).array() / static_cast<double>(source.height);
  return uv;
}

/// The scalar of one frame, or an empty vector for none.
/// @param rest  the planar rest triangulation, or nullptr (needed for kAbsDerivative, kDistortion and a planar
///              edge ratio)
Eigen::VectorXd frame_scalar(const Colouring& c, const PreviewScene& scene, const PlanarPreviewRest* rest, const TriMesh& m,
                             int frame, const std::string& file) {
  const auto need = [&](Eigen::Index rows, const std::string& what, const std::string& in) {
    if (m.V.rows() != rows)
      throw InputError(in, "frame " + std::to_string(frame) + " has " + std::to_string(m.V.rows()) + " vertices, " + what +
                               " " + std::to_string(rows) + ": --colour-by needs the same vertices");
  };
  // The planar rest triangulation, once this frame is known to map it (|f'|, distortion, edge ratio).
  const auto planar_rest = [&]() -> const PlanarPreviewRest& {
    if (!rest) throw InternalError("frame_scalar", "a planar colouring without the rest triangulation");
    need(rest->V.rows(), "the rest triangulation", file);
    if (!maps_planar_rest(*rest, m))
      throw InputError(file, "frame " + std::to_string(frame) + " has other faces than the rest triangulation");
    return *rest;
  };
  switch (c.kind) {
    case Colouring::kNone:
      return {};
    case Colouring::kDistance: {
      const std::string other = has_frame_token(c.other) ? expand_frame_pattern(c.other, frame) : c.other;
      const TriMesh o = read_written_frame(c.other, frame, "--colour-by distance names it");
      need(o.V.rows(), "the other run's", other);
      return vertex_distance(m.V, o.V);
    }
    case Colouring::kEdgeRatio:
      if (c.planar_rest) return vertex_edge_length_ratio(planar_rest().V, m.V, m.F);
      need(scene.V.rows(), "the rest mesh", "");
      if (m.F != scene.F) throw InputError("", "frame " + std::to_string(frame) + " has other faces than the rest mesh");
      return vertex_edge_length_ratio(scene.V, m.V, m.F);
    case Colouring::kField:
      need(c.field.size(), "the field", "");
      return c.field;
    case Colouring::kAbsDerivative:
    case Colouring::kDistortion: {
      const Eigen::MatrixXd& V = planar_rest().V;
      return c.kind == Colouring::kAbsDerivative ? vertex_abs_derivative(V, m.V, m.F) : vertex_conformal_distortion(V, m.V, m.F);
    }
  }
  return {};
}

void check_size(int w, int h, const std::string& option) {
  if (w < 1 || h < 1 || w > kMaxPreviewSide || h > kMaxPreviewSide)
    throw InputError("", option + " " + std::to_string(w) + "x" + std::to_string(h) + ": each side 1.." +
                             std::to_string(kMaxPreviewSide) + " pixels");
}

/// The scene's box, refused when it is not finite (an empty rest mesh).
void scene_box(const Job& job, const PreviewScene& scene, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  if (scene.V.rows() == 0 || !scene.V.allFinite())
    throw InputError(job.file, "preview: the rest mesh has no finite vertex to frame");
  lo = scene.V.colwise().minCoeff().transpose();
  hi = scene.V.colwise().maxCoeff().transpose();
}

/// The frames to draw, after every refusal that needs no rendering (preview_output.hpp).
std::vector<int> checked_preview_frames(const Job& job, const PreviewRequest& request) {
  if (request.output.empty() && request.contact_sheet.empty())
    throw InputError("", "preview: nothing to write: give -o PATTERN and/or --contact-sheet FILE");
  if (job.output.mesh.empty()) throw JobError(job.file, "/output", "preview draws the written frame meshes: the job writes none");
  check_size(request.width, request.height, "--size");
  if (!request.contact_sheet.empty()) check_size(request.tile_width, request.tile_height, "--tile");
  RunOptions ro;
  ro.frames = request.frames;
  std::vector<int> frames = resolve_frames(job, ro);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  if (frames.empty()) throw JobError(job.file, "/frames", "preview: no frame to draw");
  if (!request.output.empty()) {
    if (frames.size() > 1 && !has_frame_token(request.output))
      throw InputError(request.output, "preview -o: " + std::to_string(frames.size()) +
                                           " frames need a frame token in the name (frame.####.png)");
    check_preview_target(job, expand_frame_pattern(request.output, frames.front()), "preview -o");
  }
  if (!request.contact_sheet.empty()) {
    if (frames.size() > static_cast<size_t>(kMaxContactSheetFrames))
      throw InputError(request.contact_sheet, "--contact-sheet: " + std::to_string(frames.size()) + " frames; a sheet holds at most " +
                                                  std::to_string(kMaxContactSheetFrames) + " (pick fewer with --frames, e.g. a step: 1-100000x100)");
    long sw = 0, sh = 0;
    contact_sheet_size(static_cast<int>(frames.size()), request.tile_width, request.tile_height, sw, sh);
    if (sw * sh > kMaxContactSheetPixels)
      throw InputError(request.contact_sheet, "--contact-sheet: " + std::to_string(frames.size()) + " tiles of " +
                                                  std::to_string(request.tile_width) + "x" + std::to_string(request.tile_height) +
                                                  " make a " + std::to_string(sw) + "x" + std::to_string(sh) +
                                                  " sheet, beyond 32 Mpixel: use a smaller --tile or fewer frames");
    check_preview_target(job, request.contact_sheet, "--contact-sheet");
  }
  return frames;
}

}  // namespace

void write_job_previews(const Job& job, StageCache& cache, const PreviewRequest& request) {
  const std::vector<int> frames = checked_preview_frames(job, request);
  const JobKind& kind = job_kind(job);
  const PreviewScene scene = kind.preview_scene(job);
  Eigen::Vector3d lo, hi;
  scene_box(job, scene, lo, hi);
  if (request.side_by_side && request.output.empty())
    throw InputError("", "--side-by-side draws the -o pictures: give -o PATTERN");
  const bool has_source = !scene.texture.empty() || scene.generated_texture;
  if (request.side_by_side && !has_source)
    throw JobError(job.file, "/image", "--side-by-side shows the source image beside each frame: a " + job.kind +
                                           " job without an image has none (draw its frames without --side-by-side)");
  const Colouring colouring = resolve_colouring(job, cache, scene, request.colour_by);
  CameraView view = request.view;
  view.y_down = scene.y_down;
  const Camera camera = frame_box(lo, hi, request.width, request.height, view);
  const Camera tile_camera = frame_box(lo, hi, request.tile_width, request.tile_height, view);
  std::optional<Image> source;
  if ((request.texture || request.side_by_side) && has_source)
    source = scene.generated_texture ? *scene.generated_texture : read_image(scene.texture);
  const Image* texture = request.texture && source ? &*source : nullptr;
  // The planar rest triangulation: for |f'| and the distortion, and for the texture coordinates of
  // frame meshes that carry none (PLY).
  const bool obj_frames = fs::path(expand_frame_pattern(job.output.mesh, frames.front())).extension() == ".obj";
  std::optional<PlanarPreviewRest> rest;
  if (kind.preview_planar_rest && (colouring.needs_planar_rest() || (source && !obj_frames)))
    rest = kind.preview_planar_rest(job, cache);
  const Eigen::MatrixXd rest_uv = rest && source && !obj_frames ? rest_texcoords(*rest, *source) : Eigen::MatrixXd();
  Camera side_camera;
  if (request.side_by_side) {  // both panels frame the source rectangle and the rest cage
    const Eigen::Vector3d image_hi(source->width, source->height, 0);
    side_camera = frame_box(lo.cwiseMin(Eigen::Vector3d::Zero()), hi.cwiseMax(image_hi), request.width, request.height, view);
  }
  PreviewOptions opt;
  opt.shading = request.shading;
  opt.edges = request.edges;
  opt.scalar_min = request.range_lo;
  opt.scalar_max = request.range_hi;
  opt.lit = !scene.y_down;  // a planar frame is a picture: its colours as they are
  const int count = static_cast<int>(frames.size());
  Rgba8Image sheet = request.contact_sheet.empty() ? Rgba8Image()
                                                   : contact_sheet_canvas(count, request.tile_width, request.tile_height);
  int index = 0;
  for (int f : frames) {
    TriMesh m = read_written_frame(job.output.mesh, f, "run the frame first (" + job.file + ": /output/mesh)");
    const std::string file = expand_frame_pattern(job.output.mesh, f);
    const Eigen::VectorXd s = frame_scalar(colouring, scene, rest ? &*rest : nullptr, m, f, file);
    Eigen::MatrixXd uv;
    PreviewOptions o = opt;
    if (source && fs::path(file).extension() == ".obj") {
      uv = read_obj_texcoords(file);
      if (uv.rows() == m.V.rows() && uv.cols() == 2) {
        o.uv = &uv;
        o.texture = texture;
      }
    } else if (rest_uv.rows() > 0 && maps_planar_rest(*rest, m)) {  // a frame of other faces stays untextured
      o.uv = &rest_uv;
      o.texture = texture;
    }
    const Eigen::VectorXd* sp = s.size() > 0 ? &s : nullptr;
    if (!request.output.empty() && request.side_by_side) {
      write_png(expand_frame_pattern(request.output, f), planar_side_by_side(*source, scene.V, m, o.uv, side_camera, o));
    } else if (!request.output.empty()) {
      PreviewStats stats;
      const Rgba8Image pic = render_mesh(m, camera, o, sp, &stats);
      if (stats.covered_pixels == 0)
        throw InputError(file, "preview: the camera sees no face of frame " + std::to_string(f) + " (check --camera)");
      write_png(expand_frame_pattern(request.output, f), pic);
    }
    if (!request.contact_sheet.empty()) {
      o.colour_bar = false;  // one bar per tile would hide the tiles
      PreviewStats stats;
      const Rgba8Image tile = render_mesh(m, tile_camera, o, sp, &stats);
      if (stats.covered_pixels == 0)
        throw InputError(file, "preview: the camera sees no face of frame " + std::to_string(f) + " (check --camera)");
      place_contact_tile(sheet, count, index, tile, std::to_string(f));
    }
    ++index;
  }
  if (!request.contact_sheet.empty()) write_png(request.contact_sheet, sheet);
  log_info("preview: " + std::to_string(frames.size()) + " frame(s)");
}

}  // namespace deform
