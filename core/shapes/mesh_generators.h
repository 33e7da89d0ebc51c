// Closed triangle meshes of shapes with known answers, made by quadgrasp's own code:
// the test objects of the analytic suite, the example meshes the project ships, and
// the inputs of the benchmarks.
//
// All in metres, z up, watertight, outward (counter-clockwise) faces, no degenerate
// face. Surfaces of revolution are about the z axis. `resolution` scales the face
// count roughly linearly (1 ~ the face counts of ../shared/meshes/analytic).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/mesh.h"

namespace quadgrasp {

// A radius profile r(z) over [z_bottom, z_top], r > 0 inside; the ends are closed by
// flat caps (or, where r reaches 0 at an end, by a pole).
struct RevolutionProfile {
  std::function<double(double z)> radius;
  double z_bottom = 0, z_top = 0;
  // Heights strictly inside (z_bottom, z_top) that get a ring of their own: creases,
  // where a chord would cut the corner, and the waists whose radius tests read off
  // the mesh. Between knots the rings are spaced by arc length.
  std::vector<double> knots_z = {};
};
// rings along z (spaced by arc length of the profile), segments around.
// `rings` is the number of spans the side profile is cut into (at least one per
// piece between knots); flat caps get concentric rings at about the same spacing.
// Throws std::invalid_argument if the radius is not positive inside the range.
Mesh make_revolution(const RevolutionProfile& profile, int rings, int segments);

Mesh make_sphere(double radius_m, double resolution = 1.0);
Mesh make_ellipsoid(const Eigen::Vector3d& radii_m, double resolution = 1.0);
// Capped cylinder, axis z, from z = -h/2 to h/2.
Mesh make_cylinder(double radius_m, double height_m, double resolution = 1.0);
// One-sheet hyperboloid x²/a² + y²/a² - z²/c² = 1, capped at |z| = half_height.
Mesh make_hourglass(double waist_radius_m, double c_m, double half_height_m,
                    double resolution = 1.0);
// Axis-aligned cuboid centred at the origin, each face split into a grid.
Mesh make_box(const Eigen::Vector3d& size_m, double resolution = 1.0);
// Two spheres of radius r with centres at z = ±d joined by a smooth neck of radius
// neck_r at z = 0. The neck is a cylinder, as in ../shared, filleted into the spheres
// (fillet radius r/6) where the shared one has creases.
Mesh make_dumbbell(double sphere_radius_m, double center_offset_m, double neck_radius_m,
                   double resolution = 1.0);
// Two fused spheres, radius r1 centred at z = 0 and r2 above it; the crease between.
Mesh make_snowman(double r1_m, double r2_m, double center_distance_m, double resolution = 1.0);
// A PET bottle like ../shared/meshes/analytic/pet_bottle: body, grip waist of radius
// waist_r at z = waist_z, shoulder, neck and cap.
Mesh make_pet_bottle(double resolution = 1.0);
// A sake decanter like ../shared/meshes/analytic/tokkuri: bulb body, narrow neck
// (r 11 mm at z = 150 mm), lip.
Mesh make_tokkuri(double resolution = 1.0);

// Known answers of the generated bottles.
struct WaistTruth {
  double z_m;
  double radius_m;
};
WaistTruth pet_bottle_waist();
WaistTruth tokkuri_neck();
// The radius profiles the bottles are made from (for volumes and radii in tests).
RevolutionProfile pet_bottle_profile();
RevolutionProfile tokkuri_profile();

// The analytic suite at resolution 1, named as in ../shared/meshes/analytic
// (sphere, ellipsoid, cylinder, hourglass, box, dumbbell, snowman, pet_bottle,
// tokkuri) with the sizes of its truth.json: the shipped examples are made from it.
std::vector<std::pair<std::string, Mesh>> example_meshes();

Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& X_NO);  // p_NQ = X_NO p_OQ

// Writers, for tests (round trips through the importer) and the shipped examples.
// `units_per_metre` scales coordinates on the way out (1000 writes millimetres).
std::string to_binary_stl(const Mesh& mesh, double units_per_metre = 1.0);
std::string to_ascii_stl(const Mesh& mesh, double units_per_metre = 1.0);
std::string to_obj(const Mesh& mesh, double units_per_metre = 1.0);
std::string to_ascii_ply(const Mesh& mesh, double units_per_metre = 1.0);
std::string to_binary_ply(const Mesh& mesh, double units_per_metre = 1.0);
std::string to_off(const Mesh& mesh, double units_per_metre = 1.0);

}  // namespace quadgrasp
