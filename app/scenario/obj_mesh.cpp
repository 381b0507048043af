#include "app/scenario/obj_mesh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "app/common/input_file.h"
#include "app/common/number_text.h"

namespace cot {

namespace {

// Resolves one face corner ("7", "7/2", "7//3", "-1/2/3") to a 0-based index.
int corner_index(const std::string& token, int vertex_count) {
  const std::string head = token.substr(0, token.find('/'));
  const auto parsed = parse_long(head);
  if (!parsed) throw std::runtime_error("bad face corner '" + token + "'");
  const long index = *parsed;
  const long resolved = index < 0 ? vertex_count + index : index - 1;
  if (index == 0 || resolved < 0 || resolved >= vertex_count)
    throw std::runtime_error("face corner '" + token + "' refers to a vertex that does not exist (" +
                             std::to_string(vertex_count) + " so far)");
  return static_cast<int>(resolved);
}

// One edge-connected piece of a mesh.
struct Piece {
  std::vector<int> triangles;
  double signed_volume = 0.0;  // > 0 when wound outward
  Eigen::AlignedBox3d bounds;
  int first_vertex = 0;  // lowest 0-based vertex index, for messages
};

std::vector<Piece> pieces_of(const TriangleMesh& mesh) {
  // Union-find over triangles that share an edge.
  std::vector<int> parent(mesh.triangles.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::map<std::pair<int, int>, int> edge_owner;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto edge = std::minmax(t[k], t[(k + 1) % 3]);
      const auto [it, inserted] = edge_owner.emplace(edge, static_cast<int>(i));
      if (!inserted) parent[root(static_cast<int>(i))] = root(it->second);
    }
  }
  // Pieces in the order of their first face in the file.
  std::vector<Piece> pieces;
  std::map<int, std::size_t> piece_of_root;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const auto [it, is_new] = piece_of_root.emplace(root(static_cast<int>(i)), pieces.size());
    if (is_new) pieces.push_back({{}, 0.0, {}, t[0]});
    Piece& piece = pieces[it->second];
    piece.triangles.push_back(static_cast<int>(i));
    piece.first_vertex = std::min({piece.first_vertex, t[0], t[1], t[2]});
    Mat3 A;
    for (int k = 0; k < 3; ++k) {
      A.col(k) = mesh.vertices[t[k]];
      piece.bounds.extend(mesh.vertices[t[k]]);
    }
    piece.signed_volume += A.determinant() / 6.0;
  }
  return pieces;
}

// Whether segment a-b passes through the inside of triangle (p, q, r), by
// Möller-Trumbore. Touching (an end on the triangle, or the segment in its
// plane) does not count: touching pieces share no volume.
bool segment_crosses_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 d = b - a, e1 = q - p, e2 = r - p;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = d.norm() * e1.norm() * e2.norm();
  if (std::abs(det) <= 1e-12 * scale) return false;
  const Vec3 s = a - p;
  const double u = s.dot(h) / det;
  const Vec3 w = s.cross(e1);
  const double v = d.dot(w) / det;
  const double t = e2.dot(w) / det;
  constexpr double kEnd = 1e-9;
  return u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > kEnd && t < 1.0 - kEnd;
}

// Whether an edge of `a` passes through a face of `b`. Faces of `b` are
// sorted by their lowest x so each edge meets only those near it in x.
bool edges_cross_faces(const TriangleMesh& mesh, const Piece& a, const Piece& b) {
  struct Face {
    double x_min, x_max;
    int triangle;
  };
  std::vector<Face> faces;
  double widest = 0.0;
  for (int i : b.triangles) {
    const auto& t = mesh.triangles[i];
    const double lo = std::min({mesh.vertices[t[0]].x(), mesh.vertices[t[1]].x(), mesh.vertices[t[2]].x()});
    const double hi = std::max({mesh.vertices[t[0]].x(), mesh.vertices[t[1]].x(), mesh.vertices[t[2]].x()});
    faces.push_back({lo, hi, i});
    widest = std::max(widest, hi - lo);
  }
  std::sort(faces.begin(), faces.end(), [](const Face& f, const Face& g) { return f.x_min < g.x_min; });
  for (int i : a.triangles) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const Vec3& from = mesh.vertices[t[k]];
      const Vec3& to = mesh.vertices[t[(k + 1) % 3]];
      const double lo = std::min(from.x(), to.x()), hi = std::max(from.x(), to.x());
      auto it = std::lower_bound(faces.begin(), faces.end(), lo - widest,
                                 [](const Face& f, double x) { return f.x_min < x; });
      for (; it != faces.end() && it->x_min <= hi; ++it) {
        if (it->x_max < lo) continue;
        const auto& f = mesh.triangles[it->triangle];
        if (segment_crosses_triangle(from, to, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]))
          return true;
      }
    }
  }
  return false;
}

// The signed solid angle triangle `t` subtends at `point` (Van Oosterom and
// Strackee), positive where the point sees its counter-clockwise side.
double solid_angle(const TriangleMesh& mesh, const std::array<int, 3>& t, const Vec3& point) {
  const Vec3 a = mesh.vertices[t[0]] - point, b = mesh.vertices[t[1]] - point, c = mesh.vertices[t[2]] - point;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

// The winding number of `piece` around `point`: ±1 inside, 0 outside.
double winding_number(const TriangleMesh& mesh, const Piece& piece, const Vec3& point) {
  if (!piece.bounds.contains(point)) return 0.0;
  double sum = 0.0;
  for (int i : piece.triangles) sum += solid_angle(mesh, mesh.triangles[i], point);
  return sum / (4.0 * M_PI);
}

std::string piece_name(const Piece& piece) { return "the piece with vertex " + std::to_string(piece.first_vertex + 1); }

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& file) {
  if (const auto problem = input_file_problem(file, kMaxMeshFileBytes))
    throw std::runtime_error(file.string() + ": " + *problem);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open mesh file");
  TriangleMesh mesh;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string tag;
    if (!(fields >> tag)) continue;
    try {
      if (tag == "v") {
        Vec3 v;
        if (!(fields >> v.x() >> v.y() >> v.z()) || !v.allFinite())
          throw std::runtime_error("a vertex needs three finite numbers");
        mesh.vertices.push_back(v);
      } else if (tag == "f") {
        std::vector<int> corners;
        for (std::string token; fields >> token;)
          corners.push_back(corner_index(token, static_cast<int>(mesh.vertices.size())));
        if (corners.size() < 3) throw std::runtime_error("a face needs at least three corners");
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
          mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
      }
      // vt, vn, o, g, s, usemtl, mtllib, l, p: nothing a solid payload needs.
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(line_number) + ": " + e.what());
    }
  }
  if (mesh.triangles.empty()) throw std::runtime_error(file.string() + ": mesh has no faces");
  return mesh;
}

std::optional<std::string> closed_surface_problem(const TriangleMesh& mesh) {
  // For a closed, consistently oriented surface every directed edge a→b
  // appears exactly once, and so does its twin b→a.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) return "a face has a repeated vertex (" + std::to_string(a + 1) + ")";
      ++directed[{a, b}];
    }
  }
  for (const auto& [edge, count] : directed) {
    const std::string name = std::to_string(edge.first + 1) + "-" + std::to_string(edge.second + 1);
    if (count > 1)
      return "edge " + name + " is used twice in the same direction (inconsistent orientation or non-manifold)";
    if (!directed.count({edge.second, edge.first}))
      return "edge " + name + " borders only one face (the surface has a hole)";
  }
  return std::nullopt;
}

std::optional<std::string> pieces_problem(const TriangleMesh& mesh) {
  const std::vector<Piece> pieces = pieces_of(mesh);
  if (pieces.size() == 1) return std::nullopt;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) {
      if (!pieces[i].bounds.intersects(pieces[j].bounds)) continue;
      if (edges_cross_faces(mesh, pieces[i], pieces[j]) || edges_cross_faces(mesh, pieces[j], pieces[i]))
        return piece_name(pieces[i]) + " and " + piece_name(pieces[j]) +
               " cross each other: overlapping pieces would count their shared volume twice";
    }
  }
  // The surfaces do not cross, so each piece lies wholly inside or outside
  // every other; `enclosing` is the winding number of the others around it.
  // Just outside a piece the solid's winding number is `enclosing`, just
  // inside it `enclosing` ± 1: both must be 0 or 1.
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& piece = pieces[i];
    std::optional<long> enclosing;
    // A vertex that lies on another piece's surface gives a fraction: try the next.
    for (int t : piece.triangles) {
      const Vec3& point = mesh.vertices[mesh.triangles[t][0]];
      double w = 0.0;
      for (std::size_t j = 0; j < pieces.size(); ++j)
        if (j != i) w += winding_number(mesh, pieces[j], point);
      if (std::abs(w - std::round(w)) < 0.1) {
        enclosing = std::lround(w);
        break;
      }
    }
    if (!enclosing) return piece_name(piece) + " lies on the surface of another piece";
    const bool outward = piece.signed_volume > 0.0;
    if (*enclosing == 0 && !outward)
      return piece_name(piece) +
             " is wound inward but lies inside no other piece: its volume would count as negative mass "
             "(wind every separate piece outward)";
    if (*enclosing == 1 && outward)
      return piece_name(piece) +
             " lies inside another piece and is wound the same way: overlapping pieces would count their shared "
             "volume twice (a cavity must be wound inward)";
    if (*enclosing != 0 && *enclosing != 1)
      return piece_name(piece) + " is enclosed by pieces wound inconsistently (winding number " +
             std::to_string(*enclosing) + ")";
  }
  return std::nullopt;
}

std::vector<int> outer_triangles(const TriangleMesh& mesh) {
  const std::vector<Piece> pieces = pieces_of(mesh);
  std::vector<int> outer;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    // Pieces do not cross (pieces_problem), so one vertex tells whether a
    // piece lies inside another: the other's winding number is ±1 there.
    const Vec3& point = mesh.vertices[mesh.triangles[pieces[i].triangles.front()][0]];
    bool enclosed = false;
    for (std::size_t j = 0; j < pieces.size() && !enclosed; ++j)
      enclosed = j != i && std::abs(winding_number(mesh, pieces[j], point)) > 0.5;
    if (!enclosed) outer.insert(outer.end(), pieces[i].triangles.begin(), pieces[i].triangles.end());
  }
  std::sort(outer.begin(), outer.end());
  return outer;
}

double winding_number(const TriangleMesh& mesh, const Vec3& point) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) sum += solid_angle(mesh, t, point);
  return sum / (4.0 * M_PI);
}

void flip_orientation(TriangleMesh* mesh) {
  for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

}  // namespace cot
