#pragma once
// Harmonic influence fields of the bones (thesis eq. 2.1) and their per-face averages h_k.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "mesh/tri_mesh.hpp"
#include "skinning/laplacian_backend.hpp"
#include "skinning/mesh_components.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Vertex fields w_k and what the caller should know about them.
struct InfluenceFields {
  Eigen::MatrixXd W;                      ///< #V by #B, w_k(v) in [0,1] up to rounding, rows sum to 1
  std::vector<int> bones_without_handle;  ///< bones whose field is zero (report, not an error)
  double min_value = 0, max_value = 0;    ///< range of W: outside [0,1] only when obtuse faces break
                                          ///< the discrete maximum principle
};

/// Harmonic influence field of every bone (thesis eq. 2.1): L w_k = 0 with w_k = 1 on handle H_k and
/// 0 on every other handle. One factorization of the free-free block serves all #B right-hand
/// sides: SimplicialLDLT, or CHOLMOD's supernodal Cholesky from kCholmodFromFreeVertices on (the
/// same system as the Poisson stitcher's, the same crossover).
///
/// @param mesh     rest mesh, #V vertices
/// @param L        #V by #V cotangent Laplacian of `mesh` (cotangent_laplacian)
/// @param handles  #V bone indices, -1 for a free vertex
/// @param bones    #B bone count (a bone without a handle gets a zero field)
/// @param source   name used in error messages (the handles file), may be empty
/// @param backend  which library factors (kBySize: by the number of free vertices; tests force one)
/// @return         fields W, #V by #B, and the bones without a handle
/// @throws InputError if a connected part of the mesh holds no handle vertex, if no vertex is a
///         handle, if a handle names a bone outside [0, bones) or sizes disagree
/// @throws RuntimeFailure if the factorization fails (not positive definite)
InfluenceFields influence_fields(const TriMesh& mesh, const Eigen::SparseMatrix<double>& L,
                                 const Eigen::VectorXi& handles, int bones, const std::string& source = {},
                                 PoissonBackend backend = PoissonBackend::kBySize);

/// Refuse a mesh part without a handle vertex: without Dirichlet data its block of L is singular
/// and its fields are undefined (eq. 2.1). influence_fields runs this check first; a job check can
/// run it before any solve, with the same message.
///
/// @param parts    component_table of the rest mesh, #V vertices
/// @param handles  #V bone indices, -1 for a free vertex
/// @param source   name used in the message (the handles file), may be empty
/// @throws InputError `source: connected component c of the mesh (n vertices, first vertex v) holds
///         no handle vertex: its influence fields are undefined`, for the first such component
/// @throws InternalError if handles does not have #V entries
void require_handle_in_every_component(const ComponentTable& parts, const Eigen::VectorXi& handles,
                                       const std::string& source);

/// Face fields h_k = mean of the 3 vertex values (section 2.3.2), truncated per face (section 2.5).
///
/// @param F       #F by 3 faces
/// @param W       #V by #B vertex fields
/// @param cutoff  keep the largest weights up to this sum, rescale to 1; 1.0 disables (default 0.95)
/// @return        #F rows of (bone, weight), dominant bone first
SparseWeights face_fields(const Eigen::MatrixXi& F, const Eigen::MatrixXd& W, double cutoff = 0.95);

/// Dense face fields h_k before truncation (for tests, export and examples' WPSD weights).
///
/// @param F  #F by 3 faces
/// @param W  #V by #B vertex fields
/// @return   #F by #B
Eigen::MatrixXd face_averages(const Eigen::MatrixXi& F, const Eigen::MatrixXd& W);

/// The root bone the Poisson pins follow: the first bone (by index) that leaves a root joint and
/// owns at least one handle vertex.
///
/// @param bone_parent  #B parent bone, -1 for a root bone
/// @param handles      #V bone indices, -1 for free
/// @return             bone index
/// @throws InputError if no root bone has a handle
int default_root_bone(const Eigen::VectorXi& bone_parent, const Eigen::VectorXi& handles);

/// Vertices of one bone's handle.
///
/// @param handles  #V bone indices, -1 for free
/// @param bone     bone index
/// @return         increasing vertex indices v with handles(v) == bone
std::vector<int> handle_vertices(const Eigen::VectorXi& handles, int bone);

/// Every handle vertex, of any bone: the Dirichlet set of the influence fields (eq. 2.1).
///
/// @param handles  #V bone indices, -1 for free
/// @return         increasing vertex indices v with handles(v) >= 0
std::vector<int> all_handle_vertices(const Eigen::VectorXi& handles);

}  // namespace deform
