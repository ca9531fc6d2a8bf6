// The fields every `"kind": "planar"` job has (thesis chapters 3 and 4). A method's own fields and
// the contents of its keys are read by the method's unit (planar_job/planar_method.hpp).
#include "job/job.hpp"
#include "job/input_path.hpp"
#include "job/parse_planar.hpp"

namespace deform {
namespace {

/// A key interpolation mode field: `"interpolation": "linear" | "step" | "smooth"`.
KeyInterpolation read_interpolation(const JsonValue& v) {
  const std::string name = v.as_string();
  KeyInterpolation mode;
  if (!parse_key_interpolation(name, mode))
    v.fail("'" + name + "' is not a key interpolation: expected " + key_interpolation_names());
  return mode;
}

/// `"checkerboard": {"size": [w, h], "squares": n}`, the generated source image.
CheckerboardSource read_checkerboard(const JsonValue& v) {
  JsonObject o(v);
  CheckerboardSource c;
  const JsonValue size = o.get("size");
  const auto e = size.elements();
  if (e.size() != 2) size.fail("expected [width, height] in pixels");
  c.width = e[0].as_int();
  c.height = e[1].as_int();
  const std::string range = "1.." + std::to_string(kMaxCheckerboardSide);
  if (c.width < 1 || c.width > kMaxCheckerboardSide) e[0].fail("expected a width of " + range + " pixels");
  if (c.height < 1 || c.height > kMaxCheckerboardSide) e[1].fail("expected a height of " + range + " pixels");
  const JsonValue squares = o.get("squares");
  c.squares = squares.as_int();
  if (c.squares < 1 || c.squares > c.width)
    squares.fail("expected 1.." + std::to_string(c.width) + " squares across the width (a square at least 1 pixel wide)");
  o.finish();
  return c;
}

}  // namespace

void parse_planar(const JsonObject& top, Job& job) {
  PlanarJob& p = job.planar;
  const auto image = top.find("image");
  if (auto cb = top.find("checkerboard")) {
    if (image) cb->fail("give one source image: \"image\" or \"checkerboard\", not both");
    p.checkerboard = read_checkerboard(*cb);
  }
  if (image) p.image = input_path(*image, job);
  if (auto m = top.find("mesh")) p.mesh = input_path(*m, job);
  if (p.image.empty() && p.checkerboard.width == 0 && p.mesh.empty() && !job.output.image.empty())
    throw JobError(job.file, "/image", "an image output needs a source \"image\" (or a \"checkerboard\")");
  // The name is checked against the registry of methods by make_planar_method.
  p.method = top.get_string("method", "cauchy-green");
  // A job without a cage warps its whole image, for a method that maps without one (needs_cage):
  // load_planar_inputs asks the method and refuses the absence for the others, naming /cage.
  if (const auto cage = top.find("cage")) {
    const JsonValue cv = *cage;
    JsonObject co(cv);
    const auto pts = co.find("points");
    const auto obj = co.find("obj");
    if (bool(pts) == bool(obj)) cv.fail("give exactly one of \"points\" or \"obj\"");
    if (pts) {
      const auto e = pts->elements();
      if (e.size() < 3) pts->fail("expected at least 3 points [x, y], found " + std::to_string(e.size()));
      p.cage.resize(static_cast<Eigen::Index>(e.size()));
      for (size_t i = 0; i < e.size(); ++i) {
        const auto xy = e[i].as_numbers(2);
        p.cage[static_cast<Eigen::Index>(i)] = {xy[0], xy[1]};
      }
    } else {
      p.cage_obj = input_path(*obj, job);
    }
    co.finish();
  }
  p.density = top.get_number("density", 8.0);
  if (p.density <= 0) top.get("density").fail("expected a positive edge length in pixels");
  p.precision = top.get_choice("precision", {"double", "float"}, "double");
  p.supersamples = top.get_int("supersamples", 4);
  if (p.supersamples < 1 || p.supersamples > 16) top.get("supersamples").fail("expected 1..16 samples per pixel side");
  // Keys are optional: a job without them is one frame, frame 1, for a method whose map does not
  // depend on keys (riemann). A method that needs keys refuses their absence in its own unit, naming
  // /keys (require_keys, planar_job/planar_method.hpp): the parser knows no method's name.
  // The keys' interpolation, the job's default for the segment leaving each key (its own
  // "interpolation" overrides it); read here once for every method and key kind.
  if (auto m = top.find("interpolation")) p.interpolation = read_interpolation(*m);
  const auto keys = top.find("keys");
  if (!keys) {
    p.keys.push_back({1, "/keys", p.interpolation});
    return;
  }
  int last = 0;
  for (const JsonValue& e : keys->elements()) {
    JsonObject ko(e);  // the rest of the key is the method's
    PlanarKey k;
    k.json_path = e.path();
    k.frame = ko.get("frame").as_int();
    if (!p.keys.empty() && k.frame <= last) ko.get("frame").fail("key frames must increase");
    last = k.frame;
    const auto mode = ko.find("interpolation");
    k.interpolation = mode ? read_interpolation(*mode) : p.interpolation;
    p.keys.push_back(std::move(k));
  }
  if (p.keys.empty()) keys->fail("expected at least one key");
}

}  // namespace deform
