#include "renderer/geometry/camera.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/geometry/solid_checks.h"

namespace tpps {

namespace {
// A right vector for `forward`; when forward is parallel to up, another axis stands in.
glm::dvec3 right_of(const glm::dvec3& forward, glm::dvec3 up) {
  glm::dvec3 r = glm::cross(forward, up);
  if (glm::length(r) < 1e-9 * glm::length(up)) {
    up = std::abs(forward.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
    r = glm::cross(forward, up);
  }
  return glm::normalize(r);
}
}  // namespace

ResolvedCamera resolve_camera(const Scene& scene, const std::vector<Bounds>& solid_bounds) {
  const CameraRequest& req = scene.camera;
  ResolvedCamera cam;
  cam.width = scene.image.width;
  cam.height = scene.image.height;
  cam.projection = req.projection;

  glm::dvec3 centroid(0.0);
  double max_coordinate = 0.0;
  std::size_t count = 0;
  for (const Solid& s : scene.solids)
    for (const glm::dvec3& p : s.points) {
      centroid += p;
      ++count;
      max_coordinate = std::max({max_coordinate, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    }
  centroid /= static_cast<double>(count);
  cam.target = req.target.value_or(centroid);

  if (req.has_eye) {
    cam.eye = req.eye;
  } else {
    double r = req.radius.value_or(2.0 * max_coordinate);
    cam.eye = cam.target + r * glm::dvec3(std::sin(req.theta) * std::sin(req.phi), std::cos(req.phi),
                                          std::cos(req.theta) * std::sin(req.phi));
  }
  glm::dvec3 view = cam.target - cam.eye;
  cam.forward = glm::length(view) > 0.0 ? glm::normalize(view) : glm::dvec3(0, 0, -1);
  cam.right = right_of(cam.forward, req.has_eye ? req.up : glm::dvec3(0, 1, 0));
  cam.up = glm::normalize(glm::cross(cam.right, cam.forward));

  const double aspect = static_cast<double>(cam.width) / cam.height;
  double half_h = std::tan(req.fov_y_deg * M_PI / 360.0);
  double far_needed = 0.0;
  double radius_needed = 0.0;
  for (const Bounds& b : solid_bounds) {
    for (const glm::dvec3& corner : b.corners()) {
      far_needed = std::max(far_needed, glm::length(corner - cam.eye));
      radius_needed = std::max(radius_needed, glm::length(corner - cam.target));
    }
  }
  if (cam.projection == Projection::Orthographic)
    half_h = 0.5 * req.ortho_height.value_or(2.2 * radius_needed);
  cam.extent_x = half_h * aspect;
  cam.extent_y = half_h;
  // Perspective rays are longer than the view axis by at most the corner factor.
  cam.far = req.far.value_or(far_needed * 1.01);  // relative only: an absolute term would swamp tiny scenes
  return cam;
}

Segment pixel_segment(const ResolvedCamera& cam, int x, int y, double dx, double dy) {
  const double sx = (2.0 * (x + dx) / cam.width - 1.0) * cam.extent_x;
  const double sy = (1.0 - 2.0 * (y + dy) / cam.height) * cam.extent_y;
  Segment s;
  if (cam.projection == Projection::Orthographic) {
    s.p = cam.eye + sx * cam.right + sy * cam.up;
    s.q = s.p + cam.forward * cam.far;
  } else {
    s.p = cam.eye;
    s.q = cam.eye + glm::normalize(cam.forward + sx * cam.right + sy * cam.up) * cam.far;
  }
  return s;
}

}  // namespace tpps
