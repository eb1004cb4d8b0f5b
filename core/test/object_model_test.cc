#include "ge/core/object_model.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(ObjectModelTest, LoadsTheRotorCapWithComputedMassProperties) {
  testing::TempDir dir;
  const std::string path =
      dir.Write("rotorcap.yaml", "mesh: " + testing::SharedData("meshes/rotorcap.stl") +
                                     "\nmass: 0.5\nfriction: 0.3\n");
  const ObjectModel object = LoadObjectFile(path);
  EXPECT_EQ(object.name, "rotorcap");
  EXPECT_DOUBLE_EQ(object.mass, 0.5);
  EXPECT_DOUBLE_EQ(object.friction, 0.3);
  EXPECT_FALSE(object.mass_properties_given);
  // The cap is symmetric about its z axis: the com lies on it.
  EXPECT_NEAR(object.mass_properties.com.x(), 0.0, 1e-4);
  EXPECT_NEAR(object.mass_properties.com.y(), 0.0, 1e-4);
  // The torque radius is the farthest vertex from the centre of mass. Both from the mesh
  // here: the centre of the solid by the divergence theorem, the sum over the tetrahedra
  // (origin, a, b, c) of their signed volumes times their centroids.
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : object.mesh.triangles) {
    const Eigen::Vector3d &a = object.mesh.vertices[t[0]], &b = object.mesh.vertices[t[1]],
                          &c = object.mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6;
    volume += v;
    moment += v * (a + b + c) / 4;
  }
  const Eigen::Vector3d com = moment / volume;
  EXPECT_TRUE(object.mass_properties.com.isApprox(com, 1e-9));
  double farthest = 0;
  for (const Eigen::Vector3d& v : object.mesh.vertices) {
    farthest = std::max(farthest, (v - com).norm());
  }
  EXPECT_NEAR(object.torque_radius, farthest, 1e-12);
  // The cap stands 115 mm tall on z = 0 with its com 52 mm up: the farthest point is on its
  // top, 64.4 mm away; its 22.5 mm bottom rim is 56.9 mm away, and measured from the mesh
  // origin instead of the com the radius would be 116 mm.
  EXPECT_NEAR(object.torque_radius, 0.0644, 1e-4);
}

TEST(ObjectModelTest, GivenComAndInertiaAreUsed) {
  testing::TempDir dir;
  const std::string path =
      dir.Write("part.yaml", "mesh: " + testing::SharedData("meshes/rotorcap.stl") +
                                 "\ncom: [0, 0, 0.05]\ninertia: [0.001, 0.001, 0.0005, 0, 0, 0]\n");
  const ObjectModel object = LoadObjectFile(path);
  EXPECT_TRUE(object.mass_properties_given);
  EXPECT_DOUBLE_EQ(object.mass_properties.com.z(), 0.05);
  EXPECT_DOUBLE_EQ(object.mass_properties.inertia(2, 2), 0.0005);
}

TEST(ObjectModelTest, ErrorsNameTheLineAndKey) {
  testing::TempDir dir;
  const std::string mesh = testing::SharedData("meshes/rotorcap.stl");
  const std::string missing = dir.Write("a.yaml", "name: a\nmesh: nowhere.stl\n");
  EXPECT_THAT([&] { LoadObjectFile(missing); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("a.yaml:2:7: mesh"),
                                              HasSubstr("nowhere.stl"), HasSubstr("not found"))));
  const std::string mass = dir.Write("b.yaml", "mesh: " + mesh + "\nmass: -1\n");
  EXPECT_THAT([&] { LoadObjectFile(mass); },
              ThrowsMessage<InputError>(HasSubstr("b.yaml:2:7: mass (-1) must be positive")));
  const std::string typo = dir.Write("c.yaml", "mesh: " + mesh + "\nfriciton: 0.3\n");
  EXPECT_THAT([&] { LoadObjectFile(typo); },
              ThrowsMessage<InputError>(
                  HasSubstr("c.yaml:2:1: unknown key friciton (did you mean friction?)")));
  const std::string half = dir.Write("d.yaml", "mesh: " + mesh + "\ncom: [0, 0, 0]\n");
  EXPECT_THAT([&] { LoadObjectFile(half); },
              ThrowsMessage<InputError>(HasSubstr("d.yaml:2:6: com")));
  const std::string units = dir.Write("e.yaml", "mesh: " + mesh + "\nmesh_units: inch\n");
  EXPECT_THAT(
      [&] { LoadObjectFile(units); },
      ThrowsMessage<InputError>(HasSubstr("e.yaml:2:13: mesh_units (inch) must be one of")));
}

TEST(ObjectModelTest, ShapesAreMadeInCode) {
  testing::TempDir dir;
  const ObjectModel cylinder = LoadObjectFile(dir.Write(
      "c.yaml", "shape: {type: cylinder, radius_mm: 20, height_mm: 100, segments: 64}\n"));
  EXPECT_NEAR(cylinder.mass_properties.volume, M_PI * 0.02 * 0.02 * 0.1, 2e-3 * 1.3e-4);
  EXPECT_NEAR(cylinder.mass_properties.com.z(), 0.05, 1e-12);
  const ObjectModel box = LoadObjectFile(dir.Write("b.yaml", "shape: {size_mm: [10, 20, 30]}\n"));
  EXPECT_NEAR(box.mass_properties.volume, 6e-6, 1e-15);
  const std::string both = dir.Write(
      "x.yaml",
      "shape: {size_mm: [1, 1, 1]}\nmesh: " + testing::SharedData("meshes/rotorcap.stl") + "\n");
  EXPECT_THAT([&] { LoadObjectFile(both); },
              ThrowsMessage<InputError>(HasSubstr("x.yaml:2:7: mesh")));
  const std::string bad =
      dir.Write("y.yaml", "shape: {type: cylinder, radius_mm: 0, height_mm: 1}\n");
  EXPECT_THAT([&] { LoadObjectFile(bad); },
              ThrowsMessage<InputError>(HasSubstr("shape.radius_mm (0) must be positive")));
}

TEST(ObjectModelTest, MakeObjectModelComputesTheTorqueRadius) {
  const ObjectModel box = MakeObjectModel("box", MakeBoxMesh({0.02, 0.04, 0.08}), 1.0, 0.5);
  EXPECT_NEAR(box.torque_radius, 0.5 * Eigen::Vector3d(0.02, 0.04, 0.08).norm(), 1e-12);
  EXPECT_NEAR(box.mass_properties.volume, 0.02 * 0.04 * 0.08, 1e-15);
}

}  // namespace
}  // namespace ge
