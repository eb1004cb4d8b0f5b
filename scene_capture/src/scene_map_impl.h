#pragma once

#include <octomap/OcTree.h>

#include <cstdint>
#include <string>

#include "ge/scene_capture/scene_capture.h"

namespace ge::scene {

/// The OctoMap tree behind a SceneMap, kept at maximum likelihood (as a .bt file holds it),
/// so that a captured map and the same map loaded back give the same leaves.
class SceneMap::Impl {
 public:
  explicit Impl(double resolution) : tree(resolution) {}
  octomap::OcTree tree;
};

namespace internal {

struct VoxelCounts {
  std::int64_t occupied{0};  // at the finest resolution
  std::int64_t free{0};
};
VoxelCounts CountVoxels(const octomap::OcTree& tree);

/// The most nodes a .bt file may hold (OctoMap keeps some 24 bytes each, ~1.2 GB), and the
/// largest .bt file read: at 2 bytes an inner node, the most nodes take some 100 MB.
constexpr std::uint64_t kMaxMapNodes = 50'000'000;
constexpr std::uint64_t kMaxMapFileBytes = 2 * kMaxMapNodes + (1u << 20);

/// What the header of a .bt file says, and where its node data starts.
struct BinaryTreeHeader {
  double resolution{0};
  std::uint64_t size{0};  // nodes
  std::size_t data_offset{0};
};

/// Checks the bytes of a .bt file (header and the node stream, against truncation and
/// depth), so that OctoMap's reader, which checks neither, only sees a well-formed file.
/// Throws InputError("<path>: <reason>").
BinaryTreeHeader ValidateBinaryTree(const std::string& path, const std::string& bytes);

}  // namespace internal
}  // namespace ge::scene
