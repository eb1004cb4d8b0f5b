#include "ge/grasp/sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/core/parallel.h"
#include "ge/core/random.h"

namespace ge::grasp {
namespace {

// Hits nearer than this (m) are the start point's own surface.
constexpr double kMinChord = 1e-9;

enum class Draw { kAccepted, kNoExit, kNotOpposed, kTooWide, kOutsideCone };

// Picks triangles with probability proportional to their area.
class AreaSampler {
 public:
  explicit AreaSampler(const TriangleMesh& mesh) : mesh_(mesh) {
    double total = 0;
    cumulative_.reserve(mesh.triangles.size());
    for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
      total += mesh.Area(t);
      cumulative_.push_back(total);
    }
  }

  // A uniform point on the surface and the index of its triangle.
  std::pair<Eigen::Vector3d, int> Sample(Rng* rng) const {
    const double u = rng->Uniform() * cumulative_.back();
    const int t = static_cast<int>(std::min<size_t>(
        std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin(),
        cumulative_.size() - 1));
    // Uniform in the triangle: fold the unit square onto it.
    double a = rng->Uniform(), b = rng->Uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3i& f = mesh_.triangles[t];
    const Eigen::Vector3d& v0 = mesh_.vertices[f[0]];
    return {v0 + a * (mesh_.vertices[f[1]] - v0) + b * (mesh_.vertices[f[2]] - v0), t};
  }

 private:
  const TriangleMesh& mesh_;
  std::vector<double> cumulative_;
};

// Two unit vectors completing y to a right-handed orthonormal basis, fixed for each y.
std::pair<Eigen::Vector3d, Eigen::Vector3d> Perpendiculars(const Eigen::Vector3d& y) {
  int least = 0;
  y.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d u = y.cross(Eigen::Vector3d::Unit(least)).normalized();
  return {u, y.cross(u)};
}

struct Sampler {
  const TriangleMesh& mesh;
  const collision::RayCaster& caster;
  const AreaSampler& area;
  Eigen::Matrix3d R_WO;
  ApproachSpec approach;
  SamplerParams params;
  double max_opening;
  std::uint64_t seed;

  Draw Run(std::int64_t draw, GraspRecord* out) const {
    Rng rng(seed, static_cast<std::uint64_t>(draw));
    const auto [p1, t1] = area.Sample(&rng);
    const Eigen::Vector3d n1 = mesh.Normal(t1);
    const double roll = rng.Uniform(0, 2 * M_PI);  // drawn always: fixed stream layout

    // The first exit point of the ray into the part against the normal.
    std::vector<collision::RayHit> hits;
    caster.CastAll(p1, -n1, kMinChord, std::numeric_limits<double>::infinity(), &hits);
    const collision::RayHit* exit = nullptr;
    for (const collision::RayHit& hit : hits) {
      if (hit.triangle == t1) continue;
      // The nearest other face must be an exit; an entering one means the ray slipped
      // out of the part through an edge.
      if (mesh.Normal(hit.triangle).dot(-n1) > 0) exit = &hit;
      break;
    }
    if (exit == nullptr) return Draw::kNoExit;
    const Eigen::Vector3d n2 = mesh.Normal(exit->triangle);
    if (AngleBetween(n2, -n1) > params.normal_tolerance) return Draw::kNotOpposed;
    if (exit->t > max_opening) return Draw::kTooWide;

    // G: +y from contact 2 to contact 1 (that is n1), +z the approach, rolled about y.
    const Eigen::Vector3d y = n1;
    const auto [u, v] = Perpendiculars(y);
    const Eigen::Vector3d z = std::cos(roll) * u + std::sin(roll) * v;
    if (AngleBetween(R_WO * z, approach.direction) > approach.cone_angle) {
      return Draw::kOutsideCone;
    }
    out->id = draw;
    out->p_O1 = p1;
    out->n_O1 = n1;
    out->p_O2 = p1 - exit->t * n1;
    out->n_O2 = n2;
    out->width = exit->t;
    out->X_OG.linear() << y.cross(z), y, z;
    out->X_OG.translation() = 0.5 * (out->p_O1 + out->p_O2);
    return Draw::kAccepted;
  }
};

}  // namespace

SampleSet SampleGrasps(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                       const ApproachSpec& approach, const SamplerParams& params,
                       double max_opening, std::uint64_t seed, int threads,
                       const TargetChecker* checker) {
  GE_DEMAND(params.IsValid() && (checker || !params.CountsTargets()));
  const collision::RayCaster caster(object.mesh);
  const AreaSampler area(object.mesh);
  const Sampler sampler{object.mesh, caster, area,        X_WO.linear(),
                        approach,    params, max_opening, seed};
  SampleSet set;
  SamplerCounts& c = set.counts;
  const std::int64_t& counted = params.CountsTargets() ? c.targets : c.accepted;
  const std::int64_t budget = params.n * params.max_draws_per_sample;
  // Draws run in parallel batches; they are scanned in order and the scan stops at the n-th
  // counted grasp, so the result does not depend on the batch size either.
  const std::int64_t batch = std::max<std::int64_t>(4096, params.n);
  std::vector<Draw> verdicts;
  std::vector<char> free;
  std::vector<GraspRecord> grasps;
  for (std::int64_t first = 0; first < budget && counted < params.n; first += batch) {
    const std::int64_t n = std::min(batch, budget - first);
    verdicts.assign(n, Draw::kNoExit);
    free.assign(n, 0);
    grasps.resize(n);
    ParallelFor(0, n, threads, [&](std::int64_t i) {
      verdicts[i] = sampler.Run(first + i, &grasps[i]);
      free[i] = verdicts[i] == Draw::kAccepted && checker && !checker->Collides(grasps[i]);
    });
    for (std::int64_t i = 0; i < n && counted < params.n; ++i) {
      ++c.draws;
      switch (verdicts[i]) {
        case Draw::kAccepted:
          ++c.accepted;
          set.grasps.push_back(grasps[i]);
          if (free[i]) {
            ++c.targets;
            set.targets.push_back(grasps[i]);
          }
          break;
        case Draw::kNoExit:
          ++c.no_exit;
          break;
        case Draw::kNotOpposed:
          ++c.not_opposed;
          break;
        case Draw::kTooWide:
          ++c.too_wide;
          break;
        case Draw::kOutsideCone:
          ++c.outside_cone;
          break;
      }
    }
  }
  set.exhausted = counted < params.n;
  return set;
}

}  // namespace ge::grasp
