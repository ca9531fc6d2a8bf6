#include "mesh/write_mesh.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.hpp"
#include "mesh/obj_writer.hpp"
#include "mesh/vertex_normals.hpp"

namespace deform {

void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd* UV,
                bool normals) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj" && normals) {
    // Computed only from shapes and indices write_obj accepts (it refuses the others, naming them).
    const bool ok = V.cols() == 3 && F.cols() == 3 && V.allFinite() &&
                    (F.size() == 0 || (F.minCoeff() >= 0 && F.maxCoeff() < V.rows()));
    const Eigen::MatrixXd N = ok ? vertex_normals(V, F) : Eigen::MatrixXd::Constant(V.rows(), 3, 0.0);
    write_obj(path, V, F, UV, &N);
  } else if (ext == ".obj") write_obj(path, V, F, UV);
  else if (ext == ".ply") write_ply(path, V, F);
  else throw RuntimeFailure(path + ": meshes are written as .obj or .ply, not '" + ext + "'");
}

}  // namespace deform
