// One float32 geometry, one mesh id, whatever format carries it: text formats that
// print each float32 with %.9g (nine significant digits name that float exactly) must
// give the id of the binary STL that stores the floats themselves (mesh_canonical.h).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>

#include "core/import/mesh_canonical.h"
#include "core/import/mesh_import.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

ImportedMesh import_as(const std::string& bytes, MeshFormat format, LengthUnit unit) {
  ImportOptions o;
  o.format = format;
  o.unit = unit;
  return import_mesh(bytes, o);
}

// Every format of one mesh, each written from the same float32 coordinates (the
// writers print text with %.9g of the float), imported in `unit`.
void expect_one_id(const Mesh& mesh, double units_per_metre, LengthUnit unit) {
  const ImportedMesh stl = import_as(to_binary_stl(mesh, units_per_metre), MeshFormat::stl, unit);
  const struct {
    const char* name;
    MeshFormat format;
    std::string bytes;
  } files[] = {{"obj", MeshFormat::obj, to_obj(mesh, units_per_metre)},
               {"ascii ply", MeshFormat::ply, to_ascii_ply(mesh, units_per_metre)},
               {"off", MeshFormat::off, to_off(mesh, units_per_metre)},
               {"ascii stl", MeshFormat::stl, to_ascii_stl(mesh, units_per_metre)},
               {"binary ply", MeshFormat::ply, to_binary_ply(mesh, units_per_metre)}};
  for (const auto& file : files) {
    SCOPED_TRACE(file.name);
    const ImportedMesh m = import_as(file.bytes, file.format, unit);
    ASSERT_EQ(m.mesh.vertices.size(), stl.mesh.vertices.size());
    size_t differ = 0;
    for (size_t i = 0; i < m.mesh.vertices.size(); ++i)
      differ += m.mesh.vertices[i] != stl.mesh.vertices[i];
    EXPECT_EQ(differ, 0u) << "of " << m.mesh.vertices.size() << " vertices";
    EXPECT_EQ(m.info.mesh_id, stl.info.mesh_id);
  }
}

// A bottle turned and moved off the axes: coordinates of every sign and magnitude,
// many of them small (exponent notation in %.9g, where assimp misreads most).
Mesh tumbled_bottle() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.0123, -0.0456, 0.00789);
  return transformed(make_pet_bottle(), X);
}

TEST(TextCoordinates, NineDigitDecimalsOfFloatsGetTheBinaryStlsIdInMetres) {
  expect_one_id(tumbled_bottle(), 1.0, LengthUnit::m);
  expect_one_id(make_sphere(0.04), 1.0, LengthUnit::m);
}

TEST(TextCoordinates, NineDigitDecimalsOfFloatsGetTheBinaryStlsIdInMillimetres) {
  expect_one_id(tumbled_bottle(), 1000.0, LengthUnit::mm);
  expect_one_id(tumbled_bottle(), 100.0, LengthUnit::cm);
}

// Triangles with corners near zero (1e-9 to 1e-2 m), where %.9g prints exponent
// notation and assimp misreads a few percent of the numbers, and with coordinates of
// exactly 0 and -0 beside them (a corner (-0, 4.90962993e-05, 0.01) once kept
// assimp's 4.90962957e-05: its sign of zero hid it from the correction).
Mesh corners_near_zero() {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> exponent(-9, -2), sign(-1, 1);
  std::uniform_int_distribution<int> zero(0, 7);
  Mesh m;
  for (int t = 0; t < 3000; ++t) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
    if (zero(rng) == 0) p[t % 3] = (t & 8) ? -0.0 : 0.0;
    const auto base = static_cast<int32_t>(m.vertices.size());
    const double h = std::max(p.cwiseAbs().maxCoeff(), 1e-6) * 0.5;
    m.vertices.push_back(p);
    m.vertices.push_back(p + Eigen::Vector3d(h, 0, 0));
    m.vertices.push_back(p + Eigen::Vector3d(0, h, 0));
    m.faces.push_back({base, base + 1, base + 2});
  }
  return m;
}

TEST(TextCoordinates, NumbersNearZeroAndSignedZerosKeepTheirFloat) {
  expect_one_id(corners_near_zero(), 1.0, LengthUnit::m);
}

// OBJ's "v x y z w" with w = 1 names the same point as "v x y z".
TEST(TextCoordinates, ObjVerticesWithAWeightOfOneKeepTheirFloat) {
  const Mesh m = corners_near_zero();
  std::istringstream lines(to_obj(m));
  std::string obj;
  for (std::string line; std::getline(lines, line);)
    obj += line + (line.rfind("v ", 0) == 0 ? " 1\n" : "\n");
  ASSERT_NE(obj.find(" 1\n"), std::string::npos);
  const ImportedMesh stl = import_as(to_binary_stl(m), MeshFormat::stl, LengthUnit::m);
  const ImportedMesh weighted = import_as(obj, MeshFormat::obj, LengthUnit::m);
  EXPECT_EQ(weighted.info.mesh_id, stl.info.mesh_id);
}

}  // namespace
}  // namespace quadgrasp
