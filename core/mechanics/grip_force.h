// The grip force a soft two-pad grasp needs to hold a load (issue 11).
//
// The two pads of a parallel gripper squeeze the object with the grip force N: their
// normal forces are N + Δ and N − Δ, one pad pressing harder where the load pulls along
// the closing axis (a rigid gripper carries the difference), so N is their mean. The
// load (the object's weight m·g, acting at its centre of mass) must be balanced by what
// the two soft contacts can transmit. Each
// contact i carries a tangential force f_i (in its tangent plane) and a torsional moment
// τ_i about its normal, limited by the soft-finger ellipsoid
//     (|f_i| / (μ N_i))² + (τ_i / (μ N_i e_n,i))² ≤ 1
// (the limit surface of the paper's eq. 5; the ellipsoidal approximation of Howe and
// Cutkosky, "Practical force-motion models for sliding manipulation", IJRR 1996, as used
// by soft-finger grasp analyses). What the contacts share is chosen in the best way:
// required_grip_force() is the smallest N for which such a split exists (see
// grip_force.cc for the problem solved and how).
// Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>

#include "core/mechanics/stability.h"

namespace quadgrasp {

// An external load on the object: a force (newtons, in the object frame O) through a
// point (metres, in O): the weight m·g at the centre of mass.
struct GripLoad {
  Eigen::Vector3d force_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_OOcm = Eigen::Vector3d::Zero();
};

// The smallest grip force N (newtons) with which the two contacts hold the load; any
// larger force holds it too. Within 1e-9 (relative) of the exact minimum and never below
// it. +infinity when no finite force does: the load cannot be balanced by these contacts,
// or the squeeze alone would slip (the pads' normals further apart than friction
// allows). 0 for a zero load on contacts that hold their own squeeze. 2-3 µs a call.
// Throws std::invalid_argument for a negative or non-finite friction or eccentricity, a
// non-finite load or contact point, or a zero push direction (it need not be unit).
double required_grip_force(const SoftContact& a, const SoftContact& b, double friction,
                           const GripLoad& load);

}  // namespace quadgrasp
