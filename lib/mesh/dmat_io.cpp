#include "mesh/dmat_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/text_scan.hpp"

namespace deform {

namespace {

long header_number(TextScan& sc, const std::string& path, const char* what) {
  const std::string_view tok = sc.line_token();
  long v = 0;
  if (tok.empty())
    throw InputError(path, std::string("DMAT header: missing ") + what + " (expected `cols rows`)");
  if (!parse_long(tok, v))
    throw InputError(path,
                     std::string("DMAT header: ") + what + " is " + quote_token(tok) + ", not an integer");
  if (v < 0) throw InputError(path, std::string("DMAT header: negative ") + what + " " + std::to_string(v));
  return v;
}

Eigen::MatrixXd read_binary_body(const std::string& path, const std::string& bytes, TextScan& sc) {
  // libigl binary DMAT: after `0 0\n` comes `cols rows\n` and the raw column-major doubles.
  const long cols = header_number(sc, path, "column count");
  const long rows = header_number(sc, path, "row count");
  sc.skip_blanks();
  if (sc.at_end() || sc.text()[sc.pos()] != '\n')
    throw InputError(path, "binary DMAT: second header line must be `cols rows`");
  const size_t begin = sc.pos() + 1;
  const size_t held = (bytes.size() - begin) / sizeof(double);
  // Compared by division: cols * rows of a corrupt header (100 x 5.6e17) overflows, and a wrapped
  // product passed this check (found by tests/fuzz, UBSan).
  if (rows > 0 && static_cast<size_t>(cols) > held / static_cast<size_t>(rows))
    throw InputError(path, "binary DMAT: has " + std::to_string(held) + " numbers, the header announces " +
                               std::to_string(cols) + " x " + std::to_string(rows));
  const size_t need = static_cast<size_t>(cols) * static_cast<size_t>(rows) * sizeof(double);
  Eigen::MatrixXd M(rows, cols);
  if (need) std::memcpy(M.data(), bytes.data() + begin, need);  // Eigen is column-major too
  // over the entries, not cols x rows loops: a 1e18 x 0 header would spin through empty columns
  for (Eigen::Index i = 0; i < M.size(); ++i)
    if (!std::isfinite(M.data()[i]))
      throw InputError(path, "binary DMAT: entry (row " + std::to_string(i % rows) + ", column " +
                                 std::to_string(i / rows) + ") is not finite");
  return M;
}

}  // namespace

Eigen::MatrixXd read_dmat(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  TextScan sc(bytes);
  const long cols = header_number(sc, path, "column count");
  const long rows = header_number(sc, path, "row count");
  if (cols == 0 && rows == 0) {
    // `0 0` is libigl's marker of the binary variant; an empty ASCII matrix would be `0 0` too,
    // and then ends here.
    sc.skip_space();
    if (sc.at_end()) return Eigen::MatrixXd(0, 0);
    TextScan sc2(bytes);
    sc2.set_pos(sc.pos());
    return read_binary_body(path, bytes, sc2);
  }
  if (cols > 0 && rows > (long(1) << 40) / cols)
    throw InputError(path,
                     "DMAT header: " + std::to_string(cols) + " x " + std::to_string(rows) + " is too large");
  {
    const std::string_view extra = sc.line_token();
    if (!extra.empty())
      throw InputError(path,
                       "DMAT header: first line must be `cols rows`, found extra " + quote_token(extra));
  }
  // Each ASCII number takes at least two bytes (a digit and a separator): a header announcing more
  // is refused before the allocation (a 3 x 2.4e11 header allocated 5.8 TB; found by tests/fuzz).
  if (rows * cols > static_cast<long>(bytes.size() / 2) + 1)
    throw InputError(path, "the header `" + std::to_string(cols) + " " + std::to_string(rows) + "` announces " +
                               std::to_string(rows * cols) + " numbers, more than the file's " +
                               std::to_string(bytes.size()) + " bytes can hold (truncated?)");
  Eigen::MatrixXd M(rows, cols);
  double* out = M.data();  // column-major, as the file
  const long n = rows * cols;
  for (long i = 0; i < n; ++i) {
    const std::string_view tok = sc.token();
    if (tok.empty())
      throw InputError(path, "has " + std::to_string(i) + " numbers, the header `" + std::to_string(cols) +
                                 " " + std::to_string(rows) + "` announces " + std::to_string(n) +
                                 " (truncated?)");
    double v;
    if (!parse_double(tok, v))
      throw InputError(path,
                       "line " + std::to_string(sc.line()) + ": " + quote_token(tok) + " is not a number");
    if (!std::isfinite(v))
      throw InputError(path, "line " + std::to_string(sc.line()) + ": entry (row " +
                                 std::to_string(i % (rows ? rows : 1)) + ", column " +
                                 std::to_string(i / (rows ? rows : 1)) + ") is " + std::string(tok));
    out[i] = v;
  }
  const std::string_view extra = sc.token();
  if (!extra.empty())
    throw InputError(path, "line " + std::to_string(sc.line()) + ": more than the " + std::to_string(n) +
                               " numbers the header `" + std::to_string(cols) + " " + std::to_string(rows) +
                               "` announces");
  return M;
}

void write_dmat(const std::string& path, const Eigen::MatrixXd& M, bool binary) {
  if (!M.allFinite()) throw RuntimeFailure("cannot write " + path + ": matrix holds NaN or inf");
  if (binary) {
    std::string buf = "0 0\n" + std::to_string(M.cols()) + " " + std::to_string(M.rows()) + "\n";
    const size_t head = buf.size();
    buf.resize(head + sizeof(double) * static_cast<size_t>(M.size()));
    const uint16_t probe = 1;
    const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    char* out = buf.data() + head;
    for (Eigen::Index i = 0; i < M.size(); ++i) {  // M.data() is column-major, as the file
      const double v = M.data()[i];
      const char* b = reinterpret_cast<const char*>(&v);
      for (size_t k = 0; k < sizeof(double); ++k) out[8 * i + k] = little ? b[k] : b[7 - k];
    }
    write_text_atomic(path, buf);
    return;
  }
  std::string buf;
  buf.reserve(32 + static_cast<size_t>(M.size()) * 24);
  buf += std::to_string(M.cols()) + " " + std::to_string(M.rows()) + "\n";
  char num[64];
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r) {
      // shortest round-trip form: exact on read-back, and no longer than %.17g
      const auto res = std::to_chars(num, num + sizeof(num), M(r, c));
      buf.append(num, res.ptr);
      buf += '\n';
    }
  write_text_atomic(path, buf);
}

}  // namespace deform
