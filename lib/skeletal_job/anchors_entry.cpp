// The anchors stage's cache entry (anchors_entry.hpp).
#include "skeletal_job/anchors_entry.hpp"

#include "skinning/example_encoding.hpp"

namespace deform {

Blob anchors_to_blob(const ContextAnchors& a) {
  Blob b;
  const int A = static_cast<int>(a.faces.size());
  Eigen::MatrixXi faces(A, 2);
  Eigen::MatrixXd err(A, 1);
  for (int i = 0; i < A; ++i) faces(i, 0) = a.faces[i], faces(i, 1) = a.kind[i], err(i, 0) = a.error[i];
  b.put("faces", faces);
  b.put("error", err);
  b.put("poses", a.poses);
  b.put("values", a.values);
  b.put("basis_offset", Eigen::MatrixXi(Eigen::Map<const Eigen::VectorXi>(a.bases.offset.data(), a.bases.offset.size())));
  b.put("basis_index", Eigen::MatrixXi(Eigen::Map<const Eigen::VectorXi>(a.bases.bone.data(), a.bases.bone.size())));
  b.put("basis_weight", Eigen::MatrixXd(Eigen::Map<const Eigen::VectorXd>(a.bases.weight.data(), a.bases.weight.size())));
  Eigen::MatrixXd stats(1, 6);
  stats << a.rotation_error, a.skew_error, a.rounds, a.field_error, a.stored_field_error, a.tolerance_met ? 1 : 0;
  b.put("stats", stats);
  return b;
}

std::string anchors_mismatch(const Blob& b, int faces, int examples, int bones) {
  for (const char* n : {"faces", "basis_offset", "basis_index"})
    if (std::string m = b.mismatch<Eigen::MatrixXi>(n, -1, -1); !m.empty()) return m;
  const int64_t A = b.rows("faces");
  if (A < 1 || A > faces) return "faces: " + std::to_string(A) + " anchors for " + std::to_string(faces) + " faces";
  if (std::string m = b.mismatch<Eigen::MatrixXi>("faces", A, 2); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("error", A, 1); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("poses", examples, 3 * bones); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("values", examples * A, kEncodedColumns); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("stats", 1, 6); !m.empty()) return m;
  const Eigen::MatrixXi f = b.get_i("faces");
  for (Eigen::Index i = 0; i < A; ++i)
    if (f(i, 0) < 0 || f(i, 0) >= faces || (f(i, 1) != 's' && f(i, 1) != 'r' && f(i, 1) != 'k'))
      return "faces: row " + std::to_string(i) + " is not a face index and kind";
  const Eigen::MatrixXi off = b.get_i("basis_offset"), idx = b.get_i("basis_index");
  const int64_t n = idx.size();
  if (std::string m = b.mismatch<Eigen::MatrixXd>("basis_weight", n, 1); !m.empty()) return m;
  if (off.size() != faces + 1) return "basis_offset: " + std::to_string(off.size()) + " entries, expected " + std::to_string(faces + 1);
  if (off(0) != 0 || off(off.size() - 1) != n) return "basis_offset: does not span basis_index";
  for (Eigen::Index i = 1; i < off.size(); ++i)
    if (off(i) < off(i - 1)) return "basis_offset: decreasing at face " + std::to_string(i - 1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (idx(i) < 0 || idx(i) >= A) return "basis_index: entry " + std::to_string(i) + " is not an anchor";
  return "";
}

ContextAnchors anchors_from_blob(const Blob& b) {
  ContextAnchors a;
  const Eigen::MatrixXi faces = b.get_i("faces");
  const Eigen::MatrixXd err = b.get_d("error");
  for (Eigen::Index i = 0; i < faces.rows(); ++i) {
    a.faces.push_back(faces(i, 0));
    a.kind.push_back(static_cast<char>(faces(i, 1)));
    a.error.push_back(err(i, 0));
  }
  a.poses = b.get_d("poses");
  a.examples = static_cast<int>(a.poses.rows());
  a.values = b.get_d("values");
  const Eigen::MatrixXi off = b.get_i("basis_offset"), idx = b.get_i("basis_index");
  const Eigen::MatrixXd w = b.get_d("basis_weight");
  a.bases.offset.assign(off.data(), off.data() + off.size());
  a.bases.bone.assign(idx.data(), idx.data() + idx.size());
  a.bases.weight.assign(w.data(), w.data() + w.size());
  const Eigen::MatrixXd stats = b.get_d("stats");
  a.rotation_error = stats(0, 0);
  a.skew_error = stats(0, 1);
  a.rounds = static_cast<int>(stats(0, 2));
  a.field_error = stats(0, 3);
  a.stored_field_error = stats(0, 4);
  a.tolerance_met = stats(0, 5) != 0;
  return a;
}

}  // namespace deform
