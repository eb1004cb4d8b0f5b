#include "ge/core/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// An ASCII STL of the given triangles, with all-zero facet normals like rotorcap.stl.
std::string AsciiStl(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(17);
  out << "solid test\n";
  for (const Eigen::Vector3i& f : mesh.triangles) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = mesh.vertices[f[k]];
      out << "vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid test\n";
  return out.str();
}

TEST(MeshIoTest, RotorCapWithZeroNormalsLoadsClosedAndOutward) {
  MeshReport report;
  const TriangleMesh mesh =
      LoadMesh(testing::SharedData("meshes/rotorcap.stl"), MeshLoadOptions{}, &report);
  EXPECT_EQ(mesh.triangles.size(), 684u);
  EXPECT_EQ(mesh.vertices.size(), 344u);
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.inconsistent_edges, 0);
  EXPECT_NEAR(mesh.SignedVolume(), 9.0955e-5, 1e-8);
  EXPECT_NEAR(mesh.Bounds().sizes().z(), 0.115, 1e-8);  // STL stores floats
}

TEST(MeshIoTest, OpenDoltMeshIsAnErrorUnlessCapped) {
  const std::string path = testing::SharedData("meshes/dolt_tthing.stl");
  EXPECT_THAT([&] { LoadMesh(path, MeshLoadOptions{}, nullptr); },
              ThrowsMessage<InputError>(
                  AllOf(HasSubstr("dolt_tthing.stl"), HasSubstr("414 boundary edges"))));
  MeshReport report;
  const TriangleMesh mesh = LoadMesh(path, {1.0, HolePolicy::kCap}, &report);
  EXPECT_EQ(report.boundary_edges, 414);
  EXPECT_EQ(report.holes_capped, 2);
  MeshReport again;
  CleanMesh(mesh, 1e-9, HolePolicy::kError, &again);
  EXPECT_TRUE(again.watertight()) << again.boundary_edges << " boundary edges left";
  EXPECT_EQ(again.inconsistent_edges, 0);
  EXPECT_GT(mesh.SignedVolume(), 5e-5);
}

// A 100 x 2 x 10 mm slot box without its top: each long side of the 2 mm wide opening has 51
// vertices. Each face is split along its length like the opening, wound outwards.
TriangleMesh OpenSlot() {
  constexpr int kSteps = 50;
  TriangleMesh mesh;
  auto vertex = [&](int i, int side, int top) {  // side 0: y = -1 mm, 1: y = +1 mm
    return 4 * i + 2 * side + top;
  };
  for (int i = 0; i <= kSteps; ++i) {
    for (int side = 0; side < 2; ++side) {
      for (int top = 0; top < 2; ++top) {
        mesh.vertices.emplace_back(0.1 * i / kSteps, side ? 0.001 : -0.001, top ? 0.01 : 0.0);
      }
    }
  }
  const Eigen::Vector3d centre(0.05, 0, 0.005);
  auto quad = [&](int a, int b, int c, int d) {  // wound so that its normal points outwards
    const Eigen::Vector3d& p = mesh.vertices[a];
    const Eigen::Vector3d n = (mesh.vertices[b] - p).cross(mesh.vertices[c] - p);
    if (n.dot(p - centre) < 0) std::swap(b, d);
    mesh.triangles.emplace_back(a, b, c);
    mesh.triangles.emplace_back(a, c, d);
  };
  for (int i = 0; i < kSteps; ++i) {
    for (int side = 0; side < 2; ++side) {  // the long walls
      quad(vertex(i, side, 0), vertex(i + 1, side, 0), vertex(i + 1, side, 1), vertex(i, side, 1));
    }
    quad(vertex(i, 0, 0), vertex(i + 1, 0, 0), vertex(i + 1, 1, 0), vertex(i, 1, 0));  // floor
  }
  for (int i : {0, kSteps}) {  // the end walls
    quad(vertex(i, 0, 0), vertex(i, 1, 0), vertex(i, 1, 1), vertex(i, 0, 1));
  }
  return mesh;
}

// A slot's opening is closed by triangles across it, from one side to the other: no new
// vertex, no edge longer than the diagonal of a 2 x 2 mm cell (a fan from the centroid
// reached 50 mm to the far ends), and the box's exact volume.
TEST(MeshIoTest, ASlotIsClosedAcrossItsWidth) {
  const TriangleMesh open = OpenSlot();
  MeshReport report;
  const TriangleMesh closed = CleanMesh(open, 1e-9, HolePolicy::kCap, &report);
  EXPECT_EQ(report.boundary_edges, 102);
  EXPECT_EQ(report.holes_capped, 1);
  EXPECT_EQ(closed.vertices.size(), open.vertices.size());
  MeshReport again;
  CleanMesh(closed, 1e-9, HolePolicy::kError, &again);
  EXPECT_TRUE(again.watertight());
  EXPECT_EQ(again.inconsistent_edges, 0);
  EXPECT_NEAR(closed.SignedVolume(), 0.1 * 0.002 * 0.01, 1e-12);
  double longest = 0;
  for (size_t t = open.triangles.size(); t < closed.triangles.size(); ++t) {
    const Eigen::Vector3i& f = closed.triangles[t];
    for (int k = 0; k < 3; ++k) {
      longest = std::max(longest, (closed.vertices[f[k]] - closed.vertices[f[(k + 1) % 3]]).norm());
    }
  }
  EXPECT_LE(longest, std::hypot(0.002, 0.002) + 1e-12);
}

TEST(MeshIoTest, BinaryStlObjAndPlyGiveTheSameBox) {
  const TriangleMesh box = MakeBoxMesh({0.1, 0.2, 0.3});
  testing::TempDir dir;
  std::ostringstream obj, ply;
  for (const auto& v : box.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : box.triangles)
    obj << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
  ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : box.vertices) ply << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : box.triangles) ply << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  for (const std::string& path :
       {dir.Write("box.stl", BinaryStl(box, 1.0)), dir.Write("box.obj", obj.str()),
        dir.Write("box.ply", ply.str())}) {
    MeshReport report;
    const TriangleMesh mesh = LoadMesh(path, MeshLoadOptions{}, &report);
    EXPECT_EQ(mesh.triangles.size(), 12u) << path;
    EXPECT_EQ(mesh.vertices.size(), 8u) << path;
    EXPECT_NEAR(mesh.SignedVolume(), 0.006, 1e-8) << path;
  }
}

TEST(MeshIoTest, ScaleConvertsMillimetres) {
  testing::TempDir dir;
  const std::string path = dir.Write("box_mm.stl", AsciiStl(MakeBoxMesh({100, 200, 300})));
  const TriangleMesh mesh = LoadMesh(path, {1e-3, HolePolicy::kError}, nullptr);
  EXPECT_NEAR(mesh.SignedVolume(), 0.006, 1e-12);
}

// What BinaryStl writes reads back as the same solid, in the file's units.
TEST(MeshIoTest, BinaryStlWritesWhatLoadMeshReadsBack) {
  const TriangleMesh box = MakeBoxMesh({0.1, 0.02, 0.005});
  const std::string bytes = BinaryStl(box, 1000);
  EXPECT_EQ(bytes.size(), 84u + 50u * 12u);
  testing::TempDir dir;
  const TriangleMesh mesh =
      LoadMesh(dir.Write("jaw.stl", bytes), {1e-3, HolePolicy::kError}, nullptr);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_NEAR(mesh.SignedVolume(), 1e-5, 1e-12);
  EXPECT_TRUE(mesh.Bounds().isApprox(box.Bounds(), 1e-6));
}

TEST(MeshIoTest, InsideOutMeshIsFlipped) {
  TriangleMesh box = MakeBoxMesh({1, 1, 1});
  for (Eigen::Vector3i& f : box.triangles) std::swap(f[1], f[2]);
  testing::TempDir dir;
  MeshReport report;
  const TriangleMesh mesh =
      LoadMesh(dir.Write("inverted.stl", AsciiStl(box)), MeshLoadOptions{}, &report);
  EXPECT_TRUE(report.flipped_inside_out);
  EXPECT_NEAR(mesh.SignedVolume(), 1.0, 1e-12);
}

TEST(MeshIoTest, InconsistentWindingIsAnError) {
  TriangleMesh box = MakeBoxMesh({1, 1, 1});
  std::swap(box.triangles[3][1], box.triangles[3][2]);
  testing::TempDir dir;
  const std::string path = dir.Write("bad.stl", AsciiStl(box));
  EXPECT_THAT([&] { LoadMesh(path, MeshLoadOptions{}, nullptr); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("bad.stl"), HasSubstr("inconsistent"))));
}

TEST(MeshIoTest, DegenerateTrianglesAreDroppedAndCounted) {
  TriangleMesh box = MakeBoxMesh({1, 1, 1});
  box.vertices.push_back(box.vertices[0]);
  box.triangles.emplace_back(0, 1, 8);  // repeats vertex 0 after welding
  testing::TempDir dir;
  MeshReport report;
  const TriangleMesh mesh =
      LoadMesh(dir.Write("degenerate.stl", AsciiStl(box)), MeshLoadOptions{}, &report);
  EXPECT_EQ(report.degenerate_removed, 1);
  EXPECT_EQ(mesh.triangles.size(), 12u);
}

TEST(MeshIoTest, EmptyAndMissingFilesNameThePath) {
  testing::TempDir dir;
  const std::string empty = dir.Write("empty.stl", "solid empty\nendsolid empty\n");
  EXPECT_THAT([&] { LoadMesh(empty, MeshLoadOptions{}, nullptr); },
              ThrowsMessage<InputError>(HasSubstr("empty.stl")));
  const std::string zero = dir.Write("zero.stl", "");
  EXPECT_THAT([&] { LoadMesh(zero, MeshLoadOptions{}, nullptr); },
              ThrowsMessage<InputError>(HasSubstr("zero.stl")));
  EXPECT_THAT([&] { LoadMesh(dir.Path("nope.stl"), MeshLoadOptions{}, nullptr); },
              ThrowsMessage<InputError>(AllOf(HasSubstr("nope.stl"), HasSubstr("not found"))));
}

// What a file's header claims is checked before Assimp reads it: its PLY parser hung on the
// first three files below (found by the mesh_ply fuzzer), and it allocates for a header's counts.
TEST(MeshIoTest, HeadersAreCheckedBeforeAssimpReadsThem) {
  testing::TempDir dir;
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n";
  std::string huge_stl(84, '\0');
  const std::uint32_t triangles = 4'000'000'000u;
  std::memcpy(&huge_stl[80], &triangles, 4);
  const std::pair<std::string, std::string> cases[] = {
      {dir.Write("hang.ply", ply + "element face 4\nproperty lis\nformat ascii 1.0\n"
                                   "end_header\n3 0 1 3\n3 0 3 2\n"),
       "hang.ply:6: 'property lis' is not a PLY header line here"},
      {dir.Write("garbled.ply",
                 "ply\xcd\xbe\xcd\xbe\nformat ascii 1.0\nelement vertex 4\npply\nend_header\n"),
       "garbled.ply:1: a PLY file starts with the line 'ply'"},
      // Assimp's triangulation failed an assertion and aborted on this one (mesh_ply fuzzer).
      {dir.Write("abort.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                 "property float y\nproperty float z\nelement face 4\nproperty list "
                 "uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                 "0 0 1 203 \n 1\n3 0 1 3\n3 1 3 2\n3 1 2 3\n"),
       "abort.ply:"},
      {dir.Write("cut.ply", ply + "property fpllo"),
       "cut.ply: the PLY header has no end_header line (in its first 10000 lines)"},
      // Vertex lines garbled so that a face names a vertex past the last: it was read out
      // of bounds (found by the mesh_ply fuzzer under ASan).
      {dir.Write("index.ply", ply + "property float y\nproperty float z\nelement face 4\n"
                                    "property list uchar int vertex_indices\nend_header\n0 0 0\n"
                                    "1 0 0'0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3(0 3 2\n3 1 2 4\n"),
       "index.ply: face 2 names vertex 4, but the mesh has 4 vertices"},
      {dir.Write("format.ply", ply + "format ascii 1.0\nend_header\n1 2 3\n"),
       "format.ply:5: 'format ascii 1.0' is not a PLY header line here"},
      {dir.Write("type.ply", ply + "property quad y\nend_header\n"),
       "type.ply:5: 'quad' is not a PLY property type"},
      {dir.Write("huge.ply", ply + "element face 9000000000\nproperty list uchar int v\n"
                                   "end_header\n"),
       "huge.ply:5: element face (9000000000) must be at most 5000000, the most a mesh may hold"},
      {dir.Write("short.ply",
                 "ply\nformat binary_little_endian 1.0\nelement vertex 100\n"
                 "property float x\nend_header\n" +
                     std::string(396, '\0')),
       "short.ply:3: element vertex (100) needs at least 400 bytes of data, but the file holds "
       "396"},
      {dir.Write("huge.stl", huge_stl),
       "huge.stl: its binary STL header gives 4000000000 triangles; at most 5000000 are read"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.first);
    EXPECT_THAT([&] { LoadMesh(c.first, MeshLoadOptions{}, nullptr); },
                ThrowsMessage<InputError>(HasSubstr(c.second)));
  }
}

}  // namespace
}  // namespace ge
