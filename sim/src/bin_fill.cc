#include "ge/sim/bin_fill.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "bullet_shapes.h"
#include "episode_world.h"
#include "ge/core/content_cache.h"
#include "ge/core/hash.h"
#include "ge/core/random.h"
#include "ge/sim/convex_decomposition.h"
#include "model_data.h"

namespace ge::sim {
namespace {

using internal::BodySpec;

// Changes whenever the way a bin is filled does, so that old cache entries are not read.
constexpr std::uint64_t kFillVersion = 4;
constexpr std::uint64_t kDropStream = 0xb1;

void HashMesh(Fnv1a* h, const TriangleMesh& mesh) {
  h->AddValue(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) h->Add(v.data(), sizeof(double) * 3);
  h->AddValue(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) h->Add(t.data(), sizeof(int) * 3);
}

void HashPose(Fnv1a* h, const Eigen::Isometry3d& X) {
  h->Add(X.matrix().data(), sizeof(double) * 16);
}

// Everything a fill depends on.
std::uint64_t FillKey(const TaskSpec& task, std::uint64_t seed) {
  const BinSpec& bin = *task.bin;
  const ObjectModel& part = task.object;
  const SimParams& p = task.simulation;
  Fnv1a h;
  for (std::uint64_t v : {kFillVersion, seed, static_cast<std::uint64_t>(bin.fill.count)}) {
    h.AddValue(v);
  }
  HashMesh(&h, part.mesh);
  for (double v :
       {part.mass, part.friction, part.torque_radius, bin.fill.drop_height, bin.fill.settle_time,
        p.time_step, p.rest_speed, p.contact_threshold, p.collision_margin, p.rolling_friction}) {
    h.AddValue(v);
  }
  h.AddValue(p.solver_iterations);
  h.Add(part.mass_properties.com.data(), sizeof(double) * 3);
  h.Add(part.mass_properties.inertia.data(), sizeof(double) * 9);
  h.Add(bin.params.inner.data(), sizeof(double) * 3);
  HashPose(&h, bin.X_WB);
  const Environment& env = task.environment;
  for (const Plane& plane : env.planes) {
    h.Add(plane.normal.data(), sizeof(double) * 3);
    h.AddValue(plane.offset);
  }
  for (const Box& box : env.boxes) {
    h.Add(box.size.data(), sizeof(double) * 3);
    HashPose(&h, box.X_WB);
  }
  for (const StaticMesh& mesh : env.meshes) {
    HashMesh(&h, mesh.mesh);
    HashPose(&h, mesh.X_WM);
  }
  return h.value();
}

// A cache entry: "bin-fill 1 <key> <parts> <simulated time> <penetration>", then one line
// per part: its 3 x 4 pose matrix, row by row, every number as %.17g, so that it reads back
// bit for bit.
std::string Serialize(std::uint64_t key, const BinFill& fill) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "bin-fill %llu %016llx %zu %.17g %.17g\n",
                static_cast<unsigned long long>(kFillVersion), static_cast<unsigned long long>(key),
                fill.X_WO.size(), fill.simulated_time, fill.deepest_penetration);
  out += line;
  for (const Eigen::Isometry3d& X : fill.X_WO) {
    for (int r = 0; r < 3; ++r) {
      const auto& m = X.matrix();
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g%c", m(r, 0), m(r, 1), m(r, 2),
                    m(r, 3), r < 2 ? ' ' : '\n');
      out += line;
    }
  }
  return out;
}

std::optional<BinFill> Deserialize(const std::string& bytes, std::uint64_t key, std::size_t parts) {
  std::istringstream in(bytes);
  std::string magic, key_text;
  std::uint64_t version = 0;
  std::size_t count = 0;
  BinFill fill;
  if (!(in >> magic >> version >> key_text >> count >> fill.simulated_time >>
        fill.deepest_penetration) ||
      magic != "bin-fill" || version != kFillVersion || count != parts ||
      std::strtoull(key_text.c_str(), nullptr, 16) != key) {
    return std::nullopt;
  }
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (!(in >> X.matrix()(r, c)) || !std::isfinite(X.matrix()(r, c))) return std::nullopt;
      }
    }
    const Eigen::Matrix3d R = X.linear();
    if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0) return std::nullopt;
    fill.X_WO.push_back(X);
  }
  std::string rest;
  if (in >> rest) return std::nullopt;
  return fill;
}

// A rotation drawn uniformly (Shoemake's method) from three uniform numbers.
Eigen::Matrix3d UniformRotation(Rng* rng) {
  const double u1 = rng->Uniform(), u2 = 2 * M_PI * rng->Uniform(), u3 = 2 * M_PI * rng->Uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3))
      .normalized()
      .toRotationMatrix();
}

// Where the next part starts, in the world: over the floor where it fits, at drop_height or
// clear of the highest part so far, whichever is higher.
Eigen::Isometry3d DropPose(const BinSpec& bin, const ObjectModel& part,
                           const std::vector<Eigen::Isometry3d>& pile, Rng* rng) {
  const Eigen::AlignedBox3d bounds = part.mesh.Bounds();
  const double radius = bounds.sizes().norm() / 2;
  const Eigen::Vector3d centre_O = bounds.center();
  double z = bin.fill.drop_height;
  for (const Eigen::Isometry3d& X_WO : pile) {
    z = std::max(z, (bin.X_WB.inverse() * (X_WO * centre_O)).z() + 2 * radius + 0.005);
  }
  Eigen::Vector3d centre_B(0, 0, z);
  for (int axis = 0; axis < 2; ++axis) {
    const double room = std::max(0.0, bin.params.inner[axis] / 2 - radius);
    centre_B[axis] = rng->Uniform(-room, room);
  }
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();
  X_BO.linear() = UniformRotation(rng);
  X_BO.translation() = centre_B - X_BO.linear() * centre_O;
  return bin.X_WB * X_BO;
}

// The deepest contact now in `w` between any two of its bodies (m, >= 0).
double DeepestContact(internal::EpisodeWorld& w) {
  w.world.performDiscreteCollisionDetection();
  double deepest = 0;
  btDispatcher* dispatcher = w.world.getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      deepest = std::max(deepest, -static_cast<double>(manifold->getContactPoint(k).getDistance()));
    }
  }
  return deepest;
}

BinFill Drop(const TaskSpec& task, std::uint64_t seed, const std::string& cache_dir) {
  const BinSpec& bin = *task.bin;
  internal::UseGeometricMeanFriction();
  SimModel::Data d;
  d.params = task.simulation;
  d.environment = task.environment;
  d.environment.map = {};
  const BodySpec spec = internal::MakeBodySpec(
      task.object, DecomposeConvex(task.object.mesh, DecompositionParams{}, cache_dir));
  d.object = spec;
  Rng rng(seed, kDropStream);
  BinFill fill;
  for (std::int64_t k = 0; k < bin.fill.count; ++k) {
    fill.X_WO.push_back(DropPose(bin, task.object, fill.X_WO, &rng));
    // A fresh world for every drop: the part, then the neighbours, in the order dropped.
    d.X_WO_rest = fill.X_WO.front();
    d.neighbours.assign(fill.X_WO.size() - 1, spec);
    d.X_WN.assign(fill.X_WO.begin() + 1, fill.X_WO.end());
    const internal::WorkspaceShapes shapes(d);
    internal::EpisodeWorld w(d, shapes);
    const int steps = internal::StepUntilStill(
        &w, std::vector<const BodySpec*>(fill.X_WO.size(), &spec), d.params, bin.fill.settle_time);
    fill.simulated_time += steps * d.params.time_step;
    if (steps < 0) {
      char what[240];
      std::snprintf(what, sizeof what,
                    "%s: bin: the pile did not come to rest within bin.fill.settle_time (%g s) "
                    "of dropping part %lld of %lld",
                    bin.location.c_str(), bin.fill.settle_time, static_cast<long long>(k) + 1,
                    static_cast<long long>(bin.fill.count));
      throw InputError(what);
    }
    for (std::size_t i = 0; i < fill.X_WO.size(); ++i) {
      fill.X_WO[i] = internal::FromBt(w.free_bodies[i]->getWorldTransform()) * spec.X_OP.inverse();
    }
    if (k + 1 == bin.fill.count) fill.deepest_penetration = DeepestContact(w);
  }
  return fill;
}

}  // namespace

BinFill FillBin(const TaskSpec& task, std::uint64_t seed, const std::string& cache_dir) {
  GE_DEMAND(task.bin.has_value());
  const auto start = std::chrono::steady_clock::now();
  const ContentCache cache(cache_dir, {"", "bin-", ".txt"});
  const std::uint64_t key = FillKey(task, seed);
  const auto parts = static_cast<std::size_t>(task.bin->fill.count);
  std::optional<BinFill> fill;
  if (const std::optional<std::string> bytes = cache.Read(key))
    fill = Deserialize(*bytes, key, parts);
  if (fill) {
    fill->from_cache = true;
  } else {
    fill = Drop(task, seed, cache_dir);
    cache.Write(key, Serialize(key, *fill));
  }
  fill->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return *std::move(fill);
}

}  // namespace ge::sim
