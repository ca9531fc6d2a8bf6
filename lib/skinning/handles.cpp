#include "skinning/handles.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

Eigen::VectorXi handles_from_values(const Eigen::MatrixXd& values, int vertices, int bones,
                                    const std::string& source) {
  if (values.size() != vertices || (values.rows() != 1 && values.cols() != 1))
    throw InputError(source, "has " + std::to_string(values.rows()) + " by " + std::to_string(values.cols()) +
                                 " values; the mesh has " + std::to_string(vertices) + " vertices (one value each)");
  Eigen::VectorXi h(vertices);
  for (int i = 0; i < vertices; ++i) {
    const double v = values(values.rows() == 1 ? 0 : i, values.rows() == 1 ? i : 0);
    if (!std::isfinite(v) || v != std::round(v))
      throw InputError(source, "vertex " + std::to_string(i) + " has handle value " + std::to_string(v) +
                                   ", not a bone index");
    if (v < -1 || v >= bones)
      throw InputError(source, "vertex " + std::to_string(i) + " names bone " + std::to_string(static_cast<long>(v)) +
                                   "; the skeleton has bones 0.." + std::to_string(bones - 1) + " (-1 = free)");
    h(i) = static_cast<int>(v);
  }
  return h;
}

Eigen::VectorXi handles_from_selectors(const Eigen::MatrixXd& V, const std::vector<HandleSelector>& selectors,
                                       int bones, const std::string& source) {
  Eigen::VectorXi h = Eigen::VectorXi::Constant(V.rows(), -1);
  for (size_t s = 0; s < selectors.size(); ++s) {
    const HandleSelector& sel = selectors[s];
    const std::string name = "handle selector " + std::to_string(s);
    if (sel.bone < 0 || sel.bone >= bones)
      throw InputError(source, name + " names bone " + std::to_string(sel.bone) + "; the skeleton has bones 0.." +
                                   std::to_string(bones - 1));
    if (sel.shape == HandleSelector::Shape::kSphere && !(sel.radius > 0))
      throw InputError(source, name + " has radius " + std::to_string(sel.radius) + "; it must be positive");
    if (sel.shape == HandleSelector::Shape::kBox && !(sel.min.array() < sel.max.array()).all())
      throw InputError(source, name + " is an empty box: min must be below max in x, y and z");
    long caught = 0;
    for (long i = 0; i < V.rows(); ++i) {
      const Eigen::Vector3d p = V.row(i).transpose();
      const bool inside = sel.shape == HandleSelector::Shape::kSphere
                              ? (p - sel.centre).squaredNorm() <= sel.radius * sel.radius
                              : (p.array() >= sel.min.array()).all() && (p.array() <= sel.max.array()).all();
      if (!inside) continue;
      if (h(i) >= 0 && h(i) != sel.bone)
        throw InputError(source, name + " (bone " + std::to_string(sel.bone) + ") overlaps the handle of bone " +
                                     std::to_string(h(i)) + " at vertex " + std::to_string(i) +
                                     ": handles must be disjoint");
      h(i) = sel.bone;
      ++caught;
    }
    if (caught == 0) throw InputError(source, name + " (bone " + std::to_string(sel.bone) + ") selects no vertex");
  }
  return h;
}

}  // namespace deform
