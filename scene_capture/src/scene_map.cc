#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "scene_map_impl.h"

namespace ge::scene {
namespace internal {
namespace {

// OctoMap's tree depth: leaves at depth 16 hold one finest voxel each.
constexpr int kTreeDepth = 16;

// Walks one node of the .bt stream as OctoMap's readBinaryNode does: two bytes of eight
// 2-bit child codes (01 occupied leaf, 10 free leaf, 11 inner node, 00 none), then the
// inner children in order. Counts the nodes; false when the bytes run out or go too deep.
bool WalkNode(const std::string& bytes, std::size_t* at, int depth, std::uint64_t* nodes) {
  if (*at > bytes.size() || bytes.size() - *at < 2) return false;
  const auto low = static_cast<unsigned char>(bytes[*at]);
  const auto high = static_cast<unsigned char>(bytes[*at + 1]);
  *at += 2;
  const unsigned codes = low | (high << 8);
  for (int child = 0; child < 8; ++child) {
    const unsigned code = (codes >> (2 * child)) & 3u;
    if (code == 0) continue;
    ++*nodes;
    if (code != 3) continue;
    if (depth + 1 >= kTreeDepth) return false;  // a leaf-level node cannot have children
    if (!WalkNode(bytes, at, depth + 1, nodes)) return false;
  }
  return true;
}

}  // namespace

VoxelCounts CountVoxels(const octomap::OcTree& tree) {
  VoxelCounts counts;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const std::int64_t voxels = std::int64_t{1} << (3 * (kTreeDepth - it.getDepth()));
    (tree.isNodeOccupied(*it) ? counts.occupied : counts.free) += voxels;
  }
  return counts;
}

BinaryTreeHeader ValidateBinaryTree(const std::string& path, const std::string& bytes) {
  const auto fail = [&](const std::string& reason) -> void {
    throw InputError(path + ": " + reason);
  };
  std::istringstream in(bytes);
  std::string line;
  if (!std::getline(in, line) || line.rfind("# Octomap OcTree binary file", 0) != 0) {
    fail("not an OctoMap .bt file (its first line must be '# Octomap OcTree binary file')");
  }
  std::string id;
  double resolution = 0;
  std::uint64_t size = 0;
  bool has_size = false, has_data = false;
  while (!has_data && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "id") {
      fields >> id;
    } else if (key == "size") {
      has_size = static_cast<bool>(fields >> size);
    } else if (key == "res") {
      fields >> resolution;
    } else if (key == "data" && line == "data") {
      has_data = true;
    } else {
      fail("unknown header line '" + line + "'");
    }
  }
  if (!has_data) fail("truncated header (no 'data' line)");
  if (id != "OcTree") fail("tree type '" + id + "' is not OcTree");
  if (!(resolution > 0)) fail("resolution (" + std::to_string(resolution) + ") must be positive");
  if (!has_size) fail("the header has no node count ('size')");
  if (size > kMaxMapNodes) {
    fail("the header's size (" + std::to_string(size) + ") must be at most " +
         std::to_string(kMaxMapNodes) + ", the nodes a map may hold");
  }
  // No byte after the data line: tellg() is -1 at the end of the stream.
  const std::streamoff data_offset = in.tellg();
  BinaryTreeHeader header{resolution, size,
                          data_offset < 0 ? bytes.size() : static_cast<std::size_t>(data_offset)};
  if (size == 0) return header;
  std::size_t at = header.data_offset;
  std::uint64_t nodes = 1;  // the root
  if (!WalkNode(bytes, &at, 0, &nodes)) fail("truncated or corrupt node data");
  if (nodes != size) {
    fail("the header announces " + std::to_string(size) + " nodes, the data holds " +
         std::to_string(nodes));
  }
  return header;
}

}  // namespace internal

SceneMap::SceneMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SceneMap::~SceneMap() = default;
SceneMap::SceneMap(SceneMap&&) noexcept = default;
SceneMap& SceneMap::operator=(SceneMap&&) noexcept = default;

SceneMap SceneMap::Load(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::path(path).extension() != ".bt") {
    throw InputError(path + ": not a .bt file (an OctoMap binary tree is expected)");
  }
  const std::uint64_t file_bytes = fs::file_size(path, ec);
  if (!ec && file_bytes > internal::kMaxMapFileBytes) {
    throw InputError(path + ": its " + std::to_string(file_bytes) + " bytes are over the " +
                     std::to_string(internal::kMaxMapFileBytes) + " a .bt file may have");
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << file.rdbuf();
  if (!file) throw InputError(path + ": cannot be read");
  const std::string bytes = buffer.str();
  const internal::BinaryTreeHeader header = internal::ValidateBinaryTree(path, bytes);

  // The node data only: OctoMap's readBinary() would print its progress to stderr.
  auto impl = std::make_unique<Impl>(header.resolution);
  if (header.size > 0) {
    std::istringstream in(bytes.substr(header.data_offset));
    impl->tree.OccupancyOcTreeBase<octomap::OcTreeNode>::readBinaryData(in);
  }
  GE_DEMAND(impl->tree.size() == header.size);
  return SceneMap(std::move(impl));
}

void SceneMap::Save(const std::string& path) const {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    // OctoMap's header, then its node data (its writeBinary() prints to stderr).
    const octomap::OcTree& tree = impl_->tree;
    char resolution[32];
    const auto end =
        std::to_chars(resolution, resolution + sizeof(resolution), tree.getResolution());
    out << "# Octomap OcTree binary file\n"
        << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
        << std::string(resolution, end.ptr) << "\ndata\n";
    tree.OccupancyOcTreeBase<octomap::OcTreeNode>::writeBinaryData(out);
    if (!out || !out.flush()) {
      std::remove(temporary.c_str());
      throw InputError(path +
                       ": cannot write the map (check the directory exists and is "
                       "writable)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot write the map (" + ec.message() + ")");
  }
}

double SceneMap::resolution() const { return impl_->tree.getResolution(); }

OccupancyMap SceneMap::Occupied(const std::string& source) const {
  OccupancyMap map;
  map.source = source;
  map.resolution = impl_->tree.getResolution();
  const octomap::OcTree& tree = impl_->tree;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    map.cells.push_back({Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize()});
  }
  return map;
}

}  // namespace ge::scene
