#include "pipeline/export_data.hpp"

#include <complex>
#include <vector>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "pipeline/planar_inputs.hpp"
#include "pipeline/skeletal_precompute.hpp"
#include "planar/coordinate_field.hpp"
#include "planar/mls.hpp"
#include "planar/p2p.hpp"
#include "planar/szego.hpp"
#include "raster/complex_field_exr.hpp"

namespace deform {

void export_weights(const Job& job, StageCache& cache, const std::string& path) {
  if (job.kind != "skeletal") throw JobError(job.file, "/kind", "weights exist for skeletal jobs only");
  write_dmat(path, skeletal_precompute(job, cache).fields.W);
}

void export_coordinate_function(const Job& job, int function, int resolution, const std::string& path) {
  if (job.kind != "planar") throw JobError(job.file, "/kind", "coordinates exist for planar jobs only");
  const PlanarJob& p = job.planar;
  const PlanarInputs in = load_planar_inputs(job);
  const bool by_controls = p.method == "p2p" || p.method == "mls";
  const int count = static_cast<int>(by_controls ? in.controls.size() : in.cage.z.size());
  if (function < 0 || function >= count)
    throw JobError(job.file, "", "--function " + std::to_string(function) + ": the job has " + std::to_string(count) +
                                     (by_controls ? " control points" : " cage vertices") + " (0.." +
                                     std::to_string(count - 1) + ")");
  const auto& z = in.cage.z;
  const double x0 = z.real().minCoeff(), x1 = z.real().maxCoeff(), y0 = z.imag().minCoeff(), y1 = z.imag().maxCoeff();
  const double step = std::max(x1 - x0, y1 - y0) / resolution;
  const int w = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step))), h = std::max(1, static_cast<int>(std::ceil((y1 - y0) / step)));
  const std::complex<double> origin(x0 + 0.5 * step, y0 + 0.5 * step);
  CoordinateField field;
  if (p.method == "mls") {  // MLS is no Cauchy-type coordinate: evaluate it on the inside points
    Eigen::VectorXcd grid(static_cast<Eigen::Index>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) grid[static_cast<Eigen::Index>(y) * w + x] = origin + step * std::complex<double>(x, y);
    field.width = w;
    field.height = h;
    field.valid = inside_cage(in.cage, grid);
    field.value = Eigen::VectorXcd::Zero(grid.size());
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < grid.size(); ++i)
      if (field.valid[i]) idx.push_back(i);
    Eigen::VectorXcd pts(static_cast<Eigen::Index>(idx.size()));
    for (size_t i = 0; i < idx.size(); ++i) pts[static_cast<Eigen::Index>(i)] = grid[idx[i]];
    const Eigen::VectorXcd col = mls_coordinates(in.controls, pts, p.alpha).col(function);
    for (size_t i = 0; i < idx.size(); ++i) field.value[idx[i]] = col[static_cast<Eigen::Index>(i)];
  } else {
    Eigen::MatrixXcd combine;  // Cauchy-Green itself, Szegő's M, or the P2P matrix N
    if (p.method == "szego") combine = szego_matrix(in.cage, p.szego_samples);
    if (p.method == "p2p") combine = p2p_matrix(in.cage, in.controls, p.lambda);
    field = coordinate_field(in.cage, combine, function, origin, step, w, h);
  }
  std::vector<std::complex<double>> values(field.value.data(), field.value.data() + field.value.size());
  std::vector<unsigned char> mask(static_cast<size_t>(field.valid.size()));
  for (Eigen::Index i = 0; i < field.valid.size(); ++i) mask[static_cast<size_t>(i)] = field.valid[i] ? 1 : 0;
  write_complex_field_exr(path, w, h, values, mask);
}

}  // namespace deform
