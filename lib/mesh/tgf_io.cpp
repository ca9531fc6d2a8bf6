#include "mesh/tgf_io.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/text_scan.hpp"

namespace deform {

namespace {

std::string at_line(long line) { return "line " + std::to_string(line) + ": "; }

/// A joint line `index x y z` (index 1-based, in order), its first token already read.
void read_joint_line(const std::string& path, TextScan& sc, long line, std::string_view first,
                     std::vector<double>& xyz) {
  long index;
  if (!parse_long(first, index))
    throw InputError(path, at_line(line) + "joint index " + quote_token(first) + " is not an integer");
  const long expected = static_cast<long>(xyz.size() / 3) + 1;
  if (index != expected)
    throw InputError(path, at_line(line) + "joint index " + std::to_string(index) + ", expected " +
                               std::to_string(expected) + " (joints must be numbered 1, 2, ... in order)");
  for (int k = 0; k < 3; ++k) {
    const std::string_view tok = sc.line_token();
    double v;
    if (tok.empty())
      throw InputError(path, at_line(line) + "joint " + std::to_string(index) + " has fewer than 3 coordinates");
    if (!parse_double(tok, v))
      throw InputError(path, at_line(line) + "joint " + std::to_string(index) + " coordinate " + quote_token(tok) +
                                 " is not a number");
    if (!std::isfinite(v))
      throw InputError(path, at_line(line) + "joint " + std::to_string(index) + " coordinate is " + std::string(tok));
    xyz.push_back(v);
  }
}

/// A bone line `parent child` (1-based joints), its first token already read; edges gets the
/// 0-based pair. Forward kinematics needs a tree: one parent bone per joint.
void read_bone_line(const std::string& path, TextScan& sc, long line, std::string_view first, long joints,
                    std::vector<int>& edges) {
  const std::string_view second = sc.line_token();
  long a, b;
  if (!parse_long(first, a) || second.empty() || !parse_long(second, b))
    throw InputError(path, at_line(line) + "bone line must be `parent child` (1-based), found " + quote_token(first) +
                               " " + quote_token(second));
  for (long j : {a, b})
    if (j < 1 || j > joints)
      throw InputError(path, at_line(line) + "bone " + std::to_string(edges.size() / 2) + " names joint " +
                                 std::to_string(j) + "; the skeleton has " + std::to_string(joints) +
                                 " joints (1-based)");
  if (a == b)
    throw InputError(path, at_line(line) + "bone " + std::to_string(edges.size() / 2) + " joins joint " +
                               std::to_string(a) + " to itself");
  for (size_t k = 0; k < edges.size(); k += 2)
    if (edges[k + 1] == b - 1)
      throw InputError(path, at_line(line) + "joint " + std::to_string(b) + " is the child of bone " +
                                 std::to_string(k / 2) + " and of bone " + std::to_string(edges.size() / 2) +
                                 ": each joint can have only one parent bone");
  edges.push_back(static_cast<int>(a - 1));
  edges.push_back(static_cast<int>(b - 1));
}

/// With one parent per joint, a cycle is the only way left to not be a forest.
void require_forest(const std::string& path, long joints, const std::vector<int>& edges) {
  std::vector<int> parent(joints, -1);
  for (size_t k = 0; k < edges.size(); k += 2) parent[edges[k + 1]] = edges[k];
  for (long j = 0; j < joints; ++j) {
    long p = j, steps = 0;
    while (parent[p] >= 0 && steps <= joints) {
      p = parent[p];
      ++steps;
    }
    if (steps > joints)
      throw InputError(path, "the bones form a cycle through joint " + std::to_string(j + 1) +
                                 " (1-based): a skeleton must be a tree");
  }
}

}  // namespace

TgfSkeleton read_tgf(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  TextScan sc(bytes);
  std::vector<double> xyz;
  std::vector<int> edges;
  bool in_bones = false, closed = false;
  while (!sc.at_end() && !closed) {
    const long line = sc.line();
    const std::string_view first = sc.line_token();
    if (first.empty()) {  // blank line
      sc.next_line();
      continue;
    }
    if (first[0] == '#') {
      // the first `#` separates joints from bones; a second one ends the edge list
      if (in_bones) closed = true;
      in_bones = true;
      sc.next_line();
      continue;
    }
    if (!in_bones)
      read_joint_line(path, sc, line, first, xyz);
    else
      read_bone_line(path, sc, line, first, static_cast<long>(xyz.size() / 3), edges);
    sc.next_line();  // extra columns are ignored, unparsed
  }
  if (!in_bones) throw InputError(path, "no `#` line separating joints from bones: not a TGF file?");
  if (xyz.empty()) throw InputError(path, "no joints");
  const long nj = static_cast<long>(xyz.size() / 3), nb = static_cast<long>(edges.size() / 2);
  require_forest(path, nj, edges);
  TgfSkeleton s;
  s.joints.resize(nj, 3);
  for (long j = 0; j < nj; ++j)
    for (int k = 0; k < 3; ++k) s.joints(j, k) = xyz[3 * j + k];
  s.bones.resize(nb, 2);
  for (long b = 0; b < nb; ++b)
    for (int k = 0; k < 2; ++k) s.bones(b, k) = edges[2 * b + k];
  return s;
}

void write_tgf(const std::string& path, const TgfSkeleton& s) {
  if (s.joints.cols() != 3 && s.joints.rows() > 0)
    throw RuntimeFailure("cannot write " + path + ": joints must be #J by 3");
  std::string buf;
  char num[64];
  for (Eigen::Index j = 0; j < s.joints.rows(); ++j) {
    buf += std::to_string(j + 1);
    for (int k = 0; k < 3; ++k) {
      buf += ' ';
      const auto r = std::to_chars(num, num + sizeof(num), s.joints(j, k));
      buf.append(num, r.ptr);
    }
    buf += '\n';
  }
  buf += "#\n";
  for (Eigen::Index b = 0; b < s.bones.rows(); ++b) {
    for (int k = 0; k < 2; ++k)
      if (s.bones(b, k) < 0 || s.bones(b, k) >= s.joints.rows())
        throw RuntimeFailure("cannot write " + path + ": bone " + std::to_string(b) + " names joint " +
                             std::to_string(s.bones(b, k)) + " of " + std::to_string(s.joints.rows()));
    buf += std::to_string(s.bones(b, 0) + 1) + " " + std::to_string(s.bones(b, 1) + 1) + "\n";
  }
  buf += "#\n";  // libigl's writeTGF closes the edge list the same way
  write_text_atomic(path, buf);
}

}  // namespace deform
