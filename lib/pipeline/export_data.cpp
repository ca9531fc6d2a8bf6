#include "pipeline/export_data.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "pipeline/planar_inputs.hpp"
#include "pipeline/skeletal_precompute.hpp"
#include "planar/coordinate_field.hpp"
#include "raster/complex_field_exr.hpp"

namespace deform {

void export_weights(const Job& job, StageCache& cache, const std::string& path) {
  if (job.kind != "skeletal") throw JobError(job.file, "/kind", "weights exist for skeletal jobs only");
  write_dmat(path, skeletal_precompute(job, cache).fields->W);
}

void export_coordinate_function(const Job& job, int function, int resolution, const std::string& path) {
  if (job.kind != "planar") throw JobError(job.file, "/kind", "coordinates exist for planar jobs only");
  const PlanarInputs in = load_planar_inputs(job);
  const int count = in.method->function_count();
  if (function < 0 || function >= count)
    throw JobError(job.file, "", "--function " + std::to_string(function) + ": the job has " + std::to_string(count) +
                                     " " + in.method->function_noun() + " (0.." + std::to_string(count - 1) + ")");
  const auto& z = in.cage.z;
  const double x0 = z.real().minCoeff(), x1 = z.real().maxCoeff(), y0 = z.imag().minCoeff(), y1 = z.imag().maxCoeff();
  const double step = std::max(x1 - x0, y1 - y0) / resolution;
  const int w = std::max(1, static_cast<int>(std::ceil((x1 - x0) / step))), h = std::max(1, static_cast<int>(std::ceil((y1 - y0) / step)));
  const std::complex<double> origin(x0 + 0.5 * step, y0 + 0.5 * step);
  const CoordinateField field = in.method->coordinate_field(function, origin, step, w, h);
  std::vector<std::complex<double>> values(field.value.data(), field.value.data() + field.value.size());
  std::vector<unsigned char> mask(static_cast<size_t>(field.valid.size()));
  for (Eigen::Index i = 0; i < field.valid.size(); ++i) mask[static_cast<size_t>(i)] = field.valid[i] ? 1 : 0;
  write_complex_field_exr(path, w, h, values, mask);
}

}  // namespace deform
