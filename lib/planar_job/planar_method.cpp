// The helpers the planar method units share (planar_method.hpp).
#include "planar_job/planar_method.hpp"

#include "core/error.hpp"

namespace deform {

void PlanarMethod::bind_image_frame(const Cage&) {
  throw InternalError("PlanarMethod::bind_image_frame", "the method needs a cage (needs_cage() is true)");
}

Eigen::VectorXcd PlanarMethod::map_directly(const Eigen::VectorXcd&, const Eigen::VectorXcd&) const {
  throw InternalError("PlanarMethod::map_directly", "the method is mapped by K c (maps_directly() is false)");
}

CoordinateField field_on_grid(const Cage& cage, std::complex<double> origin, double step, int width, int height,
                              const std::function<Eigen::VectorXcd(const Eigen::VectorXcd&)>& values) {
  CoordinateField field;
  field.width = width;
  field.height = height;
  Eigen::VectorXcd grid(static_cast<Eigen::Index>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      grid[static_cast<Eigen::Index>(y) * width + x] = origin + step * std::complex<double>(x, y);
  field.valid = inside_cage(cage, grid);
  field.value = Eigen::VectorXcd::Zero(grid.size());
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < grid.size(); ++i)
    if (field.valid[i]) idx.push_back(i);
  Eigen::VectorXcd pts(static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) pts[static_cast<Eigen::Index>(i)] = grid[idx[i]];
  const Eigen::VectorXcd v = values(pts);
  for (size_t i = 0; i < idx.size(); ++i) field.value[idx[i]] = v[static_cast<Eigen::Index>(i)];
  return field;
}

Eigen::VectorXcd PlanarMethod::derivative(const Eigen::VectorXcd&, int) const {
  throw InternalError("PlanarMethod::derivative", "the method offers no derivative (offers_derivative() is false)");
}

void require_keys(const PlanarMethodFields& fields, const std::string& what) {
  if (fields.top.has("keys")) return;
  throw JobError(fields.job->file, fields.top.value().path() + "/keys",
                 "required field is missing: the " + fields.job->planar.method + " method's frames are its keys, " + what);
}

Eigen::VectorXcd read_points(const JsonValue& v, size_t min_count) {
  const auto e = v.elements();
  if (e.size() < min_count)
    v.fail("expected at least " + std::to_string(min_count) + " points [x, y], found " + std::to_string(e.size()));
  Eigen::VectorXcd z(static_cast<Eigen::Index>(e.size()));
  for (size_t i = 0; i < e.size(); ++i) {
    const auto xy = e[i].as_numbers(2);
    z[static_cast<Eigen::Index>(i)] = {xy[0], xy[1]};
  }
  return z;
}

}  // namespace deform
