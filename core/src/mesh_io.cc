#include "ge/core/mesh_io.h"

#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/file_header.h"

namespace ge {
namespace {

// Undirected edge key and the triangles that use it, with the direction they run in.
using Edge = std::pair<int, int>;
struct EdgeUse {
  int forward{0};   // uses from the lower to the higher vertex index
  int backward{0};  // uses the other way
};

std::map<Edge, EdgeUse> CountEdges(const TriangleMesh& mesh) {
  std::map<Edge, EdgeUse> edges;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      EdgeUse& use = edges[{std::min(a, b), std::max(a, b)}];
      (a < b ? use.forward : use.backward)++;
    }
  }
  return edges;
}

// The triangles whose new edges are shortest in all that close the loop (a minimum-weight
// triangulation: dynamic programming over the loop's vertex intervals), as (loop[i],
// loop[m], loop[j]) with i < m < j: they follow the loop's direction. A fan from the
// centroid closed a slit with slivers from its middle to its far ends, between which the
// sampler found grasps under 1 mm wide; the shortest edges zip the slit's sides together
// instead. (Least area would not do: every triangulation of a flat hole has the same area.)
bool FillLoop(const std::vector<int>& loop, const std::map<Edge, EdgeUse>& edges,
              TriangleMesh* mesh) {
  const int n = static_cast<int>(loop.size());
  // A chord that is already an edge of the mesh would give that edge a third triangle.
  auto taken = [&](int i, int j) {
    return j - i > 1 && !(i == 0 && j == n - 1) &&
           edges.count({std::min(loop[i], loop[j]), std::max(loop[i], loop[j])}) > 0;
  };
  auto length = [&](int i, int j) {
    return (mesh->vertices[loop[j]] - mesh->vertices[loop[i]]).norm();
  };
  // cost[i][j]: the least length of chords closing loop[i..j] behind the chord (i, j);
  // apex[i][j]: the third vertex of the triangle on that chord.
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, 0.0));
  std::vector<std::vector<int>> apex(n, std::vector<int>(n, -1));
  for (int span = 2; span < n; ++span) {
    for (int i = 0; i + span < n; ++i) {
      const int j = i + span;
      double best = std::numeric_limits<double>::infinity();
      for (int m = i + 1; m < j; ++m) {
        const double c = cost[i][m] + cost[m][j];
        if (c < best) {
          best = c;
          apex[i][j] = m;
        }
      }
      cost[i][j] = best + (taken(i, j) ? std::numeric_limits<double>::infinity() : length(i, j));
    }
  }
  if (!std::isfinite(cost[0][n - 1])) return false;  // every closure reuses an edge
  std::vector<std::pair<int, int>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int m = apex[i][j];
    mesh->triangles.emplace_back(loop[i], loop[m], loop[j]);
    todo.push_back({i, m});
    todo.push_back({m, j});
  }
  return true;
}

// Longer loops are closed by a fan: the programme takes O(n^3) time, ~1 s at this length.
constexpr size_t kMaxFilledLoop = 1000;

// Closes each boundary loop: by shortest edges, or a loop longer than kMaxFilledLoop (or one
// that cannot be closed without reusing an edge) by a fan from its centroid. The loops run along
// the boundary edges in the direction opposite to their one triangle, so the closure's winding
// matches its neighbours'.
int CapHoles(const std::map<Edge, EdgeUse>& edges, TriangleMesh* mesh) {
  // boundary vertex -> following vertices of its loop (a pinch vertex has two)
  std::map<int, std::vector<int>> next;
  for (const auto& [edge, use] : edges) {
    if (use.forward + use.backward != 1) continue;
    // The triangle runs first->second when forward; the cap must run the other way.
    if (use.forward == 1) {
      next[edge.second].push_back(edge.first);
    } else {
      next[edge.first].push_back(edge.second);
    }
  }
  int loops = 0;
  auto cap = [&](const std::vector<int>& loop) {
    if (loop.size() < 3) return;
    ++loops;
    if (loop.size() <= kMaxFilledLoop && FillLoop(loop, edges, mesh)) return;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i : loop) centroid += mesh->vertices[i];
    centroid /= static_cast<double>(loop.size());
    const int c = static_cast<int>(mesh->vertices.size());
    mesh->vertices.push_back(centroid);
    for (size_t i = 0; i < loop.size(); ++i) {
      mesh->triangles.emplace_back(loop[i], loop[(i + 1) % loop.size()], c);
    }
  };
  while (!next.empty()) {
    // Walk the boundary; whenever the path comes back to a vertex on it, the stretch since
    // then is a simple loop. Splitting there keeps a pinch vertex (two loops touching) from
    // making one figure-of-eight cap whose spokes would be non-manifold.
    std::vector<int> path{next.begin()->first};
    std::map<int, size_t> position{{path[0], 0}};
    for (;;) {
      auto it = next.find(path.back());
      if (it == next.end()) break;  // an open chain: cannot happen on a manifold boundary
      const int w = it->second.back();
      it->second.pop_back();
      if (it->second.empty()) next.erase(it);
      const auto seen = position.find(w);
      if (seen == position.end()) {
        position[w] = path.size();
        path.push_back(w);
        continue;
      }
      cap(std::vector<int>(path.begin() + static_cast<long>(seen->second), path.end()));
      for (size_t i = seen->second + 1; i < path.size(); ++i) position.erase(path[i]);
      path.resize(seen->second + 1);
      if (path.size() == 1 && !next.count(path[0])) break;
    }
  }
  return loops;
}

// Checks what a mesh file's size and header say before Assimp reads it: its parsers trust
// a PLY header (and hung on a malformed one) and a binary STL's triangle count.
void CheckMeshFile(const std::string& path) {
  const SourceLocation at{path};
  std::error_code ec;
  const std::uint64_t bytes = std::filesystem::file_size(path, ec);
  if (bytes > kMaxMeshFileBytes) {
    ThrowInputError(at, "the file's " + std::to_string(bytes) + " bytes are over the " +
                            std::to_string(kMaxMeshFileBytes) + " a mesh file may have");
  }
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, sizeof(head));
  // Assimp reads a file as PLY by its name or its first word: so do we.
  if (LowerExtension(path) == ".ply" || std::string(head, 3) == "ply") {
    const std::string what = "the most a mesh may hold";
    CheckPlyHeader(path, {{"vertex", kMaxMeshTriangles, what}, {"face", kMaxMeshTriangles, what}});
  } else if (LowerExtension(path) == ".stl" && in.gcount() == sizeof(head) &&
             std::string(head, 5) != "solid") {
    // A binary STL: 80 bytes, the count of triangles, then 50 bytes each.
    std::uint32_t triangles = 0;
    std::memcpy(&triangles, head + 80, 4);
    if (triangles > kMaxMeshTriangles) {
      ThrowInputError(at, "its binary STL header gives " + std::to_string(triangles) +
                              " triangles; at most " + std::to_string(kMaxMeshTriangles) +
                              " are read");
    }
  }
}

void FlipAll(TriangleMesh* mesh) {
  for (Eigen::Vector3i& f : mesh->triangles) std::swap(f[1], f[2]);
}

}  // namespace

TriangleMesh CleanMesh(const TriangleMesh& raw, double tolerance, HolePolicy holes,
                       MeshReport* report) {
  MeshReport local;
  MeshReport& r = report ? *report : local;
  r = MeshReport{};
  r.input_triangles = static_cast<int>(raw.triangles.size());

  // Weld on a grid of cell `tolerance`: vertices that STL repeats per facet become one.
  TriangleMesh mesh;
  std::map<std::array<long long, 3>, int> cell_to_vertex;
  std::vector<int> remap(raw.vertices.size());
  for (size_t i = 0; i < raw.vertices.size(); ++i) {
    const Eigen::Vector3d& v = raw.vertices[i];
    const std::array<long long, 3> key{std::llround(v.x() / tolerance),
                                       std::llround(v.y() / tolerance),
                                       std::llround(v.z() / tolerance)};
    auto [it, inserted] = cell_to_vertex.try_emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(v);
    remap[i] = it->second;
  }
  for (const Eigen::Vector3i& f : raw.triangles) {
    const Eigen::Vector3i g(remap[f[0]], remap[f[1]], remap[f[2]]);
    const bool repeated = g[0] == g[1] || g[1] == g[2] || g[0] == g[2];
    const double twice_area = (mesh.vertices[g[1]] - mesh.vertices[g[0]])
                                  .cross(mesh.vertices[g[2]] - mesh.vertices[g[0]])
                                  .norm();
    if (repeated || !(twice_area > tolerance * tolerance)) {
      ++r.degenerate_removed;
      continue;
    }
    mesh.triangles.push_back(g);
  }

  std::map<Edge, EdgeUse> edges = CountEdges(mesh);
  for (const auto& [edge, use] : edges) {
    const int uses = use.forward + use.backward;
    if (uses == 1) ++r.boundary_edges;
    if (uses > 2) ++r.non_manifold_edges;
    if (uses == 2 && use.forward != 1) ++r.inconsistent_edges;
  }
  if (r.boundary_edges > 0 && holes == HolePolicy::kCap && r.non_manifold_edges == 0 &&
      r.inconsistent_edges == 0) {
    r.holes_capped = CapHoles(edges, &mesh);
  }
  if (r.inconsistent_edges == 0 && mesh.SignedVolume() < 0) {
    FlipAll(&mesh);
    r.flipped_inside_out = true;
  }
  return mesh;
}

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options, MeshReport* report) {
  const SourceLocation at{path};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError(at, "mesh file not found");
  CheckMeshFile(path);
  Assimp::Importer importer;
  // No post-processing: Assimp's joiner compares normals too, so we weld by position
  // ourselves and derive normals from the winding; and its triangulation failed an assertion
  // (an abort) on a garbled PLY, so polygons are fanned here.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr) {
    ThrowInputError(at, std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  TriangleMesh raw;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const int base = static_cast<int>(raw.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      const Eigen::Vector3d q = options.scale * Eigen::Vector3d(p.x, p.y, p.z);
      if (!q.allFinite()) ThrowInputError(at, "mesh has a non-finite vertex coordinate");
      raw.vertices.push_back(q);
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines carry no surface
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= in->mNumVertices) {
          ThrowInputError(at, "face " + std::to_string(f) + " names vertex " +
                                  std::to_string(face.mIndices[k]) + ", but the mesh has " +
                                  std::to_string(in->mNumVertices) + " vertices");
        }
      }
      const auto vertex = [&](unsigned k) { return base + static_cast<int>(face.mIndices[k]); };
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        raw.triangles.emplace_back(vertex(0), vertex(k), vertex(k + 1));
      }
    }
  }
  if (raw.triangles.size() > kMaxMeshTriangles || raw.vertices.size() > kMaxMeshTriangles) {
    ThrowInputError(at, "mesh holds " + std::to_string(raw.triangles.size()) + " triangles and " +
                            std::to_string(raw.vertices.size()) + " vertices; at most " +
                            std::to_string(kMaxMeshTriangles) + " of each are read");
  }
  MeshReport local;
  MeshReport& r = report ? *report : local;
  const Eigen::AlignedBox3d bounds = [&] {
    Eigen::AlignedBox3d b;
    for (const Eigen::Vector3d& v : raw.vertices) b.extend(v);
    return b;
  }();
  // Weld at a millionth of the part's size: far below any feature, far above rounding.
  const double tolerance =
      raw.vertices.empty() ? 1e-9 : std::max(1e-9, 1e-6 * bounds.diagonal().norm());
  TriangleMesh mesh = CleanMesh(raw, tolerance, options.holes, &r);
  if (mesh.empty()) {
    ThrowInputError(at, "mesh has no (non-degenerate) triangles");
  }
  if (r.non_manifold_edges > 0) {
    ThrowInputError(at, "mesh is non-manifold: " + std::to_string(r.non_manifold_edges) +
                            " edges are shared by more than two triangles");
  }
  if (r.inconsistent_edges > 0) {
    ThrowInputError(at, "mesh winding is inconsistent: " + std::to_string(r.inconsistent_edges) +
                            " edges are traversed the same way by both of their triangles");
  }
  if (r.boundary_edges > 0 && r.holes_capped == 0) {
    ThrowInputError(at, "mesh is open: " + std::to_string(r.boundary_edges) +
                            " boundary edges (set `holes: cap` in the object file to close them)");
  }
  return mesh;
}

std::string BinaryStl(const TriangleMesh& mesh, double scale) {
  std::string out(80, '\0');
  const std::string header = "gripper-eval";
  out.replace(0, header.size(), header);
  const auto put = [&out](const auto& value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  put(static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = scale * mesh.vertices[t[0]];
    const Eigen::Vector3d b = scale * mesh.vertices[t[1]];
    const Eigen::Vector3d c = scale * mesh.vertices[t[2]];
    for (const Eigen::Vector3d& v : {Eigen::Vector3d((b - a).cross(c - a).normalized()), a, b, c}) {
      for (int k = 0; k < 3; ++k) put(static_cast<float>(v[k]));
    }
    put(std::uint16_t{0});
  }
  return out;
}

}  // namespace ge
