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

std::string range_text(long long a, long long b) {
  return a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b);
}

}  // namespace

std::vector<FrameRange> parse_frame_ranges(const std::string& spec) {
  std::vector<FrameRange> ranges;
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
    ranges.push_back({a, a + (b - a) / step * step, step, item});
    start = comma + 1;
    if (comma == spec.size()) break;
  }
  return ranges;
}

std::vector<int> parse_frame_spec(const std::string& spec) {
  std::vector<int> frames;
  std::set<int> seen;
  const std::vector<FrameRange> ranges = parse_frame_ranges(spec);
  for (const FrameRange& r : ranges)
    if ((r.last - r.first) / r.step > 10000000) bad(spec, r.item, "names more than 1e7 frames");
  for (const FrameRange& r : ranges)
    for (long long f = r.first; f <= r.last; f += r.step)
      if (seen.insert(static_cast<int>(f)).second) frames.push_back(static_cast<int>(f));
  return frames;
}

void check_frames_defined(const std::string& spec, long long lo, long long hi, const std::string& where) {
  const std::vector<FrameRange> ranges = parse_frame_ranges(spec);
  if (lo > hi) throw Error(where + ": the job defines no frames", kExitBadJob);
  std::vector<std::string> outside;
  long long count = 0;
  for (const FrameRange& r : ranges) {
    // The part below the job's span, then the part above it, each as one range of the item's frames.
    if (r.first < lo) {
      const long long end = std::min(r.last, lo - 1);
      const long long last_in = r.first + (end - r.first) / r.step * r.step;
      outside.push_back(range_text(r.first, last_in) + (r.step > 1 && last_in > r.first ? "x" + std::to_string(r.step) : ""));
      count += (last_in - r.first) / r.step + 1;
    }
    if (r.last > hi) {
      long long begin = std::max(r.first, hi + 1);
      begin = r.first + (begin - r.first + r.step - 1) / r.step * r.step;
      if (begin <= r.last) {
        outside.push_back(range_text(begin, r.last) + (r.step > 1 && r.last > begin ? "x" + std::to_string(r.step) : ""));
        count += (r.last - begin) / r.step + 1;
      }
    }
  }
  if (outside.empty()) return;
  std::string list;
  for (size_t i = 0; i < outside.size() && i < 5; ++i) list += (i ? ", " : "") + outside[i];
  if (outside.size() > 5) list += ", ...";
  throw Error(where + ": frame spec '" + spec + "' names " + std::to_string(count) + " frame" +
                  (count == 1 ? "" : "s") + " the job does not define (" + list + "); the job's frames are " +
                  range_text(lo, hi),
              kExitBadJob);
}

std::string format_frame_spec(const std::vector<int>& frames) {
  std::string out;
  for (size_t i = 0; i < frames.size();) {
    size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + range_text(frames[i], frames[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace deform
