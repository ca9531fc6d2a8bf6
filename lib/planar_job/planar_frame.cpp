// One frame of a planar job (planar_frame.hpp).
#include "planar_job/planar_frame.hpp"

#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "core/stopwatch.hpp"
#include "mesh/write_mesh.hpp"
#include "planar/map_points.hpp"
#include "planar_job/boundary_crossings.hpp"
#include "planar_job/triangle_quality.hpp"
#include "raster/exr_write.hpp"
#include "raster/warp_image.hpp"

namespace deform {

Eigen::VectorXcd map_planar_shape(const PlanarCoordinates& st, const PlanarMethod& method, const Eigen::VectorXcd& c) {
  if (method.maps_directly()) return method.map_directly(st.z, c);  // MLS rigid: no K c
  const Eigen::VectorXcf cf = c.cast<std::complex<float>>();
  if (st.block == 0)
    return st.single ? Eigen::VectorXcd(map_points(st.Kf, cf).cast<std::complex<double>>()) : map_points(st.K, c);
  Eigen::VectorXcd w(st.z.size());
  for (Eigen::Index r0 = 0; r0 < st.z.size(); r0 += st.block) {
    const Eigen::Index len = std::min(st.block, st.z.size() - r0);
    const Eigen::MatrixXcd Kb = method.coordinates(st.z.segment(r0, len));
    if (st.single) w.segment(r0, len) = map_points(Eigen::MatrixXcf(Kb.cast<std::complex<float>>()), cf).cast<std::complex<double>>();
    else w.segment(r0, len) = map_points(Kb, c);
  }
  return w;
}

namespace {

Eigen::VectorXcd map_shape(const PlanarFrameInputs& fi, const Eigen::VectorXcd& c) {
  return map_planar_shape(*fi.coords, *fi.in->method, c);
}

/// Checked before any output of the frame is written: a failure inside the rasterizer came after
/// the OBJ, leaving a frame half written (targets at 1e308 did).
void check_warp_reach(const Job& job, const Eigen::VectorXcd& w, int frame) {
  Eigen::Index worst = 0;
  const double reach = w.real().cwiseAbs().cwiseMax(w.imag().cwiseAbs()).maxCoeff(&worst);
  if (reach > kMaxWarpCoordinate) {
    char at[96];
    std::snprintf(at, sizeof at, "(%.6g, %.6g)", w[worst].real(), w[worst].imag());
    throw JobError(job.file, "/keys", "frame " + std::to_string(frame) + ": the mapped shape reaches " + at +
                                          ", beyond the +-1048576 px the image warp draws; check the key targets");
  }
}

/// The mapped triangulation as an OBJ (z = 0), texture coordinates the source positions normalised
/// to the image (v up, as OBJ expects); kept for the .glb too when the job writes one.
void write_planar_mesh(const PlanarFrameInputs& fi, const Eigen::MatrixXd& xy, int frame) {
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(xy.rows(), 3);
  V.leftCols(2) = xy;
  Eigen::MatrixXd tex = fi.uv;
  if (fi.in->image) {
    tex.col(0) /= fi.in->image->width;
    tex.col(1) = 1.0 - tex.col(1).array() / fi.in->image->height;
  }
  write_mesh(expand_frame_pattern(fi.job->output.mesh, frame), V, fi.coords->F, &tex, fi.job->output.normals);
  if (fi.meshes) fi.meshes->add(frame, V, fi.coords->F, &tex);
}

/// The source image warped by the mapped triangulation, written as EXR; timings into `r`.
void write_planar_image(const PlanarFrameInputs& fi, const Eigen::MatrixXd& xy, int frame, nlohmann::json& r) {
  const Job& job = *fi.job;
  const auto t1 = std::chrono::steady_clock::now();
  WarpOptions wo;
  wo.width = fi.in->out_width;
  wo.height = fi.in->out_height;
  wo.supersamples = job.planar.supersamples;
  // One frame buffer per worker thread, reused frame after frame: a 2048^2 RGBA float frame is
  // 64 MB, and faulting in fresh pages each frame cost more than the rasterization.
  thread_local Image img;
  warp_image_into(*fi.pyramid, fi.uv, xy, fi.coords->F, wo, img);
  r["raster_ms"] = ms_since(t1);
  const auto t2 = std::chrono::steady_clock::now();
  ExrOptions eo;
  eo.half = job.output.half;
  eo.crop_transparent = true;  // data window = the pixels the shape covers, display window = the frame
  write_exr(expand_frame_pattern(job.output.image, frame), img, eo);
  r["exr_write_ms"] = ms_since(t2);
}

}  // namespace

nlohmann::json solve_planar_frame(const PlanarFrameInputs& fi, int frame) {
  const Job& job = *fi.job;
  const auto t0 = std::chrono::steady_clock::now();
  // The method's coefficients of the frame (its key interpolated its own way), and its figures.
  nlohmann::json q;
  const Eigen::VectorXcd c = fi.in->method->coefficients(frame, q);
  if (!fi.in->method->maps_directly() && c.size() != fi.coords->columns)
    throw InternalError("solve_planar_frame", job.file + ": frame " + std::to_string(frame) + ": the method gave " +
                                                  std::to_string(c.size()) + " coefficients for a coordinate matrix of " +
                                                  std::to_string(fi.coords->columns) + " columns");
  const Eigen::VectorXcd w = map_shape(fi, c);
  nlohmann::json r;
  r["map_ms"] = ms_since(t0);
  if (!w.allFinite())
    throw RuntimeFailure(job.file + ": frame " + std::to_string(frame) + ": the map produced non-finite points");
  if (!job.output.image.empty()) check_warp_reach(job, w, frame);
  Eigen::MatrixXd xy(w.size(), 2);
  xy.col(0) = w.real();
  xy.col(1) = w.imag();
  q.update(triangle_quality(fi.uv, xy, fi.coords->F));
  const long crossings = boundary_crossings(xy, fi.boundary);
  q["boundary_crossings"] = crossings;
  q["overlaps"] = image_overlaps(xy, fi.coords->F, crossings);
  r["quality"] = std::move(q);
  if (!job.output.mesh.empty()) write_planar_mesh(fi, xy, frame);
  if (!job.output.image.empty()) write_planar_image(fi, xy, frame, r);
  // A folded triangle is a place where the written map is not one-to-one (an impossible target, a
  // refinement too coarse for the prescription): said on stderr, not only in the report.
  const long folds = r["quality"]["folds"].get<long>();
  if (folds > 0)
    log_warning(job.file + ": frame " + std::to_string(frame) + ": " + std::to_string(folds) + " of " +
                std::to_string(fi.coords->F.rows()) +
                " triangles fold (the map is not one-to-one there; report: frames[].quality.folds)");
  // No triangle folds, yet the image overlaps itself: the boundary winds over itself (a handle turned
  // by several full turns). Locally one-to-one only; said on stderr too.
  if (crossings > 0)
    log_warning(job.file + ": frame " + std::to_string(frame) + ": the mapped boundary crosses itself " +
                std::to_string(crossings) +
                " times (the image overlaps itself: the map is not globally one-to-one; report: "
                "frames[].quality.boundary_crossings and overlaps)");
  r["frame_ms"] = ms_since(t0);
  return r;
}

}  // namespace deform
