#include "mesh/text_scan.hpp"

#include <charconv>

namespace deform {

void TextScan::skip_blanks() {
  while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r')) ++pos_;
}

void TextScan::skip_space() {
  while (pos_ < s_.size()) {
    const char c = s_[pos_];
    if (c == '\n') {
      ++line_;
    } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
      break;
    }
    ++pos_;
  }
}

void TextScan::next_line() {
  while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  if (pos_ < s_.size()) {
    ++pos_;
    ++line_;
  }
}

static bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string_view TextScan::token() {
  skip_space();
  const size_t b = pos_;
  while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
  return s_.substr(b, pos_ - b);
}

std::string_view TextScan::line_token() {
  skip_blanks();
  const size_t b = pos_;
  while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
  return s_.substr(b, pos_ - b);
}

std::string_view TextScan::rest_of_line() {
  const size_t b = pos_;
  while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  std::string_view r = s_.substr(b, pos_ - b);
  if (!r.empty() && r.back() == '\r') r.remove_suffix(1);
  if (pos_ < s_.size()) {
    ++pos_;
    ++line_;
  }
  return r;
}

void TextScan::set_pos(size_t p) {
  if (p > s_.size()) p = s_.size();
  for (; pos_ < p; ++pos_)
    if (s_[pos_] == '\n') ++line_;
}

bool parse_double(std::string_view tok, double& out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+', which printf-style writers may emit
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_long(std::string_view tok, long& out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

std::string quote_token(std::string_view tok) {
  if (tok.size() > 40) return "'" + std::string(tok.substr(0, 37)) + "...'";
  return "'" + std::string(tok) + "'";
}

}  // namespace deform
