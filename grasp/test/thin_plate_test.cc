#include <algorithm>
#include <cmath>
#include <string>

#include "ge/core/object_model.h"
#include "ge/grasp/sampler.h"
#include "gtest/gtest.h"

namespace ge::grasp {
namespace {

// Faces whose normals lie within this of a plate's axis (as the sampler's tolerance).
const double kCosFace = std::cos(15 * M_PI / 180);

// One plate of the Dolt T-part: its two large faces, normal to `axis`, at `low` and `high`
// (m) along it, as the mesh has them.
struct Plate {
  int axis;
  double low;
  double high;
  double thickness() const { return high - low; }
};

// Area (m^2) of the faces facing `sign` along the plate's axis within 1 mm of `offset`.
double FaceArea(const TriangleMesh& mesh, const Plate& plate, double sign, double offset) {
  double area = 0;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const double centre =
        (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]])[plate.axis] / 3;
    if (sign * mesh.Normal(t)[plate.axis] > kCosFace && std::abs(centre - offset) < 1e-3) {
      area += mesh.Area(t);
    }
  }
  return area;
}

// Samples whose grasp axis lies along the plate's axis with a width within `tolerance` (m)
// of its thickness.
std::int64_t CountAcross(const SampleSet& set, const Plate& plate, double tolerance) {
  return std::count_if(set.grasps.begin(), set.grasps.end(), [&](const GraspRecord& g) {
    return std::abs(g.n_O1[plate.axis]) > kCosFace &&
           std::abs(g.width - plate.thickness()) <= tolerance;
  });
}

// The sampler draws points uniformly by area and a ray from either face of a plate leaves
// through its twin, so the share of draws that pinch the plate is its twin faces' area over
// the whole surface: twice the smaller face (the larger may also face another plate), +-1%
// (3 sd of 25 000 draws). Rays that start within reach of a rim the scan rounded, or that
// meet the closed slit, leave elsewhere: up to 30% fall short.
void ExpectPlateFound(const ObjectModel& object, const SampleSet& set, const Plate& plate) {
  const double twins = 2 * std::min(FaceArea(object.mesh, plate, -1, plate.low),
                                    FaceArea(object.mesh, plate, 1, plate.high));
  const double expected = twins / object.mesh.SurfaceArea();
  const std::int64_t across = CountAcross(set, plate, 1e-3);
  const double share = static_cast<double>(across) / set.counts.draws;
  EXPECT_GT(share, 0.7 * expected) << "axis " << plate.axis;
  EXPECT_LT(share, expected + 0.01) << "axis " << plate.axis;
  // The scanned faces are rough (0.25 mm sd): most, not all, widths are the thickness.
  EXPECT_GT(CountAcross(set, plate, 0.2e-3), 2 * across / 3) << "axis " << plate.axis;
}

TEST(ThinPlateTest, DoltSamplesPinchBothPlates) {
  const ObjectModel object =
      LoadObjectFile(std::string(GE_SOURCE_DIR) + "/data/objects/dolt_tthing.yaml");
  ApproachSpec any;
  any.cone_angle = M_PI;
  SamplerParams params;
  params.n = 10000;
  params.count = "samples";
  const SampleSet set = SampleGrasps(object, Eigen::Isometry3d::Identity(), any, params, 0.2, 1, 2);
  ASSERT_FALSE(set.exhausted);
  // The T's stem (its top face lies between z = 0.5 and 1 mm) and its bar beside the 3 mm
  // side cut (which the 1 mm width window leaves out).
  ExpectPlateFound(object, set, {2, -5.0e-3, 0.8e-3});
  ExpectPlateFound(object, set, {0, 39.4e-3, 44.4e-3});
}

}  // namespace
}  // namespace ge::grasp
