// Frames, inputs, checks and exports of a planar job (planar_kind.hpp).
#include "planar_job/planar_kind.hpp"

#include <cctype>
#include <cmath>
#include <complex>

#include "core/error.hpp"
#include "planar/coordinate_field.hpp"
#include "planar_job/planar_coordinates_stage.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_methods.hpp"
#include "planar_job/planar_pictures.hpp"
#include "raster/checkerboard.hpp"
#include "raster/complex_field_exr.hpp"
#include "raster/image.hpp"

namespace deform {

std::vector<int> planar_job_frames(const Job& job) {
  make_planar_method(job);  // its fields are read (and typos refused) even when only frames are listed
  std::vector<int> frames;
  for (int f = job.planar.keys.front().frame; f <= job.planar.keys.back().frame; ++f) frames.push_back(f);
  return frames;
}

std::pair<int, int> planar_frame_span(const Job& job) { return {job.planar.keys.front().frame, job.planar.keys.back().frame}; }

std::vector<std::string> planar_input_files(const Job& job) {
  std::vector<std::string> files;
  for (const std::string& f : {job.planar.image, job.planar.mesh, job.planar.cage_obj})
    if (!f.empty()) files.push_back(f);
  return files;
}

bool planar_has_anchors_stage(const Job&) { return false; }

namespace {

bool ends_with_exr(const std::string& path) {
  std::string e = path.size() >= 4 ? path.substr(path.size() - 4) : path;
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".exr";
}

}  // namespace

bool planar_coords_writes_folder(const ExportRequest& request) { return !ends_with_exr(request.path); }

void export_planar_coords(const Job& job, StageCache& cache, const ExportRequest& request) {
  // -o FILE.exr: one function's channels in one file; -o DIR: pictures (planar_pictures.hpp)
  if (!ends_with_exr(request.path)) return export_planar_coord_pictures(job, cache, request);
  if (request.functions.size() > 1 || request.has_frame)
    throw JobError(job.file, "", "export coords -o " + request.path +
                                     ": several functions or --frame write pictures into a folder: give -o a folder "
                                     "(not ending in .exr)");
  const PlanarInputs in = load_planar_inputs(job);
  const int count = in.method->function_count();
  const int function = request.functions.empty() ? request.function : request.functions.front();
  if (function < 0 || function >= count)
    throw JobError(job.file, "", "--function " + std::to_string(function) + ": the job has " + std::to_string(count) +
                                     " " + in.method->function_noun() + " (0.." + std::to_string(count - 1) + ")");
  const auto& z = in.cage.z;
  const PictureGrid g = picture_grid(z.real().minCoeff(), z.real().maxCoeff(), z.imag().minCoeff(), z.imag().maxCoeff(),
                                     request.resolution);
  const int w = g.width, h = g.height;
  const CoordinateField field = in.method->coordinate_field(function, g.origin, g.step, w, h);
  std::vector<std::complex<double>> values(field.value.data(), field.value.data() + field.value.size());
  std::vector<unsigned char> mask(static_cast<size_t>(field.valid.size()));
  for (Eigen::Index i = 0; i < field.valid.size(); ++i) mask[static_cast<size_t>(i)] = field.valid[i] ? 1 : 0;
  write_complex_field_exr(request.path, w, h, values, mask);
}

nlohmann::json validate_planar(const Job& job, nlohmann::json& warnings) {
  const PlanarInputs in = load_planar_inputs(job);
  nlohmann::json r;
  r["cage_vertices"] = in.cage.z.size();
  r["cage_was_clockwise"] = in.cage.was_clockwise;
  if (in.cage.was_clockwise) warnings.push_back("the cage is clockwise; it is used reversed (counter-clockwise)");
  if (in.image) r["image_size"] = {in.image->width, in.image->height};
  r["output_size"] = {in.out_width, in.out_height};
  return r;
}

SequenceLayout planar_sequence_layout(const Job& job) {
  SequenceLayout out;
  out.fps = job.fps;
  return out;
}

PreviewScene planar_preview_scene(const Job& job) {
  Eigen::VectorXcd cage = job.planar.cage_obj.empty() ? job.planar.cage : read_cage_obj(job.planar.cage_obj);
  PreviewScene scene;
  scene.y_down = true;
  scene.texture = job.planar.image;
  const CheckerboardSource& cb = job.planar.checkerboard;
  if (job.planar.image.empty() && cb.width > 0)
    scene.generated_texture = std::make_shared<const Image>(checkerboard_image(cb.width, cb.height, cb.squares));
  if (cage.size() == 0 && (scene.generated_texture || !scene.texture.empty())) {
    // A job without a cage (MLS over the whole image) is framed by its image's rectangle.
    const Image source = scene.generated_texture ? *scene.generated_texture : read_image(scene.texture);
    cage.resize(4);
    cage << std::complex<double>(0, 0), std::complex<double>(source.width, 0),
        std::complex<double>(source.width, source.height), std::complex<double>(0, source.height);
  }
  scene.V = Eigen::MatrixXd::Zero(cage.size(), 3);
  scene.V.col(0) = cage.real();
  scene.V.col(1) = cage.imag();
  return scene;
}

PlanarPreviewRest planar_preview_rest(const Job& job, StageCache& cache) {
  const PlanarInputs in = load_planar_inputs(job);
  const std::shared_ptr<PlanarCoordinates> st = planar_coordinates(job, in, cache);
  PlanarPreviewRest rest;
  rest.V = Eigen::MatrixXd::Zero(st->z.size(), 3);
  rest.V.col(0) = st->z.real();
  rest.V.col(1) = st->z.imag();
  rest.F = st->F;
  return rest;
}

}  // namespace deform
