#pragma once
// The scenario's obstacles as the physics collides with them: simulate.cpp
// builds the body's world from these, and the tests check what a mesh
// obstacle collides as.

#include <vector>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"
#include "physics/rigid_assembly.h"

namespace cot {

// World poses; a mesh as its convex hull's vertices alone (every distance
// query scans the points it is given, and a dense mesh has many inside its
// hull or on its faces). Their drawing is appended to geometry->obstacles.
std::vector<physics::Obstacle> physics_obstacles(const Scenario& scenario, TeamGeometry* geometry);

}  // namespace cot
