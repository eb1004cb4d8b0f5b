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
  EXPECT_GT(object.torque_radius, 0.05);
  EXPECT_LT(object.torque_radius, 0.12);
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
