// The generated analytic suite: closed, outward, the right sizes, volumes and waists;
// the writers' layouts; and, when ../shared is there, the same shapes as its meshes.
#include "core/shapes/mesh_generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double mm = 1e-3;

double signed_volume(const Mesh& mesh) {
  double six_v = 0;
  for (const Face& f : mesh.faces)
    six_v += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]]));
  return six_v / 6;
}

struct Box3 {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(INFINITY), max = -min;
};
Box3 bounding_box(const std::vector<Eigen::Vector3d>& points) {
  Box3 box;
  for (const Eigen::Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

// Watertight and consistently oriented: every directed edge occurs once and its
// reverse once, so each edge has exactly two faces that traverse it oppositely. Also
// no degenerate face, no duplicate or unused vertex, genus 0 and outward (V > 0).
void expect_closed_outward(const Mesh& mesh) {
  const size_t nv = mesh.vertices.size();
  ASSERT_GT(mesh.faces.size(), 0u);
  const Box3 box = bounding_box(mesh.vertices);
  const double size = (box.max - box.min).norm();
  std::vector<int> uses(nv, 0);
  std::map<std::pair<int32_t, int32_t>, int> directed;
  size_t degenerate = 0;
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(f[k], 0);
      ASSERT_LT(static_cast<size_t>(f[k]), nv);
      ++uses[f[k]];
      ++directed[{f[k], f[(k + 1) % 3]}];
    }
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const double twice_area = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
    if (!(twice_area > 1e-10 * size * size)) ++degenerate;
  }
  EXPECT_EQ(degenerate, 0u);
  EXPECT_EQ(std::count(uses.begin(), uses.end(), 0), 0) << "unused vertices";

  size_t bad_edges = 0;
  for (const auto& [edge, count] : directed) {
    auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad_edges;
  }
  EXPECT_EQ(bad_edges, 0u) << "edges not shared by exactly two opposite faces";

  std::vector<Eigen::Vector3d> sorted = mesh.vertices;
  std::sort(sorted.begin(), sorted.end(), [](const auto& p, const auto& q) {
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  });
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "duplicate vertices";

  const long euler = static_cast<long>(nv) - static_cast<long>(directed.size() / 2) +
                     static_cast<long>(mesh.faces.size());
  EXPECT_EQ(euler, 2);
  EXPECT_GT(signed_volume(mesh), 0);
}

double radius_xy(const Eigen::Vector3d& p) {
  return std::hypot(p.x(), p.y());
}

// Radius of the ring at height z (its vertices lie on a circle), NaN if none there.
double ring_radius(const Mesh& mesh, double z) {
  double r = NAN;
  for (const Eigen::Vector3d& p : mesh.vertices)
    if (std::abs(p.z() - z) < 1e-9) r = std::isnan(r) ? radius_xy(p) : std::max(r, radius_xy(p));
  return r;
}

// The narrowest ring with z in (z0, z1), caps (the mesh's lowest and highest z) left
// out: its radius and height.
Eigen::Vector2d narrowest_ring(const Mesh& mesh, double z0, double z1) {
  const Box3 box = bounding_box(mesh.vertices);
  Eigen::Vector2d best(INFINITY, NAN);
  for (const Eigen::Vector3d& p : mesh.vertices) {
    if (p.z() <= z0 || p.z() >= z1 || p.z() <= box.min.z() + 1e-9 || p.z() >= box.max.z() - 1e-9)
      continue;
    if (radius_xy(p) < best.x()) best = {radius_xy(p), p.z()};
  }
  return best;
}

// Simpson's rule for ∫ π r(z)² dz, the volume the profile encloses.
double profile_volume(const RevolutionProfile& profile) {
  const int n = 20000;
  const double h = (profile.z_top - profile.z_bottom) / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = profile.radius(profile.z_bottom + i * h);
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * kPi * r * r;
  }
  return sum * h / 3;
}

// Volume of the cap of a sphere of radius R cut off at height h from its pole.
double spherical_cap_volume(double R, double h) {
  return kPi * h * h * (3 * R - h) / 3;
}

void expect_bbox(const Mesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 double tolerance_m) {
  const Box3 box = bounding_box(mesh.vertices);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(box.min[a], lo[a], tolerance_m) << "axis " << a;
    EXPECT_NEAR(box.max[a], hi[a], tolerance_m) << "axis " << a;
  }
}

TEST(MeshGenerators, SphereIsClosedOutwardWithTheSphereVolume) {
  const double r = 40 * mm;
  const Mesh mesh = make_sphere(r);
  expect_closed_outward(mesh);
  EXPECT_EQ(mesh.faces.size(), 4992u);  // 40 latitude spans x 64, as ../shared
  for (const Eigen::Vector3d& p : mesh.vertices) EXPECT_NEAR(p.norm(), r, 1e-12);
  EXPECT_NEAR(signed_volume(mesh), 4.0 / 3 * kPi * r * r * r, 0.01 * 4.0 / 3 * kPi * r * r * r);
  expect_bbox(mesh, Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r), 1e-9);
}

TEST(MeshGenerators, EllipsoidHasItsRadiiAndVolume) {
  const Eigen::Vector3d radii(50 * mm, 30 * mm, 20 * mm);
  const Mesh mesh = make_ellipsoid(radii);
  expect_closed_outward(mesh);
  EXPECT_EQ(mesh.faces.size(), 4992u);
  for (const Eigen::Vector3d& p : mesh.vertices)
    EXPECT_NEAR(p.cwiseQuotient(radii).norm(), 1.0, 1e-12);
  const double v = 4.0 / 3 * kPi * radii.prod();
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  expect_bbox(mesh, -radii, radii, 1e-9);
}

TEST(MeshGenerators, CylinderHasItsRadiusLengthAndVolume) {
  const double r = 30 * mm, h = 120 * mm;
  const Mesh mesh = make_cylinder(r, h);
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 5500u);
  EXPECT_LT(mesh.faces.size(), 7500u);
  for (const Eigen::Vector3d& p : mesh.vertices)
    if (std::abs(p.z()) < h / 2) {
      EXPECT_NEAR(radius_xy(p), r, 1e-12);
    }
  EXPECT_NEAR(signed_volume(mesh), kPi * r * r * h, 0.01 * kPi * r * r * h);
  expect_bbox(mesh, {-r, -r, -h / 2}, {r, r, h / 2}, 1e-9);
}

TEST(MeshGenerators, HourglassWaistAndVolumeAreTheHyperboloids) {
  // The shared hourglass: a = 20 mm, c = 30 mm, capped at |z| = 50 mm.
  const double a = 20 * mm, c = 30 * mm, h = 50 * mm;
  const Mesh mesh = make_hourglass(a, c, h);
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 6500u);
  EXPECT_LT(mesh.faces.size(), 9000u);
  for (const Eigen::Vector3d& p : mesh.vertices)
    if (std::abs(p.z()) < h) {
      EXPECT_NEAR(radius_xy(p), a * std::sqrt(1 + p.z() * p.z() / (c * c)), 1e-12);
    }
  EXPECT_NEAR(ring_radius(mesh, 0), a, 0.01 * a);
  const Eigen::Vector2d waist = narrowest_ring(mesh, -h, h);
  EXPECT_NEAR(waist.x(), a, 0.01 * a);
  EXPECT_NEAR(waist.y(), 0, 1e-9);
  // ∫ π a² (1 + z²/c²) dz over [-h, h].
  const double v = kPi * a * a * (2 * h + 2 * h * h * h / (3 * c * c));
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  const double rim = a * std::sqrt(1 + h * h / (c * c));  // 38.87 mm
  expect_bbox(mesh, {-rim, -rim, -h}, {rim, rim, h}, 1e-9);
}

TEST(MeshGenerators, BoxIsAGridOnEachFaceWithTheBoxVolume) {
  const Eigen::Vector3d size(60 * mm, 40 * mm, 100 * mm);
  const Mesh mesh = make_box(size);
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 1400u);
  EXPECT_LT(mesh.faces.size(), 2100u);
  EXPECT_NEAR(signed_volume(mesh), size.prod(), 1e-12);
  for (const Face& f : mesh.faces) {
    const Eigen::Vector3d n = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                  .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]])
                                  .normalized();
    EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-12) << "faces are axis-aligned";
  }
  expect_bbox(mesh, -size / 2, size / 2, 1e-12);
}

TEST(MeshGenerators, DumbbellNeckIsAtTheMiddle) {
  const double R = 30 * mm, d = 45 * mm, a = 12 * mm;
  const Mesh mesh = make_dumbbell(R, d, a);
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 9000u);
  EXPECT_LT(mesh.faces.size(), 13500u);
  EXPECT_NEAR(ring_radius(mesh, 0), a, 0.01 * a);
  EXPECT_NEAR(narrowest_ring(mesh, -d, d).x(), a, 0.01 * a);
  // Two spheres and the neck cylinder, creased where they meet (z0 = 17.5 mm): the
  // fillets add a little (0.1 % exactly here, 2 % would be a wrong neck).
  const double z0 = d - std::sqrt(R * R - a * a);
  const double v = 2 * spherical_cap_volume(R, d + R - z0) + kPi * a * a * 2 * z0;
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  expect_bbox(mesh, {-R, -R, -(d + R)}, {R, R, d + R}, 0.01 * mm);
}

TEST(MeshGenerators, SnowmanCreaseIsWhereTheSpheresCross) {
  // The shared snowman: r1 = 35 mm at z = 0, r2 = 26 mm at z = 50 mm.
  const double r1 = 35 * mm, r2 = 26 * mm, D = 50 * mm;
  const Mesh mesh = make_snowman(r1, r2, D);
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 11000u);
  EXPECT_LT(mesh.faces.size(), 16500u);
  const double z_c = (D * D + r1 * r1 - r2 * r2) / (2 * D);  // 30.49 mm
  const double r_c = std::sqrt(r1 * r1 - z_c * z_c);         // 17.186 mm
  EXPECT_NEAR(ring_radius(mesh, z_c), r_c, 0.01 * r_c);
  const Eigen::Vector2d neck = narrowest_ring(mesh, 0, D);
  EXPECT_NEAR(neck.x(), r_c, 0.01 * r_c);
  EXPECT_NEAR(neck.y(), z_c, 1e-9);
  const double v = spherical_cap_volume(r1, r1 + z_c) + spherical_cap_volume(r2, D + r2 - z_c);
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  expect_bbox(mesh, {-r1, -r1, -r1}, {r1, r1, D + r2}, 0.01 * mm);
}

TEST(MeshGenerators, PetBottleGripWaistIsWhereTheTruthSays) {
  const Mesh mesh = make_pet_bottle();
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 15000u);
  EXPECT_LT(mesh.faces.size(), 22600u);
  const WaistTruth waist = pet_bottle_waist();
  EXPECT_DOUBLE_EQ(waist.z_m, 0.085);
  EXPECT_DOUBLE_EQ(waist.radius_m, 0.028);
  EXPECT_NEAR(ring_radius(mesh, waist.z_m), waist.radius_m, 0.01 * waist.radius_m);
  // The grip waist is the narrowest part of the body between z = 60 and 110 mm.
  const Eigen::Vector2d found = narrowest_ring(mesh, 60 * mm, 110 * mm);
  EXPECT_NEAR(found.x(), waist.radius_m, 0.01 * waist.radius_m);
  EXPECT_NEAR(found.y(), waist.z_m, 1e-9);
  const double v = profile_volume(pet_bottle_profile());
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  expect_bbox(mesh, {-34 * mm, -34 * mm, 0}, {34 * mm, 34 * mm, 230 * mm}, 1e-9);
}

TEST(MeshGenerators, TokkuriNeckIsWhereTheTruthSays) {
  const Mesh mesh = make_tokkuri();
  expect_closed_outward(mesh);
  EXPECT_GT(mesh.faces.size(), 15000u);
  EXPECT_LT(mesh.faces.size(), 22600u);
  const WaistTruth neck = tokkuri_neck();
  EXPECT_DOUBLE_EQ(neck.z_m, 0.150);
  EXPECT_DOUBLE_EQ(neck.radius_m, 0.011);
  EXPECT_NEAR(ring_radius(mesh, neck.z_m), neck.radius_m, 0.01 * neck.radius_m);
  // Above the bulb (z > 100 mm) the throat is the narrowest ring below the lip.
  const Eigen::Vector2d found = narrowest_ring(mesh, 100 * mm, 170 * mm);
  EXPECT_NEAR(found.x(), neck.radius_m, 0.01 * neck.radius_m);
  EXPECT_NEAR(found.y(), neck.z_m, 1e-9);
  const double v = profile_volume(tokkuri_profile());
  EXPECT_NEAR(signed_volume(mesh), v, 0.01 * v);
  expect_bbox(mesh, {-45 * mm, -45 * mm, 0}, {45 * mm, 45 * mm, 170 * mm}, 1e-9);
}

TEST(MeshGenerators, RevolutionRingsAreSpacedByArcLength) {
  // A profile with a steep flank (r from 10 to 40 mm over 10 mm of z) must get rings
  // along the flank, not only along z: the longest meridian step stays within 1.5x
  // the shortest on each side of the knots.
  RevolutionProfile profile{
      [](double z) { return z < 0.01 ? 0.01 + 3 * z : 0.04; }, 0, 0.05, {0.01}};
  const Mesh mesh = make_revolution(profile, 30, 16);
  expect_closed_outward(mesh);
  // The side's meridian: the vertices at angle 0 off the caps, and the two rims.
  std::vector<Eigen::Vector2d> side = {{0.01, 0}, {0.04, 0.05}};  // (r, z)
  for (const Eigen::Vector3d& p : mesh.vertices)
    if (p.y() == 0 && p.x() > 0 && p.z() > 0 && p.z() < 0.05) side.emplace_back(p.x(), p.z());
  std::sort(side.begin(), side.end(), [](const auto& p, const auto& q) { return p.y() < q.y(); });
  std::vector<double> side_steps;
  for (size_t i = 1; i < side.size(); ++i) side_steps.push_back((side[i] - side[i - 1]).norm());
  ASSERT_EQ(side_steps.size(), 30u);
  const auto [shortest, longest] = std::minmax_element(side_steps.begin(), side_steps.end());
  EXPECT_LT(*longest, 1.5 * *shortest);
}

TEST(MeshGenerators, ResolutionScalesTheFaceCount) {
  const size_t base = make_sphere(0.04).faces.size();
  const Mesh fine = make_sphere(0.04, 4.0);
  expect_closed_outward(fine);
  EXPECT_NEAR(static_cast<double>(fine.faces.size()) / base, 4.0, 0.5);
  const Mesh coarse = make_pet_bottle(0.1);
  expect_closed_outward(coarse);
  EXPECT_NEAR(static_cast<double>(coarse.faces.size()) / make_pet_bottle().faces.size(), 0.1, 0.05);
  expect_closed_outward(make_box({0.06, 0.04, 0.1}, 0.01));
}

TEST(MeshGenerators, RejectsProfilesThatAreNotClosedSurfaces) {
  // Radius zero at the knot z = 0: two cones touching, not one closed surface.
  RevolutionProfile pinched{[](double z) { return std::abs(z); }, -0.01, 0.01, {0.0}};
  EXPECT_THROW(make_revolution(pinched, 20, 16), std::invalid_argument);
  EXPECT_THROW(make_sphere(-1), std::invalid_argument);
  EXPECT_THROW(make_snowman(0.035, 0.026, 0.1), std::invalid_argument);   // apart
  EXPECT_THROW(make_dumbbell(0.03, 0.045, 0.04), std::invalid_argument);  // neck too thick
}

TEST(MeshGenerators, TransformedMovesEveryVertexAndKeepsFacesOutward) {
  const Mesh box = make_box({0.06, 0.04, 0.1});
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Mesh moved = transformed(box, X_WO);
  ASSERT_EQ(moved.vertices.size(), box.vertices.size());
  EXPECT_EQ(moved.faces, box.faces);
  for (size_t i = 0; i < box.vertices.size(); ++i)
    EXPECT_LT((moved.vertices[i] - X_WO * box.vertices[i]).norm(), 1e-15);
  EXPECT_NEAR(signed_volume(moved), signed_volume(box), 1e-15);

  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear().diagonal() << -1, 1, 1;
  EXPECT_NEAR(signed_volume(transformed(box, mirror)), signed_volume(box), 1e-15);
}

TEST(MeshGenerators, ExampleMeshesAreTheAnalyticSuite) {
  const auto examples = example_meshes();
  std::vector<std::string> names;
  for (const auto& [name, mesh] : examples) {
    names.push_back(name);
    SCOPED_TRACE(name);
    expect_closed_outward(mesh);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"sphere", "ellipsoid", "cylinder", "hourglass", "box",
                                             "dumbbell", "snowman", "pet_bottle", "tokkuri"}));
}

// --- writers ---------------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}
size_t count_starting(const std::vector<std::string>& lines, std::string_view prefix) {
  return static_cast<size_t>(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) {
    const size_t start = l.find_first_not_of(' ');
    return start != std::string::npos && l.compare(start, prefix.size(), prefix) == 0;
  }));
}
float f32_at(const std::string& bytes, size_t offset) {
  float x;
  std::memcpy(&x, bytes.data() + offset, 4);  // little-endian host (x86, arm64)
  return x;
}
uint32_t u32_at(const std::string& bytes, size_t offset) {
  uint32_t x;
  std::memcpy(&x, bytes.data() + offset, 4);
  return x;
}

// A small mesh with coordinates that are not short decimals.
Mesh writer_mesh() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0123456789, -0.0987654321, 0.1);
  return transformed(make_sphere(0.0333333333, 0.05), X);
}

TEST(MeshWriters, BinaryStlHasHeaderCountAndFiftyBytesPerFace) {
  const Mesh mesh = writer_mesh();
  const std::string stl = to_binary_stl(mesh, 1000);
  ASSERT_EQ(stl.size(), 84 + 50 * mesh.faces.size());
  EXPECT_NE(stl.compare(0, 5, "solid"), 0) << "a binary header must not look ASCII";
  EXPECT_EQ(u32_at(stl, 80), mesh.faces.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const size_t at = 84 + 50 * i;
    const Eigen::Vector3f n(f32_at(stl, at), f32_at(stl, at + 4), f32_at(stl, at + 8));
    EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(f32_at(stl, at + 12 + 12 * k + 4 * a),
                  static_cast<float>(mesh.vertices[mesh.faces[i][k]][a] * 1000));
    EXPECT_EQ(stl[at + 48], 0);
    EXPECT_EQ(stl[at + 49], 0);
  }
}

TEST(MeshWriters, AsciiStlHasOneFacetOfThreeVerticesPerFace) {
  const Mesh mesh = writer_mesh();
  const auto lines = lines_of(to_ascii_stl(mesh));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("solid", 0), 0u);
  EXPECT_EQ(lines.back().rfind("endsolid", 0), 0u);
  EXPECT_EQ(count_starting(lines, "facet normal"), mesh.faces.size());
  EXPECT_EQ(count_starting(lines, "outer loop"), mesh.faces.size());
  EXPECT_EQ(count_starting(lines, "vertex"), 3 * mesh.faces.size());
  EXPECT_EQ(count_starting(lines, "endloop"), mesh.faces.size());
  EXPECT_EQ(count_starting(lines, "endfacet"), mesh.faces.size());
  EXPECT_EQ(lines.size(), 2 + 7 * mesh.faces.size());
}

TEST(MeshWriters, ObjReadsBackToTheSameFloat32Coordinates) {
  const Mesh mesh = writer_mesh();
  const auto lines = lines_of(to_obj(mesh, 1000));  // millimetres
  std::vector<Eigen::Vector3f> v;
  std::vector<Face> f;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "v") {
      std::string x, y, z;
      in >> x >> y >> z;
      v.emplace_back(std::strtof(x.c_str(), nullptr), std::strtof(y.c_str(), nullptr),
                     std::strtof(z.c_str(), nullptr));
    } else if (tag == "f") {
      Face face;
      in >> face[0] >> face[1] >> face[2];
      f.push_back({face[0] - 1, face[1] - 1, face[2] - 1});
    }
  }
  ASSERT_EQ(v.size(), mesh.vertices.size());
  EXPECT_EQ(f, mesh.faces);
  for (size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(v[i], (mesh.vertices[i] * 1000).cast<float>()) << "vertex " << i;
}

TEST(MeshWriters, AsciiPlyDeclaresAndHoldsEveryVertexAndFace) {
  const Mesh mesh = writer_mesh();
  const auto lines = lines_of(to_ascii_ply(mesh));
  ASSERT_GT(lines.size(), 3u);
  EXPECT_EQ(lines[0], "ply");
  EXPECT_EQ(lines[1], "format ascii 1.0");
  const auto end = std::find(lines.begin(), lines.end(), "end_header");
  ASSERT_NE(end, lines.end());
  EXPECT_NE(std::find(lines.begin(), end, "element vertex " + std::to_string(mesh.vertices.size())),
            end);
  EXPECT_NE(std::find(lines.begin(), end, "element face " + std::to_string(mesh.faces.size())),
            end);
  const size_t header = static_cast<size_t>(end - lines.begin()) + 1;
  EXPECT_EQ(lines.size(), header + mesh.vertices.size() + mesh.faces.size());
  EXPECT_EQ(count_starting(std::vector<std::string>(lines.begin() + header + mesh.vertices.size(),
                                                    lines.end()),
                           "3 "),
            mesh.faces.size());
  std::istringstream first(lines[header]);
  float x, y, z;
  first >> x >> y >> z;
  EXPECT_EQ(Eigen::Vector3f(x, y, z), mesh.vertices[0].cast<float>());
}

TEST(MeshWriters, BinaryPlyIsHeaderThenPackedLittleEndianRecords) {
  const Mesh mesh = writer_mesh();
  const std::string ply = to_binary_ply(mesh, 1000);
  const size_t body = ply.find("end_header\n");
  ASSERT_NE(body, std::string::npos);
  const std::string header = ply.substr(0, body);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex " + std::to_string(mesh.vertices.size())),
            std::string::npos);
  EXPECT_NE(header.find("property list uchar int vertex_indices"), std::string::npos);
  const size_t at = body + std::strlen("end_header\n");
  ASSERT_EQ(ply.size(), at + 12 * mesh.vertices.size() + 13 * mesh.faces.size());
  EXPECT_EQ(f32_at(ply, at + 8), static_cast<float>(mesh.vertices[0].z() * 1000));
  const size_t last = ply.size() - 13;
  EXPECT_EQ(ply[last], 3);
  EXPECT_EQ(u32_at(ply, last + 9), static_cast<uint32_t>(mesh.faces.back()[2]));
}

TEST(MeshWriters, OffHasCountsThenVerticesThenTriangles) {
  const Mesh mesh = writer_mesh();
  const auto lines = lines_of(to_off(mesh));
  ASSERT_GT(lines.size(), 2u);
  EXPECT_EQ(lines[0], "OFF");
  EXPECT_EQ(lines[1],
            std::to_string(mesh.vertices.size()) + " " + std::to_string(mesh.faces.size()) + " 0");
  EXPECT_EQ(lines.size(), 2 + mesh.vertices.size() + mesh.faces.size());
  const Face& f = mesh.faces.back();
  EXPECT_EQ(lines.back(),
            "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]));
}

// --- against ../shared/meshes/analytic ---------------------------------------------

Mesh read_obj_minimal(const std::string& text) {
  Mesh mesh;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string tag;
    fields >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      fields >> p.x() >> p.y() >> p.z();
      mesh.vertices.push_back(p);
    } else if (tag == "f") {
      Face f;
      for (int32_t& i : f) {
        std::string token;
        fields >> token;
        i = std::stoi(token) - 1;  // "7", "7/1" or "7//3"
      }
      mesh.faces.push_back(f);
    }
  }
  return mesh;
}

TEST(MeshGenerators, MatchSharedAnalyticMeshes) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "../shared/meshes is not there";
  const std::string dir = *shared + "/meshes/analytic/";
  const auto truth = nlohmann::json::parse(testing::read_file(dir + "truth.json"));
  for (const auto& [name, ours] : example_meshes()) {
    SCOPED_TRACE(name);
    const Mesh theirs = read_obj_minimal(testing::read_file(dir + name + ".obj"));
    ASSERT_FALSE(theirs.faces.empty());
    const Box3 a = bounding_box(ours.vertices), b = bounding_box(theirs.vertices);
    EXPECT_LT((a.min - b.min).cwiseAbs().maxCoeff(), 1 * mm);
    EXPECT_LT((a.max - b.max).cwiseAbs().maxCoeff(), 1 * mm);
    const double face_ratio = static_cast<double>(ours.faces.size()) / theirs.faces.size();
    EXPECT_GT(face_ratio, 0.8);
    EXPECT_LT(face_ratio, 1.2);
    EXPECT_NEAR(signed_volume(ours), signed_volume(theirs), 0.01 * signed_volume(theirs));

    // The waist or neck truth.json names: our narrowest ring within 20 mm of its height
    // has its radius and is at its height.
    const auto& t = truth.at(name);
    double z = NAN, r = NAN;
    if (t.contains("waist_z")) z = t["waist_z"];
    if (t.contains("neck_z")) z = t["neck_z"];
    if (t.contains("constriction_z")) z = t["constriction_z"];
    if (t.contains("waist_center")) z = t["waist_center"][2];
    if (t.contains("waist_radius")) r = t["waist_radius"];
    if (t.contains("neck_radius")) r = t["neck_radius"];
    if (std::isnan(z)) continue;
    const Eigen::Vector2d found = narrowest_ring(ours, z - 20 * mm, z + 20 * mm);
    EXPECT_NEAR(found.x(), r, 0.01 * r);
    EXPECT_NEAR(ring_radius(ours, z), r, 0.01 * r);
    if (name != "dumbbell") {  // its neck is a straight cylinder: every ring is narrowest
      EXPECT_NEAR(found.y(), z, 1 * mm);
    }
  }
}

}  // namespace
}  // namespace quadgrasp
