// The planar pipeline (planar_pipeline.hpp).
#include "planar_job/planar_pipeline.hpp"

#include <chrono>
#include <memory>

#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/stopwatch.hpp"
#include "planar_job/boundary_crossings.hpp"
#include "planar_job/planar_conformal_options.hpp"
#include "planar_job/planar_coordinates_stage.hpp"
#include "planar_job/planar_frame.hpp"
#include "planar_job/planar_inputs.hpp"

namespace deform {
namespace {

void add_planar_summary(const Job& job, const PlanarInputs& in, const PlanarCoordinates& st, nlohmann::json& s) {
  s["method"] = job.planar.method;
  if (in.whole_image) s["shape"] = "whole image grid";  // no cage: "cage_vertices" counts the image's corners
  s["cage_vertices"] = in.cage.z.size();
  s["cage_was_clockwise"] = in.cage.was_clockwise;
  s["points"] = st.z.size();
  s["triangles"] = st.F.rows();
  s["precision"] = job.planar.precision;
  if (!st.blocked) return;
  s["coordinates_in_blocks"] = {{"points_per_block", st.block},
                                {"blocks", (st.z.size() + st.block - 1) / st.block},
                                {"whole_K_bytes", st.k_bytes},
                                {"max_memory_bytes", memory_budget()}};
  log_warning(job.file + ": the coordinate matrix would take " + std::to_string(static_cast<long long>(st.k_bytes / 1e6)) +
              " MB, more than half of --max-memory: every frame evaluates it in blocks of " + std::to_string(st.block) +
              " points (each frame then costs about a precompute)");
}

}  // namespace

PreparedJob prepare_planar(const Job& job, StageCache& cache, Stage last) {
  auto in = std::make_shared<PlanarInputs>(load_planar_inputs(job));
  const auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<PlanarCoordinates> st = planar_coordinates(job, *in, cache);
  auto fi = std::make_shared<PlanarFrameInputs>();
  fi->job = &job;
  fi->coords = st;
  fi->uv.resize(st->z.size(), 2);
  fi->uv.col(0) = st->z.real();
  fi->uv.col(1) = st->z.imag();
  fi->boundary = boundary_edges(st->F);
  if (in->image && !job.output.image.empty()) fi->pyramid = std::make_shared<MipPyramid>(build_mip_pyramid(*in->image));
  PreparedJob out;
  in->method->load(st->blob, out.summary);
  warn_unmet_tolerance(job.file, out.summary);
  add_planar_summary(job, *in, *st, out.summary);
  out.summary["precompute_ms"] = ms_since(t0);
  fi->in = in;
  if (last != Stage::kSolve) return out;
  if (!job.output.gltf.empty()) out.meshes = fi->meshes = std::make_shared<FrameMeshes>();
  out.solve_frame = [fi](int frame) { return solve_planar_frame(*fi, frame); };
  return out;
}

}  // namespace deform
