// The fields of a `"kind": "planar"` job (thesis chapter 3).
#include "job/job.hpp"
#include "job/job_parse_common.hpp"

namespace deform {
namespace {

Eigen::VectorXcd points(const JsonValue& v, size_t min_count) {
  const auto e = v.elements();
  if (e.size() < min_count)
    v.fail("expected at least " + std::to_string(min_count) + " points [x, y], found " + std::to_string(e.size()));
  Eigen::VectorXcd z(static_cast<Eigen::Index>(e.size()));
  for (size_t i = 0; i < e.size(); ++i) {
    const auto xy = e[i].as_numbers(2);
    z[static_cast<Eigen::Index>(i)] = {xy[0], xy[1]};
  }
  return z;
}

}  // namespace

void parse_planar(const JsonObject& top, Job& job) {
  PlanarJob& p = job.planar;
  if (auto im = top.find("image")) p.image = input_path(*im, job);
  if (auto m = top.find("mesh")) p.mesh = input_path(*m, job);
  if (p.image.empty() && p.mesh.empty() && !job.output.image.empty())
    top.get("image").fail("an image output needs a source \"image\"");
  p.method = top.get_choice("method", {"cauchy-green", "szego", "p2p", "mls"}, "cauchy-green");
  const bool by_controls = p.method == "p2p" || p.method == "mls";
  {
    const JsonValue cv = top.get("cage");
    JsonObject co(cv);
    const auto pts = co.find("points");
    const auto obj = co.find("obj");
    if (bool(pts) == bool(obj)) cv.fail("give exactly one of \"points\" or \"obj\"");
    if (pts) p.cage = points(*pts, 3);
    else p.cage_obj = input_path(*obj, job);
    co.finish();
  }
  if (auto c = top.find("controls")) p.controls = points(*c, 1);
  if (by_controls && p.controls.size() == 0) top.get("controls").fail("method '" + p.method + "' needs control points");
  if (!by_controls && top.has("controls")) top.get("controls").fail("control points are for methods p2p and mls");
  p.lambda = top.get_number("lambda", 1e-3);
  if (p.lambda < 0) top.get("lambda").fail("expected lambda >= 0");
  p.alpha = top.get_number("alpha", 1.0);
  if (p.alpha <= 0) top.get("alpha").fail("expected alpha > 0");
  p.density = top.get_number("density", 8.0);
  if (p.density <= 0) top.get("density").fail("expected a positive edge length in pixels");
  if (auto sz = top.find("szego")) {
    JsonObject so(*sz);
    p.szego_samples = so.get_int("samples_per_edge", 16);
    if (p.szego_samples < 2 || p.szego_samples > 4096) so.get("samples_per_edge").fail("expected 2..4096");
    so.finish();
  }
  p.precision = top.get_choice("precision", {"double", "float"}, "double");
  p.supersamples = top.get_int("supersamples", 4);
  if (p.supersamples < 1 || p.supersamples > 16) top.get("supersamples").fail("expected 1..16 samples per pixel side");
  const JsonValue keys = top.get("keys");
  int last = 0;
  for (const JsonValue& e : keys.elements()) {
    JsonObject ko(e);
    PlanarKey k;
    k.json_path = e.path();
    k.frame = ko.get("frame").as_int();
    if (!p.keys.empty() && k.frame <= last) ko.get("frame").fail("key frames must increase");
    last = k.frame;
    if (by_controls) {
      k.controls = points(ko.get("controls"), 1);
      if (k.controls.size() != p.controls.size())
        ko.get("controls").fail("has " + std::to_string(k.controls.size()) + " targets; there are " +
                                std::to_string(p.controls.size()) + " control points");
    } else {
      k.cage = points(ko.get("cage"), 3);
      if (p.cage_obj.empty() && k.cage.size() != p.cage.size())
        ko.get("cage").fail("has " + std::to_string(k.cage.size()) + " vertices; the cage has " +
                            std::to_string(p.cage.size()));
    }
    ko.finish();
    p.keys.push_back(std::move(k));
  }
  if (p.keys.empty()) keys.fail("expected at least one key");
}

}  // namespace deform
