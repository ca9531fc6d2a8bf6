#pragma once
// The jobs of configs/ as tests use them: listed, and copied into a scratch folder with their inputs
// still found and their outputs and cache moved there, so no test writes into the source tree.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace deform_test {

inline const std::filesystem::path kConfigsDir = std::filesystem::path(DEFORM_SOURCE_DIR) / "configs";

/// Every job of configs/ (each *.json but schema.json), sorted by name.
inline std::vector<std::filesystem::path> config_jobs() {
  std::vector<std::filesystem::path> jobs;
  for (const auto& e : std::filesystem::directory_iterator(kConfigsDir))
    if (e.path().extension() == ".json" && e.path().filename() != "schema.json") jobs.push_back(e.path());
  std::sort(jobs.begin(), jobs.end());
  return jobs;
}

/// The reference jobs of configs/figures/ (the thesis's figures with committed baselines under
/// data/baselines/, docs/FIGURES.md), sorted by name. Not in config_jobs(): the per-method
/// conformance and mutation tests keep to the example jobs; tests/figures validates and runs these.
inline std::vector<std::filesystem::path> figure_jobs() {
  std::vector<std::filesystem::path> jobs;
  for (const auto& e : std::filesystem::directory_iterator(kConfigsDir / "figures"))
    if (e.path().extension() == ".json") jobs.push_back(e.path());
  std::sort(jobs.begin(), jobs.end());
  return jobs;
}

/// The job file `path`, parsed; throws if it cannot be read.
inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

/// True for the job fields, at any depth, whose string value is an input file (a relative one
/// resolves against the job file's folder).
inline bool is_input_path_field(const std::string& key) {
  return key == "rest" || key == "skeleton" || key == "handles" || key == "dmat" || key == "image" ||
         key == "mesh" || key == "obj" || key == "pose" || key == "rig";
}

namespace detail {
inline void visit_inputs(nlohmann::json& j, const std::filesystem::path& from, std::vector<std::string>* files) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "output") continue;
      if (it.value().is_string() && is_input_path_field(it.key())) {
        const std::filesystem::path p(it.value().get<std::string>());
        if (!from.empty() && !p.is_absolute()) it.value() = (from / p).lexically_normal().string();
        if (files) files->push_back(it.value().get<std::string>());
      } else {
        visit_inputs(it.value(), from, files);
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) visit_inputs(e, from, files);
  }
}
}  // namespace detail

/// The input files a job names, as written (its "output" fields are not inputs).
///
/// @param job  a job's JSON
/// @return     the paths, in the job's field order
inline std::vector<std::string> job_inputs(const nlohmann::json& job) {
  nlohmann::json j = job;
  std::vector<std::string> files;
  detail::visit_inputs(j, {}, &files);
  return files;
}

/// The job of `config`, made movable to any folder: its relative input paths made absolute, its
/// "output" and "cache" fields removed (the caller names the outputs and passes --cache).
///
/// @param config  a job file, e.g. configs/horse-p2p.json
/// @throws std::runtime_error (failing the test) if a file the job reads is absent, naming the file
///         and what makes it (the job's "inputs_from": a data-gen command or a Debian package), so a
///         test on a config never passes on a refused job
inline nlohmann::json relocated_config(const std::filesystem::path& config) {
  nlohmann::json j = read_json(config);
  j.erase("output");
  j.erase("cache");
  std::vector<std::string> files;
  detail::visit_inputs(j, config.parent_path(), &files);
  for (const std::string& f : files)
    if (!std::filesystem::exists(f))
      throw std::runtime_error("test data missing: " + f + ", read by " + config.string() + " (" +
                               (j.contains("inputs_from") ? "made by: " + j["inputs_from"].get<std::string>()
                                                          : std::string("committed under data/")) + ")");
  return j;
}

/// Write a copy of a config job into `dir` (made if needed), its outputs there too.
///
/// @param job     the job, from relocated_config (perhaps changed by the test)
/// @param output  the config's own "output" field: each of its meshes, images and report goes to
///                DIR/STEM.####.EXT (the extension kept) and DIR/STEM.json; other fields are kept
/// @param images  false drops the image output (the slowest to write, when a test reads no image)
/// @return        the job file, DIR/STEM-job.json
inline std::string write_config_copy(nlohmann::json job, const nlohmann::json& output,
                                     const std::filesystem::path& dir, const std::string& stem, bool images = true) {
  nlohmann::json o = output;
  for (const char* kind : {"mesh", "image"})
    if (o.contains(kind))
      o[kind] = (dir / (stem + ".####" + std::filesystem::path(o[kind].get<std::string>()).extension().string())).string();
  if (!images) o.erase("image");
  if (o.contains("report")) o["report"] = (dir / (stem + ".json")).string();
  job["output"] = o;
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (stem + "-job.json");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << job.dump(1);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path.string();
}

}  // namespace deform_test
