// The exact convex hull of the corner images (CGAL convex_hull_3 over GMP rationals) and
// its facets: coplanar hull triangles merged into one facet with an exact outward plane.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/gmpxx.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/core/error.h"
#include "renderer/oracle/exact_polytope.h"

namespace tpps::oracle {

namespace {
using Kernel = CGAL::Simple_cartesian<mpq_class>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

ExactPoint exact_of(const Point& p) { return {p.x(), p.y(), p.z()}; }
glm::dvec3 double_of(const ExactPoint& p) { return {nearest_double(p.x), nearest_double(p.y), nearest_double(p.z)}; }

ExactPlane plane_through(const ExactPoint& a, const ExactPoint& b, const ExactPoint& c) {
  const mpq_class ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const mpq_class vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  ExactPlane p;
  p.a = uy * vz - uz * vy;
  p.b = uz * vx - ux * vz;
  p.c = ux * vy - uy * vx;
  p.d = -(p.a * a.x + p.b * a.y + p.c * a.z);
  return p;
}

mpq_class value_at(const ExactPlane& p, const ExactPoint& x) { return p.a * x.x + p.b * x.y + p.c * x.z + p.d; }

// Vertex indices of a convex planar polygon, sorted counter-clockwise around `normal`.
void sort_ccw(std::vector<int>& ids, const std::vector<glm::dvec3>& vertices, const glm::dvec3& normal) {
  glm::dvec3 centre(0.0);
  for (int i : ids) centre += vertices[i];
  centre /= static_cast<double>(ids.size());
  const glm::dvec3 e1 = glm::normalize(vertices[ids[0]] - centre);
  const glm::dvec3 e2 = glm::cross(normal, e1);
  auto angle = [&](int i) {
    const glm::dvec3 d = vertices[i] - centre;
    return std::atan2(glm::dot(d, e2), glm::dot(d, e1));
  };
  std::sort(ids.begin(), ids.end(), [&](int a, int b) { return angle(a) < angle(b); });
}
}  // namespace

double nearest_double(const mpq_class& q) {
  const double d = q.get_d();  // truncated toward zero
  if (!std::isfinite(d) || mpq_class(d) == q) return d;
  const double away = std::nextafter(d, q > 0 ? INFINITY : -INFINITY);
  const mpq_class e1 = abs(q - mpq_class(d));
  const mpq_class e2 = abs(q - mpq_class(away));
  return e2 <= e1 ? away : d;
}

ExactPolytope exact_hull(const std::vector<ExactPoint>& input, const std::string& path) {
  std::vector<Point> points;
  for (const ExactPoint& p : input) points.emplace_back(p.x, p.y, p.z);
  bool solid = false;
  for (std::size_t i = 1; i < points.size() && !solid; ++i)
    for (std::size_t j = i + 1; j < points.size() && !solid; ++j)
      for (std::size_t k = j + 1; k < points.size() && !solid; ++k)
        solid = !CGAL::coplanar(points[0], points[i], points[j], points[k]);
  if (!solid)
    throw UserError(path, "exact needs a convex faceted solid: the images of the parameter cube's "
                          "corners are coplanar (a flat solid)", "not_renderable");

  Mesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  ExactPolytope out;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    out.vertices.push_back(exact_of(mesh.point(v)));
    out.shape.vertices.push_back(double_of(out.vertices.back()));
  }
  // Merge coplanar triangles: a triangle joins the first facet whose plane holds its corners.
  std::vector<int> facet_of_face(mesh.number_of_faces(), -1);
  for (Mesh::Face_index f : mesh.faces()) {
    std::vector<int> ids;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) ids.push_back(static_cast<int>(v));
    int found = -1;
    for (std::size_t i = 0; i < out.planes.size() && found < 0; ++i)
      if (std::all_of(ids.begin(), ids.end(), [&](int id) { return value_at(out.planes[i], out.vertices[id]) == 0; }))
        found = static_cast<int>(i);
    if (found < 0) {
      ExactPlane plane = plane_through(out.vertices[ids[0]], out.vertices[ids[1]], out.vertices[ids[2]]);
      for (const ExactPoint& p : out.vertices)  // orient outward: every vertex on the <= 0 side
        if (int s = sgn(value_at(plane, p)); s != 0) {
          if (s > 0) plane = {-plane.a, -plane.b, -plane.c, -plane.d};
          break;
        }
      found = static_cast<int>(out.planes.size());
      out.planes.push_back(plane);
    }
    facet_of_face[static_cast<std::size_t>(f)] = found;
  }
  for (const ExactPlane& plane : out.planes) {
    PolytopeFacet facet;
    const glm::dvec3 n(plane.a.get_d(), plane.b.get_d(), plane.c.get_d());
    const double length = glm::length(n);
    facet.normal = n / length;
    facet.offset = plane.d.get_d() / length;
    for (std::size_t i = 0; i < out.vertices.size(); ++i)
      if (value_at(plane, out.vertices[i]) == 0) facet.vertices.push_back(static_cast<int>(i));
    sort_ccw(facet.vertices, out.shape.vertices, facet.normal);
    out.shape.facets.push_back(std::move(facet));
  }
  for (Mesh::Edge_index e : mesh.edges()) {
    const Mesh::Halfedge_index h = mesh.halfedge(e);
    const int f1 = facet_of_face[static_cast<std::size_t>(mesh.face(h))];
    const int f2 = facet_of_face[static_cast<std::size_t>(mesh.face(mesh.opposite(h)))];
    if (f1 != f2)
      out.shape.edges.emplace_back(static_cast<int>(mesh.source(h)), static_cast<int>(mesh.target(h)));
  }
  double scale = 0.0, diameter = 0.0;
  for (const glm::dvec3& v : out.shape.vertices) {
    scale = std::max({scale, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    for (const glm::dvec3& w : out.shape.vertices) diameter = std::max(diameter, glm::length(v - w));
  }
  out.shape.scale = scale;
  out.shape.diameter = diameter;
  return out;
}

}  // namespace tpps::oracle
