#pragma once
// Wavefront OBJ reading, limited to what a payload needs: vertices and faces.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/shapes.h"

namespace cot {

// The largest mesh file read: about a million triangles (docs/scenario-format.md).
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{64} << 20;  // 64 MiB

// Reads `v` and `f` records (faces of any size are fan-triangulated; `v/vt/vn`
// and negative indices are understood); normals, texture coordinates, groups
// and materials are ignored.
// @throws std::runtime_error naming the file and line of anything malformed,
// and for a file that is not a regular file of at most kMaxMeshFileBytes.
TriangleMesh read_obj(const std::filesystem::path& file);

// Why `mesh` does not bound a solid: an edge not shared by exactly two faces
// or faces that disagree on orientation; nullopt for a closed, consistently
// oriented surface.
std::optional<std::string> closed_surface_problem(const TriangleMesh& mesh);

// Why the separate pieces of `mesh` (a closed, consistently oriented surface
// facing outward as a whole) do not bound one solid of uniform density: a
// piece wound inward that lies inside no other piece (negative mass), a piece
// inside another wound the same way or pieces whose surfaces cross (volume
// counted twice); nullopt when every point is inside the solid once or not
// at all. A piece wound inward inside an outward one is a cavity, and fine.
std::optional<std::string> pieces_problem(const TriangleMesh& mesh);

// The indices of the triangles of `mesh` (a surface that pieces_problem
// accepts) that face the space around the solid: those of the pieces inside
// no other piece. A cavity's walls, and pieces inside a cavity, are left out.
std::vector<int> outer_triangles(const TriangleMesh& mesh);

// The winding number of `mesh` around `point`: the solid angle its faces
// subtend over 4π; 1 inside a closed, outward-oriented surface, 0 outside.
double winding_number(const TriangleMesh& mesh, const Vec3& point);

// Reverses every face, turning an inward-oriented surface outward.
void flip_orientation(TriangleMesh* mesh);

}  // namespace cot
