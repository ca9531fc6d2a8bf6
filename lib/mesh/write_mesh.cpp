#include "mesh/write_mesh.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.hpp"
#include "mesh/obj_writer.hpp"

namespace deform {

void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd* UV) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") write_obj(path, V, F, UV);
  else if (ext == ".ply") write_ply(path, V, F);
  else throw RuntimeFailure(path + ": meshes are written as .obj or .ply, not '" + ext + "'");
}

}  // namespace deform
