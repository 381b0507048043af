#include "app/scenario/obj_mesh.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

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

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& file) {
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

void flip_orientation(TriangleMesh* mesh) {
  for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

}  // namespace cot
