#include "core/output_pattern.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace deform {
namespace {

struct Token {
  size_t begin = std::string::npos, end = 0;
  int width = 0;
};

// Finds the one frame token of a pattern; throws on two tokens or a bad `%` token.
Token find_token(const std::string& p) {
  Token tok;
  int count = 0;
  for (size_t i = 0; i < p.size();) {
    Token t;
    if (p[i] == '#' || p[i] == '@') {
      const char c = p[i];
      size_t j = i;
      while (j < p.size() && p[j] == c) ++j;
      t.begin = i;
      t.end = j;
      // A single '#' means 4 digits (farm convention); '##' .. a run of n '#' means n digits.
      t.width = (c == '#' && j - i == 1) ? 4 : static_cast<int>(j - i);
      i = j;
    } else if (p[i] == '%' && i + 1 < p.size() && p[i + 1] == '%') {
      i += 2;
      continue;
    } else if (p[i] == '%') {
      size_t j = i + 1;
      while (j < p.size() && p[j] >= '0' && p[j] <= '9') ++j;
      if (j >= p.size() || p[j] != 'd')
        throw Error("output pattern '" + p + "': only %d or %0Nd may follow '%'", kExitBadJob);
      t.begin = i;
      t.end = j + 1;
      t.width = j > i + 1 ? std::atoi(p.substr(i + 1, j - i - 1).c_str()) : 0;
      if (t.width > 12) throw Error("output pattern '" + p + "': padding wider than 12", kExitBadJob);
      i = j + 1;
    } else {
      ++i;
      continue;
    }
    if (++count > 1) throw Error("output pattern '" + p + "' has more than one frame token", kExitBadJob);
    tok = t;
  }
  return tok;
}

}  // namespace

bool has_frame_token(const std::string& pattern) { return find_token(pattern).begin != std::string::npos; }

std::string expand_frame_pattern(const std::string& pattern, int frame) {
  const Token t = find_token(pattern);
  if (t.begin == std::string::npos) return pattern;
  char digits[32];
  const long long mag = frame < 0 ? -static_cast<long long>(frame) : frame;
  std::snprintf(digits, sizeof digits, "%s%0*lld", frame < 0 ? "-" : "", t.width, mag);
  std::string out = pattern.substr(0, t.begin) + digits + pattern.substr(t.end);
  // '%%' in a printf-style pattern is a literal percent sign.
  for (size_t i = 0; (i = out.find("%%", i)) != std::string::npos; ++i) out.erase(i, 1);
  return out;
}

}  // namespace deform
