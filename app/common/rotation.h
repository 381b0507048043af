#pragma once
// Euler angles as the scenario format defines them.

#include <Eigen/Geometry>

namespace cot {

// Rotation payload→world for δ = [φ, θ, ψ] (roll, pitch, yaw): R = Rz(ψ)·Ry(θ)·Rx(φ).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy);
// Inverse of rotation_from_rpy, with pitch in [−π/2, π/2].
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

}  // namespace cot
