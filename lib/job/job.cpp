#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/frame_spec.hpp"
#include "core/output_pattern.hpp"
#include "job/job.hpp"
#include "job/input_path.hpp"
#include "job/parse_planar.hpp"
#include "job/parse_skeletal.hpp"

namespace fs = std::filesystem;

namespace deform {

namespace {

void parse_output(const JsonValue& v, Job& job) {
  JsonObject o(v);
  const auto check_pattern = [&](const char* key, std::string& out, const std::vector<std::string>& exts) {
    auto f = o.find(key);
    if (!f) return;
    out = output_path(*f, job.dir);
    try {
      expand_frame_pattern(out, 1);
    } catch (const Error& e) {
      f->fail(e.what());
    }
    const std::string ext = fs::path(out).extension().string();
    bool ok = false;
    for (const auto& e : exts) ok |= (ext == e);
    if (!ok) {
      std::string list;
      for (const auto& e : exts) list += (list.empty() ? "" : " or ") + e;
      f->fail("expected a file ending in " + list + ", found '" + ext + "'");
    }
  };
  check_pattern("mesh", job.output.mesh, {".obj", ".ply"});
  check_pattern("image", job.output.image, {".exr"});
  if (auto r = o.find("report")) job.output.report = output_path(*r, job.dir);
  const auto g = o.find("gltf");
  if (g) {
    // One file for the whole run, so no frame token; the frames are the run's (docs/DESIGN.md 5.7).
    job.output.gltf = output_path(*g, job.dir);
    if (fs::path(job.output.gltf).extension() != ".glb")
      g->fail("expected a file ending in .glb, found '" + fs::path(job.output.gltf).extension().string() + "'");
  }
  if (auto n = o.find("normals")) job.output.normals = n->as_bool();
  job.output.half = o.get_choice("pixel", {"half", "float"}, "half") == "half";
  if (auto s = o.find("size")) {
    const auto wh = s->as_numbers(2);
    for (double d : wh)
      if (d < 1 || d > 65536 || d != static_cast<int>(d)) s->fail("expected [width, height], integers in 1..65536");
    job.output.width = static_cast<int>(wh[0]);
    job.output.height = static_cast<int>(wh[1]);
    // A float RGBA frame buffer is 16 bytes per pixel: 16384 x 16384 is 4 GB, as far as we go.
    if (wh[0] * wh[1] > 16384.0 * 16384.0) s->fail("a frame of more than 16384 x 16384 pixels (4 GB) is refused");
  }
  o.finish();
  if (job.output.mesh.empty() && job.output.image.empty())
    v.fail("names no output: give \"mesh\" and/or \"image\"");
  // The frames' meshes are the record a resumed or chunked run assembles the .glb from.
  if (!job.output.gltf.empty() && job.output.mesh.empty())
    g->fail("a .glb is assembled from the frame meshes: give \"mesh\" too");
}

}  // namespace

Job parse_job(const std::string& text, const std::string& file, const std::string& dir) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Not only parse_error: a number beyond double range (1e400) is an out_of_range exception.
    throw JobError(file, "", std::string("malformed JSON: ") + e.what());
  }
  Job job;
  job.file = file;
  job.dir = fs::absolute(dir).lexically_normal().string();
  JsonObject top(JsonValue(j, file, ""));
  // Free text, but text: a typo'd object or array here must not pass silently either.
  for (const char* text_field : {"$schema", "description"})
    if (auto v = top.find(text_field)) v->as_string();
  // Read before any input path, so that a missing generated input names the command that makes it.
  if (auto v = top.find("inputs_from")) job.inputs_from = v->as_string();
  job.kind = top.get_choice("kind", {"skeletal", "planar"}, "");
  if (auto fr = top.find("frames")) {
    job.frames = fr->as_string();
    try {
      parse_frame_spec(job.frames);
    } catch (const Error& e) {
      fr->fail(e.what());
    }
  }
  if (auto v = top.find("fps")) {
    job.fps = v->as_number();
    job.fps_given = true;
    if (!(job.fps > 0 && job.fps <= 1000)) v->fail("expected frames per second in (0, 1000]");
  }
  parse_output(top.get("output"), job);
  if (auto c = top.find("cache")) {
    job.cache_dir = output_path(*c, job.dir);
  } else {
    // Default: a cache folder next to the outputs, shared by every farm task of the job.
    const std::string first = !job.output.mesh.empty() ? job.output.mesh : job.output.image;
    job.cache_dir = (fs::path(first).parent_path() / "cache").string();
  }
  if (job.kind == "skeletal") {
    if (!job.output.image.empty()) throw JobError(file, "/output/image", "a skeletal job writes meshes, not images");
    parse_skeletal(top, job);
    // The method's own fields are read, and the unknown ones refused, by its unit (make_skeletal_method).
    job.skeletal.common_fields.assign(top.taken().begin(), top.taken().end());
    job.skeletal.json = std::make_shared<const nlohmann::json>(j);
  } else {
    parse_planar(top, job);
    // The method's own fields are read, and the unknown ones refused, by its unit (make_planar_method).
    job.planar.common_fields.assign(top.taken().begin(), top.taken().end());
    job.planar.json = std::make_shared<const nlohmann::json>(j);
  }
  return job;
}

Job load_job(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw JobError(path, "", "job file not found");
  const std::string text = read_file_bytes(path);
  return parse_job(text, path, fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string());
}

}  // namespace deform
