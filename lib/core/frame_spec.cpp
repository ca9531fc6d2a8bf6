#include "core/frame_spec.hpp"

#include <charconv>
#include <set>

#include "core/error.hpp"

namespace deform {
namespace {

[[noreturn]] void bad(const std::string& spec, const std::string& item, const std::string& why) {
  throw Error("frame spec '" + spec + "': item '" + item + "' " + why, kExitBadJob);
}

// Reads an optionally signed integer at s[pos...]; advances pos.
bool read_int(const std::string& s, size_t& pos, long long& out) {
  const char* first = s.data() + pos;
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec != std::errc() || ptr == first) return false;
  pos = static_cast<size_t>(ptr - s.data());
  return true;
}

}  // namespace

std::vector<int> parse_frame_spec(const std::string& spec) {
  std::vector<int> frames;
  std::set<int> seen;
  if (spec.empty()) throw Error("frame spec is empty", kExitBadJob);
  size_t start = 0;
  while (start <= spec.size()) {
    size_t comma = spec.find(',', start);
    if (comma == std::string::npos) comma = spec.size();
    const std::string item = spec.substr(start, comma - start);
    if (item.empty()) bad(spec, item, "is empty");
    size_t pos = 0;
    long long a = 0, b = 0, step = 1;
    if (!read_int(item, pos, a)) bad(spec, item, "does not start with a frame number");
    b = a;
    if (pos < item.size()) {
      if (item[pos] != '-') bad(spec, item, "has an unexpected character '" + item.substr(pos, 1) + "'");
      ++pos;
      if (!read_int(item, pos, b)) bad(spec, item, "has no end frame after '-'");
      if (pos < item.size()) {
        if (item[pos] != 'x') bad(spec, item, "has an unexpected character '" + item.substr(pos, 1) + "'");
        ++pos;
        if (!read_int(item, pos, step) || pos != item.size()) bad(spec, item, "has no step after 'x'");
        if (step <= 0) bad(spec, item, "has a step that is not positive");
      }
      if (b < a) bad(spec, item, "ends before it starts");
    }
    const long long limit = 100000000;
    if (a < -limit || b > limit) bad(spec, item, "is out of the frame range +-1e8");
    if ((b - a) / step > 10000000) bad(spec, item, "names more than 1e7 frames");
    for (long long f = a; f <= b; f += step) {
      if (seen.insert(static_cast<int>(f)).second) frames.push_back(static_cast<int>(f));
    }
    start = comma + 1;
    if (comma == spec.size()) break;
  }
  return frames;
}

}  // namespace deform
