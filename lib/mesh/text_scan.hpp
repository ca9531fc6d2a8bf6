#pragma once
// A cursor over a whole text file for the ASCII readers (DMAT, TGF, OBJ pre-scan). std::from_chars
// parses numbers without locale and without the allocations of iostreams
// (docs/PERFORMANCE_HISTORY.md, "Mesh reading").
#include <cstddef>
#include <string>
#include <string_view>

namespace deform {

/// Sequential reader of whitespace-separated tokens in a text buffer, tracking the line number so
/// that errors can say where the file is wrong.
class TextScan {
 public:
  /// @param text  whole file contents (must outlive the scanner)
  explicit TextScan(std::string_view text) : s_(text) {}

  /// Skip blanks (spaces, tabs, '\r') but not newlines.
  void skip_blanks();
  /// Skip all whitespace including newlines.
  void skip_space();
  /// Skip to the start of the next line.
  void next_line();
  /// True at the end of the buffer (after skipping nothing).
  bool at_end() const { return pos_ >= s_.size(); }
  /// True if the cursor sits at '\n' or the end.
  bool at_eol() const { return pos_ >= s_.size() || s_[pos_] == '\n'; }
  /// The next whitespace-delimited token on any line (skips whitespace first); empty at the end.
  std::string_view token();
  /// The next token on the current line only; empty at the end of the line.
  std::string_view line_token();
  /// The rest of the current line (without '\n'), cursor moves to the next line.
  std::string_view rest_of_line();
  /// 1-based line number of the cursor.
  long line() const { return line_; }
  size_t pos() const { return pos_; }
  void set_pos(size_t p);  ///< move the cursor forward to byte offset p (recounting lines)
  std::string_view text() const { return s_; }

 private:
  std::string_view s_;
  size_t pos_ = 0;
  long line_ = 1;
};

/// Parse a whole token as a double (accepts "nan"/"inf", which callers reject with their own
/// message). @return false if the token is not entirely a number.
bool parse_double(std::string_view tok, double& out);

/// Parse a whole token as a (signed) long. @return false if the token is not entirely an integer.
bool parse_long(std::string_view tok, long& out);

/// Quote a token for an error message, shortened to 40 characters.
std::string quote_token(std::string_view tok);

}  // namespace deform
