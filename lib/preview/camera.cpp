// The preview camera (camera.hpp).
#include "preview/camera.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace deform {

Camera frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int width, int height, const CameraView& view) {
  if (!lo.allFinite() || !hi.allFinite() || (lo.array() > hi.array()).any())
    throw InternalError("frame_box", "a box that is not finite or not ordered");
  if (width < 1 || height < 1 || !(view.zoom > 0) || !std::isfinite(view.zoom) || !(view.margin >= 0 && view.margin <= 0.45) ||
      !std::isfinite(view.azimuth) || !std::isfinite(view.elevation))
    throw InternalError("frame_box", "a picture size or view outside the documented ranges");
  const double kDeg = 3.14159265358979323846 / 180.0;
  const double az = view.azimuth * kDeg, el = view.elevation * kDeg;
  Camera c;
  c.width = width;
  c.height = height;
  // back points from the scene to the viewer; right stays horizontal for every elevation.
  const Eigen::Vector3d back(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  c.right = Eigen::Vector3d(std::cos(az), 0, -std::sin(az));
  c.up = back.cross(c.right);
  c.forward = -back;
  if (view.y_down) {  // picture rows follow +y: flip up, and forward to stay right-handed (seen from -z)
    c.up = -c.up;
    c.forward = -c.forward;
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  c.centre = std::isnan(view.target.x()) ? mid : view.target;
  double ext_x = 0, ext_y = 0;  // half extents of the projected box about its centre
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    ext_x = std::max(ext_x, std::abs((p - mid).dot(c.right)));
    ext_y = std::max(ext_y, std::abs((p - mid).dot(c.up)));
  }
  const double size = (hi - lo).norm();
  const double floor = size > 0 ? 1e-12 * size : 0.5;
  ext_x = std::max(ext_x, floor);
  ext_y = std::max(ext_y, floor);
  const double usable = 1.0 - 2.0 * view.margin;
  c.scale = view.zoom * std::min(usable * width / (2 * ext_x), usable * height / (2 * ext_y));
  return c;
}

bool parse_camera_view(const std::string& text, CameraView& view, std::string& why) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(x)) {
      why = "'" + part + "' is not a finite number";
      return false;
    }
    v.push_back(x);
  }
  if (v.size() != 2 && v.size() != 3 && v.size() != 6) {
    why = "give AZ,EL or AZ,EL,ZOOM or AZ,EL,ZOOM,X,Y,Z (degrees, degrees, factor, the target point)";
    return false;
  }
  if (v.size() >= 3 && !(v[2] > 0)) {
    why = "the zoom must be > 0";
    return false;
  }
  view.azimuth = v[0];
  view.elevation = v[1];
  if (v.size() >= 3) view.zoom = v[2];
  if (v.size() == 6) view.target = Eigen::Vector3d(v[3], v[4], v[5]);
  return true;
}

CameraView broadside_view(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d e = hi - lo;
  CameraView view;
  if (e.z() <= e.x() && e.z() <= e.y()) return view;
  if (e.x() <= e.y()) view.azimuth = 90;
  else view.elevation = 90;
  return view;
}

}  // namespace deform
