#pragma once
// A planar method as one unit (thesis chapters 3 and 4): its job fields, its key type and the key
// interpolation, its checks against the cage, its precompute into cacheable matrices (with its share
// of the cache key) and its per-frame map from a key to coefficients. The planar pipeline maps the
// shape points z by w = K c, with K (m by s) precomputed once and c (s) per frame, and drives every
// method through this interface without knowing which it holds; planar_methods.cpp is the registry
// (one line per method), the way OpenImageIO drives its format plugins by name.
#include <Eigen/Core>
#include <complex>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/blob.hpp"
#include "core/content_hash.hpp"
#include "core/key_interpolation.hpp"
#include "job/job.hpp"
#include "job/json_reader.hpp"
#include "planar/cage.hpp"
#include "planar/coordinate_field.hpp"

namespace deform {

/// When a planar job's keys sit and how the segment leaving each is interpolated: what every unit
/// blends its key values with, through interpolate_keyed (core/key_interpolation.hpp), held before
/// the first key and after the last. Positions (target cages, control targets) and angles (theta,
/// unwrapped: a key of 1080 degrees passes through three full turns) alike.
struct PlanarKeyTimes {
  std::vector<double> frames;           ///< k increasing key frames
  std::vector<KeyInterpolation> modes;  ///< k modes: the key's "interpolation", else the job's
};

/// The fields of a planar job left to its method: the job object with the common fields already
/// taken, and each key object with its "frame" taken. A unit reads its own fields from `top` and the
/// content of key i from `keys[i]`; make_planar_method then refuses every field nobody read.
struct PlanarMethodFields {
  const Job* job = nullptr;
  JsonObject top;
  std::vector<JsonObject> keys;  ///< one per key of job->planar.keys, same order; empty for a job
                                 ///< without "keys" (one frame, frame 1: require_keys)
  PlanarKeyTimes times;          ///< the keys' frames (increasing) and interpolation modes
};

class PlanarMethod {
 public:
  virtual ~PlanarMethod() = default;

  /// Checks that need the loaded (oriented) cage, and preparation of the keys against it: target
  /// cages oriented like the cage, control points inside it, singular vertices in range. Called once,
  /// before any of the functions below.
  /// @param cage  the job's cage, n vertices, counter-clockwise
  /// @throws JobError naming the job file and the field
  virtual void bind(const Cage& cage) = 0;

  /// Whether the method maps without a cage: a job without "cage" then warps its whole image, the
  /// shape a regular grid over it (MLS, which weighs control points only). false (the default): the
  /// job's /cage is required.
  virtual bool needs_cage() const { return true; }

  /// In place of bind for a job without a cage (needs_cage() false): the image's rectangle as the
  /// domain, for the method's checks and its coordinate fields.
  /// @param frame  [0, width] x [0, height] as a counter-clockwise cage of 4 vertices
  /// @throws InternalError for a method that needs a cage (the default)
  virtual void bind_image_frame(const Cage& frame);

  /// Whether a frame's map is no product K c (MLS rigid: non-linear in its targets). The frame then
  /// maps the points by map_directly, and the precompute keeps a K of no columns (coordinate_columns()
  /// 0; `deform export coords` still evaluates coordinates()).
  virtual bool maps_directly() const { return false; }

  /// The frame's map of the points when maps_directly(). Thread-safe.
  /// @param points  m shape points
  /// @param c       the frame's coefficients (coefficients())
  /// @return        m mapped points
  /// @throws InternalError for a method mapped by K c (the default)
  virtual Eigen::VectorXcd map_directly(const Eigen::VectorXcd& points, const Eigen::VectorXcd& c) const;

  /// Columns s of the coordinate matrix K, for its memory estimate before the precompute.
  virtual double coordinate_columns() const = 0;

  /// Peak bytes of the method's own precompute beyond K, the derivative samples and the n-by-s
  /// matrices of coordinate_columns (the chapter-4 boundary least-squares systems, k samples by s
  /// functions, and the boundary-fit matrices a frame keeps), for the memory check before the
  /// precompute (load_planar_inputs). 0 for a method without such systems.
  virtual double precompute_bytes() const { return 0; }

  /// Adds to `key` every parameter the precompute depends on beyond what the pipeline hashes (the
  /// cage, the shape, the precision): the method's name, its parameters, its control points.
  virtual void hash(ContentHash& key) const = 0;

  /// The precompute, cached: whatever the frames need besides K (the method's matrices, the
  /// derivative coordinates of a sample of the points for the |f'| figures).
  /// @param points  m shape points inside the cage or on it
  /// @param cached  receives the method's own matrices (any names but "points", "F", "K")
  virtual void precompute(const Eigen::VectorXcd& points, Blob& cached) const = 0;

  /// K's rows at `points`, after load(): the shape maps to K c. The pipeline evaluates K with it,
  /// whole (then cached), or a block of points at a time when K would pass --max-memory; a row may
  /// depend on its point alone, so that both give the same bytes (tests/pipeline/test_planar_blocks).
  /// Thread-safe.
  /// @param points  b points inside the cage or on it
  /// @return        b by s
  virtual Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const = 0;

  /// Why a cached precompute does not fit this method and job, or "" if it does (a valid checksum says
  /// nothing of sizes: a wrong-sized entry crashed a run, another gave wrong frames). The pipeline has
  /// checked "points" (m by 1), "F" and that "K" has m rows; the unit checks K's columns and its own
  /// matrices (type, shape, finite), so that a misfit is recomputed, never used.
  /// @param cached     the loaded entry
  /// @param points     m, the rows of K
  /// @param k_columns  the columns of K
  virtual std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const = 0;

  /// Take the method's matrices back from the (possibly cached) precompute, before the frames and
  /// before coordinates().
  /// @param cached   what precompute put, possibly read back from the stage cache
  /// @param summary  receives the method's precompute figures for the report (refinement, residual)
  virtual void load(const Blob& cached, nlohmann::json& summary) = 0;

  /// The frame's coefficients: the key value at `frame` (interpolated the method's way), mapped to c.
  /// Thread-safe (frames run in parallel).
  /// @param frame    any frame; keys hold their value before the first and after the last key
  /// @param quality  receives the method's figures of the frame (fit to the target, |g'| range, ...)
  /// @return         s coefficients, finite
  /// @throws JobError for a key the method cannot map (named by its JSON path)
  virtual Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const = 0;

  /// `deform export coords`: how many coordinate functions the method has, and what they stand for
  /// (e.g. "cage vertices", "control points").
  virtual int function_count() const = 0;
  virtual std::string function_noun() const = 0;

  /// Coordinate function j on a grid: point (x, y) = origin + step * (x, y), x < width, y < height.
  /// @return  values, with valid = inside the cage or on it
  virtual CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int width,
                                           int height) const = 0;

  /// `deform export derivative`: whether derivative() gives g' of the frame's map. A method whose
  /// map is no holomorphic function of z, or that does not offer its derivative, keeps false.
  virtual bool offers_derivative() const { return false; }

  /// The derivative g'(z) of the frame's holomorphic map at `points`, after load(); only called
  /// when offers_derivative().
  /// @param points  b points inside the cage (off its vertices, where derivative coordinates are singular)
  /// @param frame   any frame, as coefficients()
  /// @return        b values g'(points)
  virtual Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int frame) const;
};

/// A coordinate function evaluated at the grid points inside the cage (for methods whose functions
/// are no Cauchy-Green combination): point (x, y) = origin + step * (x, y), row-major.
/// @param values  m inside points -> m values of the function
CoordinateField field_on_grid(const Cage& cage, std::complex<double> origin, double step, int width, int height,
                              const std::function<Eigen::VectorXcd(const Eigen::VectorXcd&)>& values);

/// Refuse a job without "keys" for a method whose map needs them (a job without keys is one frame
/// of a map that depends on no key, such as riemann's).
/// @param what  the key the method expects, e.g. `{"frame": F, "cage": [[x, y], ...]}`
/// @throws JobError at /keys
void require_keys(const PlanarMethodFields& fields, const std::string& what);

/// A list of points [[x, y], ...] of a job field.
/// @throws JobError at the field for fewer than `min_count` points or a malformed point
Eigen::VectorXcd read_points(const JsonValue& v, size_t min_count);

}  // namespace deform
