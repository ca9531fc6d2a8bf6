#pragma once
// `deform preview`: PNG pictures of a job's written frame meshes and a contact sheet of them
// (preview/render_mesh.hpp, preview/contact_sheet.hpp; docs/DESIGN.md sections 3 and 5).
#include <limits>
#include <string>

#include "job/job.hpp"
#include "preview/camera.hpp"
#include "preview/render_mesh.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// Pixels per side of a preview at most (a 16384 x 16384 RGBA8 picture is 1 GB).
constexpr int kMaxPreviewSide = 16384;

struct PreviewRequest {
  std::string frames;          ///< frame spec; empty = the job's frames
  std::string output;          ///< PNG per frame: a pattern with a frame token (one frame: any name); "" = none
  std::string contact_sheet;   ///< one PNG of every frame; "" = none
  int width = 1024, height = 1024;       ///< per-frame picture
  int tile_width = 256, tile_height = 256;  ///< a contact sheet's tiles
  Shading shading = Shading::kGouraud;
  bool edges = false;
  /// none | distance:FILE (a pattern with a frame token: another run's frame meshes; or one mesh) |
  /// edge-ratio | a field of the job's kind (NAME[:ARG], e.g. influence:3) | abs-derivative |
  /// distortion (planar: |f'| and the conformal distortion, preview/planar_vertex_scalars.hpp)
  std::string colour_by = "none";
  CameraView view;             ///< direction and zoom; y_down comes from the kind
  double range_lo = std::numeric_limits<double>::quiet_NaN();  ///< scalar range; NaN = per frame
  double range_hi = std::numeric_limits<double>::quiet_NaN();
  bool texture = true;         ///< texture a planar job's frames with its source image (when they have coordinates)
  /// -o pictures of a job with a source image: the source with the rest cage | the warped frame with its
  /// wireframe and mapped cage boundary (preview/planar_preview.hpp), 2 x width by height
  bool side_by_side = false;
};

/// Render every requested frame from the job's written frame meshes (output.mesh), camera framing the
/// rest mesh (JobKind::preview_scene), and write the per-frame PNGs and the sheet, each atomically.
///
/// Refused before anything is rendered (InputError / JobError, exit 2): no output asked for; a
/// pattern without a frame token for several frames; an output that is a job input, a folder or
/// not writable; a size beyond kMaxPreviewSide; a sheet of more than kMaxContactSheetFrames frames;
/// an unknown --colour-by (abs-derivative or distortion of a kind without planar frames);
/// --side-by-side for a job without a source image (JobError at /image). While rendering (exit 2): a
/// missing frame mesh; a mesh of another vertex count or other faces than the colouring needs; a
/// camera that sees no face of a frame.
///
/// A planar job's rest triangulation (JobKind::preview_planar_rest, through the cache) is loaded for
/// abs-derivative and distortion, and to texture frame meshes without texture coordinates (PLY).
void write_job_previews(const Job& job, StageCache& cache, const PreviewRequest& request);

}  // namespace deform
