#include "diff/diff_verdict.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "mesh/mesh_io.hpp"

namespace fs = std::filesystem;

namespace deform {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass:
      return "pass";
    case Verdict::warn:
      return "warn";
    case Verdict::fail:
      return "fail";
    default:
      return "unreadable";
  }
}

namespace {

// severity order is the exit-code order: pass 0 < warn 1 < fail 2 < unreadable 4
Verdict worst(Verdict a, Verdict b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

bool over_percent(long count, long total, double percent) {
  return static_cast<double>(count) > percent / 100.0 * static_cast<double>(total);
}

enum class FileType { mesh, image, other };

FileType type_of(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (e == ".obj" || e == ".off" || e == ".ply") return FileType::mesh;
  if (e == ".exr" || e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff" ||
      e == ".hdr" || e == ".bmp")
    return FileType::image;
  return FileType::other;
}

FileDiff compare_files(const std::string& name, const std::string& a, const std::string& b,
                       const DiffThresholds& t) {
  FileDiff fd;
  fd.name = name;
  fd.path_a = a;
  fd.path_b = b;
  const FileType ta = type_of(a), tb = type_of(b);
  if (ta != tb || ta == FileType::other) {
    fd.kind = FileDiff::Kind::unreadable;
    fd.verdict = Verdict::unreadable;
    fd.message = ta != tb ? "cannot compare " + a + " with " + b + ": not the same kind of file"
                          : "unknown file type of " + a + " (expected a mesh .obj/.off/.ply or an image)";
    return fd;
  }
  try {
    if (ta == FileType::mesh) {
      MeshReadOptions opt;
      opt.check = false;  // report NaN vertices and degenerate faces instead of refusing them
      const TriMesh ma = read_mesh(a, opt);
      const TriMesh mb = read_mesh(b, opt);
      fd.kind = FileDiff::Kind::mesh;
      fd.mesh = diff_meshes(ma, mb, t.warn, t.fail);
      fd.verdict = mesh_verdict(fd.mesh, t);
    } else {
      fd.kind = FileDiff::Kind::image;
      fd.image = diff_images(a, b, t.warn, t.fail);
      fd.verdict = image_verdict(fd.image, t);
    }
  } catch (const std::exception& e) {
    fd.kind = FileDiff::Kind::unreadable;
    fd.verdict = Verdict::unreadable;
    fd.message = e.what();
  }
  return fd;
}

FileDiff unreadable(const std::string& name, const std::string& a, const std::string& b,
                    const std::string& why) {
  FileDiff fd;
  fd.name = name;
  fd.path_a = a;
  fd.path_b = b;
  fd.kind = FileDiff::Kind::unreadable;
  fd.verdict = Verdict::unreadable;
  fd.message = why;
  return fd;
}

/// Mesh and image files below `root`, by relative path (generic '/' separators); others in `skipped`.
std::map<std::string, std::string> list_folder(const fs::path& root, std::vector<std::string>& skipped) {
  std::map<std::string, std::string> files;
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied);
       it != fs::recursive_directory_iterator(); ++it) {
    if (!it->is_regular_file()) continue;
    const std::string rel = fs::relative(it->path(), root).generic_string();
    // hidden temporaries of write_file_atomic (".name.tmp-PID-N") are half-written files
    if (it->path().filename().string().rfind('.', 0) == 0) continue;
    if (type_of(it->path()) == FileType::other) {
      skipped.push_back(rel);
      continue;
    }
    files[rel] = it->path().string();
  }
  return files;
}

}  // namespace

Verdict mesh_verdict(const MeshDiff& d, const DiffThresholds& t) {
  if (!d.counts_equal || !d.topology_equal || d.nan_count > 0) return Verdict::fail;
  if (over_percent(d.over_fail, d.vertices_a, t.failpercent) || d.max > t.hardfail) return Verdict::fail;
  if (over_percent(d.over_warn, d.vertices_a, t.warnpercent) || d.max > t.hardwarn) return Verdict::warn;
  return Verdict::pass;
}

Verdict image_verdict(const ImageDiff& d, const DiffThresholds& t) {
  if (!d.size_equal || !d.channels_equal || d.nan_count > 0) return Verdict::fail;
  if (over_percent(d.fail_count, d.pixels, t.failpercent) || d.max > t.hardfail) return Verdict::fail;
  if (over_percent(d.warn_count, d.pixels, t.warnpercent) || d.max > t.hardwarn) return Verdict::warn;
  return Verdict::pass;
}

namespace {

/// A file only one of the folders holds: a failure.
/// @param present  the folder that holds it, `absent` the one that does not
FileDiff only_in(const std::string& name, const std::string& path, bool in_a, const std::string& present,
                 const std::string& absent) {
  FileDiff fd;
  fd.name = name;
  (in_a ? fd.path_a : fd.path_b) = path;
  fd.kind = FileDiff::Kind::missing;
  fd.verdict = Verdict::fail;
  fd.message = "only in " + present + " (missing in " + absent + ")";
  return fd;
}

/// Both folders' mesh and image files, matched by relative path (sorted), into r.files; the other
/// files of either into r.skipped (sorted, once each).
void diff_folders(const std::string& a, const std::string& b, const DiffThresholds& t, DiffReport& r) {
  std::vector<std::string> skipped_b;
  std::map<std::string, std::string> fa, fb;
  try {
    fa = list_folder(a, r.skipped);
    fb = list_folder(b, skipped_b);
  } catch (const fs::filesystem_error& e) {
    r.files.push_back(unreadable("", a, b, std::string("cannot list folder: ") + e.what()));
  }
  for (const std::string& s : skipped_b)
    if (std::find(r.skipped.begin(), r.skipped.end(), s) == r.skipped.end()) r.skipped.push_back(s);
  std::sort(r.skipped.begin(), r.skipped.end());
  auto ia = fa.begin();
  auto ib = fb.begin();
  while (ia != fa.end() || ib != fb.end()) {
    if (ib == fb.end() || (ia != fa.end() && ia->first < ib->first)) {
      r.files.push_back(only_in(ia->first, ia->second, true, a, b));
      ++ia;
    } else if (ia == fa.end() || ib->first < ia->first) {
      r.files.push_back(only_in(ib->first, ib->second, false, b, a));
      ++ib;
    } else {
      r.files.push_back(compare_files(ia->first, ia->second, ib->second, t));
      ++ia;
      ++ib;
    }
  }
}

}  // namespace

DiffReport diff_paths(const std::string& a, const std::string& b, const DiffThresholds& t) {
  DiffReport r;
  r.path_a = a;
  r.path_b = b;
  r.thresholds = t;
  std::error_code ea, eb;
  const fs::file_status sa = fs::status(a, ea), sb = fs::status(b, eb);
  const bool da = fs::is_directory(sa), db = fs::is_directory(sb);
  if (!fs::exists(sa) || !fs::exists(sb)) {
    const std::string missing = !fs::exists(sa) ? a : b;
    r.files.push_back(
        unreadable(fs::path(a).filename().string(), a, b, missing + ": no such file or folder"));
  } else if (da != db) {
    r.files.push_back(unreadable(fs::path(a).filename().string(), a, b,
                                 "cannot compare a file with a folder (" + (da ? a : b) + " is a folder)"));
  } else if (!da) {
    r.files.push_back(compare_files(fs::path(a).filename().string(), a, b, t));
  } else {
    diff_folders(a, b, t, r);
  }
  for (const FileDiff& f : r.files) r.verdict = worst(r.verdict, f.verdict);
  return r;
}

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const char* kind_name(FileDiff::Kind k) {
  switch (k) {
    case FileDiff::Kind::mesh:
      return "mesh";
    case FileDiff::Kind::image:
      return "image";
    case FileDiff::Kind::missing:
      return "missing";
    default:
      return "unreadable";
  }
}

std::string fmt(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

}  // namespace

nlohmann::json to_json(const DiffReport& r) {
  nlohmann::json j;
  j["verdict"] = verdict_name(r.verdict);
  j["exit_code"] = r.exit_code();
  j["a"] = r.path_a;
  j["b"] = r.path_b;
  j["thresholds"] = {{"fail", r.thresholds.fail},
                     {"warn", r.thresholds.warn},
                     {"failpercent", r.thresholds.failpercent},
                     {"warnpercent", r.thresholds.warnpercent},
                     {"hardfail", number(r.thresholds.hardfail)},
                     {"hardwarn", number(r.thresholds.hardwarn)}};
  j["skipped"] = r.skipped;
  j["files"] = nlohmann::json::array();
  for (const FileDiff& f : r.files) {
    nlohmann::json e;
    e["name"] = f.name;
    e["kind"] = kind_name(f.kind);
    e["a"] = f.path_a;
    e["b"] = f.path_b;
    e["verdict"] = verdict_name(f.verdict);
    if (f.kind == FileDiff::Kind::mesh) {
      const MeshDiff& m = f.mesh;
      e["vertices"] = {m.vertices_a, m.vertices_b};
      e["faces"] = {m.faces_a, m.faces_b};
      e["counts_equal"] = m.counts_equal;
      e["topology_equal"] = m.topology_equal;
      e["max"] = number(m.max);
      e["mean"] = number(m.mean);
      e["rms"] = number(m.rms);
      e["max_rel_bbox"] = number(m.max_rel_bbox);
      e["worst_vertex"] = m.worst_vertex;
      e["hausdorff"] = number(m.hausdorff);
      e["normal_deviation_deg"] = number(m.normal_deviation_deg);
      e["worst_face"] = m.worst_face;
      e["nan_count"] = m.nan_count;
      e["warn_count"] = m.over_warn;
      e["fail_count"] = m.over_fail;
    } else if (f.kind == FileDiff::Kind::image) {
      const ImageDiff& d = f.image;
      e["size"] = {{d.width_a, d.height_a, d.channels_a}, {d.width_b, d.height_b, d.channels_b}};
      e["size_equal"] = d.size_equal;
      e["channels_equal"] = d.channels_equal;
      e["mean"] = number(d.mean);
      e["rms"] = number(d.rms);
      e["psnr"] = number(d.psnr);
      e["max"] = number(d.max);
      e["max_pixel"] = {d.max_x, d.max_y, d.max_channel};
      e["warn_count"] = d.warn_count;
      e["fail_count"] = d.fail_count;
      e["nan_count"] = d.nan_count;
    } else {
      e["message"] = f.message;
    }
    j["files"].push_back(e);
  }
  return j;
}

std::string to_text(const DiffReport& r) {
  std::ostringstream o;
  for (const FileDiff& f : r.files) {
    std::string up = verdict_name(f.verdict);
    for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    o << up << "  " << (f.name.empty() ? f.path_a : f.name) << "\n";
    if (f.kind == FileDiff::Kind::mesh) {
      const MeshDiff& m = f.mesh;
      o << "  vertices " << m.vertices_a << " / " << m.vertices_b << ", faces " << m.faces_a << " / "
        << m.faces_b
        << (m.topology_equal ? ", same topology"
            : m.counts_equal ? ", faces differ"
                             : ", counts differ")
        << "\n";
      if (m.counts_equal && m.worst_vertex < 0)
        o << "  displacement 0 (no vertex moved)\n";
      else if (m.counts_equal)
        o << "  displacement max " << fmt(m.max) << " at vertex " << m.worst_vertex << " ("
          << fmt(m.max_rel_bbox) << " of the bbox diagonal), mean " << fmt(m.mean) << ", rms " << fmt(m.rms)
          << ", " << m.over_fail << " vertices over " << fmt(r.thresholds.fail) << "\n";
      o << "  hausdorff " << fmt(m.hausdorff) << ", normal deviation " << fmt(m.normal_deviation_deg)
        << " deg, NaN vertices " << m.nan_count << "\n";
    } else if (f.kind == FileDiff::Kind::image) {
      const ImageDiff& d = f.image;
      if (!d.size_equal || !d.channels_equal) {
        o << "  sizes differ: " << d.width_a << "x" << d.height_a << "x" << d.channels_a << " vs "
          << d.width_b << "x" << d.height_b << "x" << d.channels_b << "\n";
      } else {
        o << "  mean error " << fmt(d.mean) << ", RMS " << fmt(d.rms) << ", PSNR "
          << (std::isfinite(d.psnr) ? fmt(d.psnr) : std::string("inf")) << " dB\n"
          << "  max error " << fmt(d.max) << " at (" << d.max_x << ", " << d.max_y << ", channel "
          << d.max_channel << ")\n"
          << "  " << d.warn_count << " pixels over warn " << fmt(r.thresholds.warn) << ", " << d.fail_count
          << " over fail " << fmt(r.thresholds.fail) << " (of " << d.pixels << ")\n";
      }
    } else {
      o << "  " << f.message << "\n";
    }
  }
  if (!r.skipped.empty()) {
    o << "not compared (other file types):";
    for (size_t i = 0; i < r.skipped.size() && i < 5; ++i) o << " " << r.skipped[i];
    if (r.skipped.size() > 5) o << " ... (" << r.skipped.size() << " in all)";
    o << "\n";
  }
  long compared = 0;
  for (const FileDiff& f : r.files)
    compared += f.kind == FileDiff::Kind::mesh || f.kind == FileDiff::Kind::image;
  std::string up = verdict_name(r.verdict);
  for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  o << up << ": " << compared << " of " << r.files.size() << " file" << (r.files.size() == 1 ? "" : "s")
    << " compared (exit " << r.exit_code() << ")\n";
  return o.str();
}

}  // namespace deform
