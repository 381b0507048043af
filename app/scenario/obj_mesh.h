#pragma once
// Wavefront OBJ reading, limited to what a payload needs: vertices and faces.

#include <filesystem>
#include <optional>
#include <string>

#include "app/scenario/shapes.h"

namespace cot {

// Reads `v` and `f` records (faces of any size are fan-triangulated; `v/vt/vn`
// and negative indices are understood); normals, texture coordinates, groups
// and materials are ignored.
// @throws std::runtime_error naming the file and line of anything malformed.
TriangleMesh read_obj(const std::filesystem::path& file);

// Why `mesh` does not bound a solid: an edge not shared by exactly two faces
// or faces that disagree on orientation; nullopt for a closed, consistently
// oriented surface.
std::optional<std::string> closed_surface_problem(const TriangleMesh& mesh);

// Reverses every face, turning an inward-oriented surface outward.
void flip_orientation(TriangleMesh* mesh);

}  // namespace cot
