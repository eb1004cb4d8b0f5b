#include "register_mesh.h"

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"
#include "ge/core/random.h"
#include "pcl_points.h"

namespace ge::scene::internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

// Fewer scene points than this cannot hold a part: PCL's RANSAC needs a few neighbours in
// feature space and its normals need a few in space.
constexpr std::size_t kMinScenePoints = 30;
// The sides the model is seen from, the RANSAC draws for each, and the share of a side's
// samples a pose must place near scene points.
constexpr int kViews = 20;
constexpr int kIterations = 2500;
constexpr float kViewInlierFraction = 0.3f;
// The coarse poses (the best-judged) ICP refines.
constexpr std::size_t kRefined = 3;
// The radii of the normals and of the FPFH features, in voxels.
constexpr double kNormalRadius = 2;
constexpr double kFeatureRadius = 5;

// The surface samples of the mesh, in M: the dense draws score a pose (their spacing,
// voxel / 4, adds little to a distance), the sparse ones (the first draw in each voxel) are
// the model PCL registers.
struct Surface {
  Points dense, dense_normals;  // normals: of each sample's triangle, outward
  Points points, normals;
};

Surface SampleSurface(const TriangleMesh& mesh, double voxel, std::uint64_t seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    area += mesh.Area(static_cast<int>(t));
    cumulative[t] = area;
  }
  Surface s;
  if (!(area > 0)) return s;
  const double spacing = voxel / 4;
  const auto draws = static_cast<std::size_t>(std::ceil(area / (spacing * spacing)));
  Rng rng(seed, /*stream=*/0);
  std::unordered_set<std::uint64_t> occupied;  // voxels holding a sparse sample
  s.dense.reserve(draws);
  for (std::size_t i = 0; i < draws; ++i) {
    // The last triangle also takes a draw that rounding put past the total.
    const int t = static_cast<int>(std::min<std::ptrdiff_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), rng.Uniform(0, area)) -
            cumulative.begin(),
        static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
    const Eigen::Vector3i& tri = mesh.triangles[t];
    double a = rng.Uniform(), b = rng.Uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3d& v0 = mesh.vertices[tri[0]];
    const Eigen::Vector3d p =
        v0 + a * (mesh.vertices[tri[1]] - v0) + b * (mesh.vertices[tri[2]] - v0);
    s.dense.push_back(p);
    s.dense_normals.push_back(mesh.Normal(t));
    // 21 bits a coordinate: a part spans far fewer than 2^21 voxels.
    const Eigen::Array3i cell = (p.array() / voxel).floor().cast<int>();
    const std::uint64_t key = (static_cast<std::uint64_t>(cell.x() & 0x1fffff) << 42) |
                              (static_cast<std::uint64_t>(cell.y() & 0x1fffff) << 21) |
                              static_cast<std::uint64_t>(cell.z() & 0x1fffff);
    if (occupied.insert(key).second) {
      s.points.push_back(p);
      s.normals.push_back(s.dense_normals.back());
    }
  }
  return s;
}

// Points with PCL's normals (within `radius`), each turned to agree with `facing(i)`; the
// points whose normal or FPFH feature (within `feature_radius`) is undefined are dropped.
template <typename Facing>
std::pair<Cloud::Ptr, Features::Ptr> Describe(const Points& points, double radius,
                                              double feature_radius, const Facing& facing) {
  const pcl::PointCloud<pcl::PointXYZ>::Ptr xyz = ToPcl(points);
  const pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(radius);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);

  Cloud::Ptr cloud(new Cloud);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    if (!n.allFinite()) continue;
    if (n.cast<double>().dot(facing(i)) < 0) n = -n;
    pcl::PointNormal p;
    p.getVector3fMap() = (*xyz)[i].getVector3fMap();
    p.getNormalVector3fMap() = n;
    p.curvature = normals[i].curvature;
    cloud->push_back(p);
  }

  pcl::FPFHEstimation<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(cloud);
  fpfh.setInputNormals(cloud);
  fpfh.setSearchMethod(
      pcl::search::KdTree<pcl::PointNormal>::Ptr(new pcl::search::KdTree<pcl::PointNormal>));
  fpfh.setRadiusSearch(feature_radius);
  Features features;
  fpfh.compute(features);

  Cloud::Ptr kept(new Cloud);
  Features::Ptr kept_features(new Features);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const auto& h = features[i].histogram;
    if (!std::all_of(std::begin(h), std::end(h), [](float v) { return std::isfinite(v); })) {
      continue;
    }
    kept->push_back((*cloud)[i]);
    kept_features->push_back(features[i]);
  }
  return {kept, kept_features};
}

Eigen::Isometry3d ToIsometry(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d X;
  X.matrix() = m.cast<double>();
  return X;
}

// Indices of the sparse samples a sensor at s_M sees: facing it, and not hidden by the part.
std::vector<int> VisibleSamples(const Surface& surface, const collision::RayCaster& caster,
                                const Eigen::Vector3d& s_M) {
  std::vector<int> visible;
  std::vector<collision::RayHit> hits;
  for (std::size_t i = 0; i < surface.points.size(); ++i) {
    const Eigen::Vector3d to_sensor = s_M - surface.points[i];
    const double range = to_sensor.norm();
    if (!(surface.normals[i].dot(to_sensor) > 0)) continue;
    // 1 mm off the surface: the sample's own triangle and its neighbours at a fold.
    caster.CastAll(surface.points[i], to_sensor / range, 1e-3, range, &hits);
    if (hits.empty()) visible.push_back(static_cast<int>(i));
  }
  return visible;
}

// Unit directions spread evenly over the sphere (a Fibonacci lattice).
std::vector<Eigen::Vector3d> SphereDirections(int n) {
  std::vector<Eigen::Vector3d> directions;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n;
    const double r = std::sqrt(1 - z * z);
    directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return directions;
}

// A pose's fit to the scene, as MeshRegistration reports it, and how far the placed part
// sinks below the supporting plane z = 0 (m).
struct Fit {
  Eigen::Isometry3d X_WM{Eigen::Isometry3d::Identity()};
  std::int64_t inliers{0};
  double rms{0};
  std::int64_t visible{0}, matched{0};
  double sunk{0};
  // The scene points explained, each by 1 - (2 d / inlier distance)^2 (a near fit counts for
  // more), less the visible samples unmatched (surface the sensor should have seen), each
  // by the cosine of its view angle (a scan drops grazing surface, and samples it sparsely).
  double score{0};
  double fitness() const {
    return visible > 0 ? static_cast<double>(matched) / static_cast<double>(visible) : 0;
  }
};

class Judge {
 public:
  Judge(const Points& scene_W, const Surface& surface, const collision::RayCaster& caster,
        const Eigen::Vector3d& sensor_W, double inlier_distance)
      : scene_W_(scene_W),
        surface_(surface),
        caster_(caster),
        sensor_W_(sensor_W),
        reach2_(inlier_distance * inlier_distance) {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : surface.dense) box.extend(p);
    centre_M_ = box.center();
    double radius = 0;
    for (const Eigen::Vector3d& p : surface.dense)
      radius = std::max(radius, (p - centre_M_).norm());
    reach_of_centre2_ = (radius + inlier_distance) * (radius + inlier_distance);
    dense_tree_.setInputCloud(ToPcl(surface.dense));
    scene_tree_.setInputCloud(ToPcl(scene_W));
  }

  Fit operator()(const Eigen::Isometry3d& X_WM) const {
    Fit fit;
    fit.X_WM = X_WM;
    const Eigen::Isometry3d X_MW = X_WM.inverse();
    pcl::Indices index(1);
    std::vector<float> distance2(1);
    double sum2 = 0;
    for (const Eigen::Vector3d& p_W : scene_W_) {
      const Eigen::Vector3d p_M = X_MW * p_W;
      if ((p_M - centre_M_).squaredNorm() > reach_of_centre2_) continue;  // skips the tree
      if (Nearest(dense_tree_, p_M, &index, &distance2)) {
        ++fit.inliers;
        sum2 += distance2[0];
        fit.score += std::max(0.0, 1 - 4 * distance2[0] / reach2_);
      }
    }
    fit.rms = fit.inliers > 0 ? std::sqrt(sum2 / static_cast<double>(fit.inliers)) : 0;
    const Eigen::Vector3d s_M = X_MW * sensor_W_;
    for (const int i : VisibleSamples(surface_, caster_, s_M)) {
      ++fit.visible;
      if (Nearest(scene_tree_, X_WM * surface_.points[i], &index, &distance2)) {
        ++fit.matched;
      } else {
        fit.score -= surface_.normals[i].dot((s_M - surface_.points[i]).normalized());
      }
    }
    for (const Eigen::Vector3d& p_M : surface_.points) {
      fit.sunk = std::max(fit.sunk, -(X_WM * p_M).z());
    }
    return fit;
  }

 private:
  // Whether `tree` holds a point within the inlier distance of p.
  bool Nearest(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const Eigen::Vector3d& p,
               pcl::Indices* index, std::vector<float>* distance2) const {
    const pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
    return tree.nearestKSearch(q, 1, *index, *distance2) == 1 && (*distance2)[0] < reach2_;
  }

  const Points& scene_W_;
  const Surface& surface_;
  const collision::RayCaster& caster_;
  Eigen::Vector3d sensor_W_;
  double reach2_;
  Eigen::Vector3d centre_M_;
  double reach_of_centre2_;  // squared: a scene point farther from centre_M_ is no inlier
  pcl::KdTreeFLANN<pcl::PointXYZ> dense_tree_, scene_tree_;
};

// Point-to-plane ICP of the scene points near the placed part onto its dense samples, in
// rounds of shrinking reach. The scene's points, not the model's, are matched: the model's
// would include surface the scan missed (at grazing angles), which pulls the fit askew.
class Refiner {
 public:
  Refiner(const Points& scene_W, const Surface& surface, const TriangleMesh& mesh, double reach)
      : scene_W_(scene_W), centre_M_(mesh.Bounds().center()), reach_(reach) {
    for (const Eigen::Vector3d& v : mesh.vertices) {
      radius_ = std::max(radius_, (v - centre_M_).norm());
    }
    Cloud::Ptr model(new Cloud);
    for (std::size_t i = 0; i < surface.dense.size(); ++i) {
      pcl::PointNormal p;
      p.getVector3fMap() = surface.dense[i].cast<float>();
      p.getNormalVector3fMap() = surface.dense_normals[i].cast<float>();
      model->push_back(p);
    }
    icp_.setInputTarget(model);
    icp_.setMaximumIterations(30);
    icp_.setTransformationEpsilon(1e-9);
  }

  Eigen::Isometry3d operator()(const Eigen::Isometry3d& X_WM) {
    Eigen::Isometry3d X_MW = X_WM.inverse();
    for (const double reach : {reach_, reach_ / 2, reach_ / 4}) {
      Cloud::Ptr near(new Cloud);
      for (const Eigen::Vector3d& p_W : scene_W_) {
        const Eigen::Vector3d p_M = X_MW * p_W;
        if ((p_M - centre_M_).norm() > radius_ + reach) continue;
        pcl::PointNormal p;
        p.getVector3fMap() = p_M.cast<float>();
        near->push_back(p);
      }
      if (near->size() < 3) break;
      icp_.setInputSource(near);
      icp_.setMaxCorrespondenceDistance(reach);
      Cloud moved;
      icp_.align(moved);
      if (!icp_.hasConverged()) break;
      X_MW = ToIsometry(icp_.getFinalTransformation()) * X_MW;
    }
    return X_MW.inverse();
  }

 private:
  const Points& scene_W_;
  Eigen::Vector3d centre_M_;
  double radius_{0};
  double reach_;
  pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp_;
};

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1e3);
  return text;
}

// PCL's SampleConsensusPrerejective draws from rand(): one seeded run at a time.
std::mutex& RandMutex() {
  static std::mutex mutex;
  return mutex;
}

// Coarse poses: each side's samples matched to the scene's by FPFH, triples whose edge
// lengths disagree rejected before the pose is scored; each side's best pose judged as it
// lands. The sides are seen from kViews directions at the scene's `range` from centre_M.
std::vector<Fit> CoarseFits(const Surface& surface, const collision::RayCaster& caster,
                            const Judge& judge,
                            const std::pair<Cloud::Ptr, Features::Ptr>& scene_described,
                            const Eigen::Vector3d& centre_M, double range,
                            const MeshRegistrationParams& params) {
  const auto& [scene, scene_features] = scene_described;
  const double normal_radius = kNormalRadius * params.voxel;
  const double feature_radius = kFeatureRadius * params.voxel;
  std::vector<Fit> coarse;
  const std::lock_guard<std::mutex> lock(RandMutex());
  std::srand(static_cast<unsigned>(params.seed));
  for (const Eigen::Vector3d& direction : SphereDirections(kViews)) {
    const Eigen::Vector3d s_M = centre_M + range * direction;
    Points seen;
    for (const int i : VisibleSamples(surface, caster, s_M)) seen.push_back(surface.points[i]);
    if (seen.size() < kMinScenePoints) continue;
    const auto [model, model_features] =
        Describe(seen, normal_radius, feature_radius,
                 [&](std::size_t i) { return Eigen::Vector3d(s_M - seen[i]); });
    if (model->size() < kMinScenePoints) continue;
    pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33>
        ransac;
    ransac.setInputSource(model);
    ransac.setSourceFeatures(model_features);
    ransac.setInputTarget(scene);
    ransac.setTargetFeatures(scene_features);
    ransac.setMaximumIterations(kIterations);
    ransac.setNumberOfSamples(3);
    ransac.setCorrespondenceRandomness(5);
    ransac.setSimilarityThreshold(0.9f);
    ransac.setMaxCorrespondenceDistance(params.inlier_distance);
    ransac.setInlierFraction(kViewInlierFraction);
    Cloud aligned;
    ransac.align(aligned);
    if (ransac.hasConverged()) coarse.push_back(judge(ToIsometry(ransac.getFinalTransformation())));
  }
  return coarse;
}

// The registration of the best fit: found, or why not by the acceptance limits.
MeshRegistration Judged(const Fit& best, const MeshRegistrationParams& params) {
  MeshRegistration result;
  result.X_WM = best.X_WM;
  result.inliers = best.inliers;
  result.rms = best.rms;
  result.fitness = best.fitness();
  if (result.inliers == 0) {
    result.reason = "the best fit leaves no scene point within " +
                    Millimetres(params.inlier_distance) + " of the part";
  } else if (result.rms > params.max_rms) {
    result.reason =
        "the best fit leaves RMS " + Millimetres(result.rms) + " > " + Millimetres(params.max_rms);
  } else if (result.fitness < params.min_fitness) {
    char text[96];
    std::snprintf(text, sizeof text, "the best fit matches %.0f%% of the part's visible surface",
                  100 * result.fitness);
    result.reason = std::string(text) + " (" +
                    std::to_string(static_cast<int>(std::lround(100 * params.min_fitness))) +
                    "% needed)";
  } else {
    result.found = true;
  }
  return result;
}

}  // namespace

MeshRegistration RegisterMesh(const Points& scene_W, const TriangleMesh& mesh,
                              const Eigen::Vector3d& sensor_W,
                              const MeshRegistrationParams& params) {
  GE_DEMAND(params.voxel > 0 && params.inlier_distance > 0 && params.max_rms > 0);
  MeshRegistration result;
  if (scene_W.size() < kMinScenePoints) {
    result.reason = "too few points (" + std::to_string(scene_W.size()) + " in the scene, " +
                    std::to_string(kMinScenePoints) + " needed)";
    return result;
  }
  const Surface surface = SampleSurface(mesh, params.voxel, params.seed);
  if (surface.points.size() < kMinScenePoints) {
    result.reason = "the mesh is too small for a voxel of " + Millimetres(params.voxel);
    return result;
  }
  SilencePcl();

  const auto [scene, scene_features] =
      Describe(scene_W, kNormalRadius * params.voxel, kFeatureRadius * params.voxel,
               [&](std::size_t i) { return Eigen::Vector3d(sensor_W - scene_W[i]); });
  if (scene->size() < kMinScenePoints) {
    result.reason =
        "too few points with a surface normal (" + std::to_string(scene->size()) + " in the scene)";
    return result;
  }

  // The model as the sensor would see it from each of kViews sides (at the scene's range):
  // one side of each thin wall, edges where the view ends, as in the scan.
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : scene_W) centroid_W += p / static_cast<double>(scene_W.size());
  const double range = (sensor_W - centroid_W).norm();
  const Eigen::Vector3d centre_M = mesh.Bounds().center();
  const collision::RayCaster caster(mesh);
  const Judge judge(scene_W, surface, caster, sensor_W, params.inlier_distance);

  const std::vector<Fit> coarse =
      CoarseFits(surface, caster, judge, {scene, scene_features}, centre_M, range, params);
  if (coarse.empty()) {
    result.reason = "no side of the part matches the scene";
    return result;
  }

  // Fine: the most promising coarse poses refined by ICP, and judged again. A part sinking
  // below the supporting plane is not where it lies.
  std::vector<Fit> promising = coarse;
  std::sort(promising.begin(), promising.end(),
            [](const Fit& a, const Fit& b) { return a.score > b.score; });
  promising.resize(std::min<std::size_t>(promising.size(), kRefined));
  Refiner refine(scene_W, surface, mesh, params.inlier_distance);
  Fit best;
  bool any = false;
  for (const Fit& candidate : promising) {
    const Fit fit = judge(refine(candidate.X_WM));
    if (fit.sunk > params.inlier_distance) continue;
    if (!any || fit.score > best.score) best = fit, any = true;
  }
  if (!any) {
    result.reason = "every fit sinks the part more than " + Millimetres(params.inlier_distance) +
                    " below the supporting plane";
    return result;
  }
  return Judged(best, params);
}

}  // namespace ge::scene::internal
