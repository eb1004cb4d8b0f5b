#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "test_scenes.h"

namespace ge::scene {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

pcl::PointCloud<pcl::PointXYZ> SmallCloud() {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < 50; ++i) {
    cloud.push_back(pcl::PointXYZ(0.01f * i, -0.02f * i + 0.5f, 1.0f + 0.001f * (i % 7)));
  }
  return cloud;
}

void ExpectSamePoints(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Scan& scan) {
  ASSERT_EQ(scan.points.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(scan.points[i], Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z)) << i;
  }
}

// Copies the first `bytes` bytes of `from` to `to`.
void WritePrefix(const std::string& from, const std::string& to, std::size_t bytes) {
  std::ifstream in(from, std::ios::binary);
  std::string data(bytes, '\0');
  in.read(data.data(), static_cast<std::streamsize>(bytes));
  std::ofstream(to, std::ios::binary).write(data.data(), in.gcount());
}

TEST(ReadCloudTest, PcdFormatsRoundTrip) {
  const std::string dir = testing::FreshDir("pcd_formats");
  pcl::PointCloud<pcl::PointXYZ> cloud = SmallCloud();
  cloud.sensor_origin_ = Eigen::Vector4f(0.1f, 0.2f, 0.3f, 0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()));
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/a.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/b.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir + "/c.PCD", cloud), 0);
  for (const char* name : {"/a.pcd", "/b.pcd", "/c.PCD"}) {
    SCOPED_TRACE(name);
    const Scan scan = ReadCloud(dir + name);
    EXPECT_EQ(scan.source, dir + name);
    if (std::string(name) == "/a.pcd") {
      // ASCII holds the printed decimals: equal to float precision.
      ASSERT_EQ(scan.points.size(), cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        EXPECT_TRUE(
            scan.points[i].isApprox(Eigen::Vector3d(cloud[i].x, cloud[i].y, cloud[i].z), 1e-6));
      }
    } else {
      ExpectSamePoints(cloud, scan);
    }
    EXPECT_TRUE(scan.X_AS.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6));
    EXPECT_TRUE(scan.X_AS.linear().isApprox(
        Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-6));
  }
}

TEST(ReadCloudTest, PlyRoundTrip) {
  const std::string dir = testing::FreshDir("ply");
  const pcl::PointCloud<pcl::PointXYZ> cloud = SmallCloud();
  ASSERT_EQ(pcl::io::savePLYFileBinary(dir + "/b.ply", cloud), 0);
  ExpectSamePoints(cloud, ReadCloud(dir + "/b.ply"));
  ASSERT_EQ(pcl::io::savePLYFileASCII(dir + "/a.ply", cloud), 0);
  EXPECT_EQ(ReadCloud(dir + "/a.ply").points.size(), cloud.size());
}

TEST(ReadCloudTest, DoubleAndIntegerFields) {
  const std::string dir = testing::FreshDir("double_fields");
  std::ofstream(dir + "/d.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 2\nTYPE F F I\n"
                                   "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                   "POINTS 2\nDATA ascii\n0.1 0.2 3\n1.5 -2.25 -4\n";
  const Scan scan = ReadCloud(dir + "/d.pcd");
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.points[0], Eigen::Vector3d(0.1, 0.2, 3));
  EXPECT_EQ(scan.points[1], Eigen::Vector3d(1.5, -2.25, -4));
}

TEST(ReadCloudTest, RealScanIsOrganisedWithNaNs) {
  const Scan scan = ReadCloud(testing::RealScanPath());
  ASSERT_EQ(scan.points.size(), 640u * 480u);
  const auto finite = std::count_if(scan.points.begin(), scan.points.end(),
                                    [](const Eigen::Vector3d& p) { return p.allFinite(); });
  EXPECT_GT(finite, 150000);
  EXPECT_LT(finite, 307200);
  // Its VIEWPOINT 0 0 0 0 1 0 0: the sensor turned 180 deg about x, at the origin.
  EXPECT_TRUE(scan.X_AS.translation().isZero());
  EXPECT_TRUE(scan.X_AS.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));
}

TEST(ReadCloudTest, MissingFile) {
  EXPECT_THAT([] { ReadCloud("no/such/cloud.pcd"); },
              ThrowsMessage<InputError>(HasSubstr("no/such/cloud.pcd: no such file")));
}

TEST(ReadCloudTest, UnknownExtension) {
  const std::string dir = testing::FreshDir("unknown_ext");
  std::ofstream(dir + "/cloud.xyz") << "1 2 3\n";
  EXPECT_THAT([&] { ReadCloud(dir + "/cloud.xyz"); },
              ThrowsMessage<InputError>(
                  AllOf(HasSubstr("cloud.xyz: unknown cloud format"), HasSubstr(".pcd or .ply"))));
}

TEST(ReadCloudTest, EmptyCloud) {
  const std::string dir = testing::FreshDir("empty_cloud");
  const pcl::PointCloud<pcl::PointXYZ> empty;
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/empty.pcd", empty), 0);
  EXPECT_THAT([&] { ReadCloud(dir + "/empty.pcd"); },
              ThrowsMessage<InputError>(HasSubstr("empty.pcd: holds no points")));
}

TEST(ReadCloudTest, NoXyzFields) {
  const std::string dir = testing::FreshDir("no_xyz");
  pcl::PointCloud<pcl::Intensity> cloud;
  cloud.push_back(pcl::Intensity());
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/intensity.pcd", cloud), 0);
  EXPECT_THAT([&] { ReadCloud(dir + "/intensity.pcd"); },
              ThrowsMessage<InputError>(HasSubstr("intensity.pcd: the cloud has no 'x' field")));
}

TEST(ReadCloudTest, TruncatedFiles) {
  const std::string dir = testing::FreshDir("truncated");
  const pcl::PointCloud<pcl::PointXYZ> cloud = SmallCloud();
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/a.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/b.pcd", cloud), 0);
  ASSERT_EQ(pcl::io::savePLYFileBinary(dir + "/c.ply", cloud), 0);
  struct Cut {
    std::string from;
    std::size_t bytes;
  };
  const std::vector<Cut> cuts = {
      {testing::RealScanPath(), 900000},  // binary_compressed, half its data
      {testing::RealScanPath(), 100},     // inside the header
      {dir + "/a.pcd", 400},
      {dir + "/b.pcd", 500},
      {dir + "/c.ply", 400},
  };
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const std::string ext = cuts[i].from.substr(cuts[i].from.size() - 4);
    const std::string cut = dir + "/cut" + std::to_string(i) + ext;
    WritePrefix(cuts[i].from, cut, cuts[i].bytes);
    SCOPED_TRACE(cut);
    EXPECT_THAT([&] { ReadCloud(cut); },
                ThrowsMessage<InputError>(
                    AllOf(HasSubstr(cut + ":"),  // "file: " or "file:line: "
                          ::testing::AnyOf(HasSubstr("truncated"), HasSubstr("cut short")))));
  }
}

// A cloud file of the given header and `data_bytes` zero bytes of data.
std::string WriteCloud(const std::string& path, const std::string& header, std::size_t data_bytes) {
  std::ofstream(path, std::ios::binary) << header << std::string(data_bytes, '\0');
  return path;
}

const char* const kPcdHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    "WIDTH {N}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {N}\nDATA {FORMAT}\n";
const char* const kPlyHeader =
    "ply\nformat {FORMAT} 1.0\nelement vertex {N}\nproperty float x\nproperty float y\n"
    "property float z\nend_header\n";

std::string Fill(std::string text, const std::string& n, const std::string& format) {
  for (const auto& [key, value] :
       {std::pair<std::string, std::string>("{N}", n), {"{FORMAT}", format}}) {
    for (std::size_t at; (at = text.find(key)) != std::string::npos;)
      text.replace(at, key.size(), value);
  }
  return text;
}

// A header's counts are checked before PCL allocates for them: a huge claim is refused at
// once (it was std::bad_alloc), and so is one the file's bytes cannot hold.
TEST(ReadCloudTest, CountsInTheHeaderAreCheckedAgainstTheLimitAndTheFile) {
  const std::string dir = testing::FreshDir("header_counts");
  struct Case {
    std::string file, header;
    std::size_t data_bytes;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"huge.pcd", Fill(kPcdHeader, "16000000000000000000", "binary"), 12,
       "huge.pcd:10: POINTS (16000000000000000000) must be at most 100000000, the points a "
       "cloud may hold"},
      {"huge.ply", Fill(kPlyHeader, "4000000000", "binary_little_endian"), 12,
       "huge.ply:3: element vertex (4000000000) must be at most 100000000, the points a cloud "
       "may hold"},
      {"overflow.pcd", Fill(kPcdHeader, "99999999999999999999", "binary"), 12,
       "overflow.pcd:7: WIDTH (99999999999999999999) must be a whole number of at most "
       "18446744073709551615"},
      {"grid.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 200000\nHEIGHT 1000\nPOINTS 1\nDATA "
       "binary\n",
       12, "grid.pcd:4: WIDTH x HEIGHT (200000000) must be at most 100000000"},
      {"short.pcd", Fill(kPcdHeader, "1000", "binary"), 600,
       "short.pcd:10: POINTS (1000) needs at least 12000 bytes of data, but the file holds 600 "
       "after its header"},
      {"short_ascii.pcd", Fill(kPcdHeader, "1000", "ascii"), 600,
       "short_ascii.pcd:10: POINTS (1000) needs at least 5999 bytes of data"},
      {"short_compressed.pcd", Fill(kPcdHeader, "10000000", "binary_compressed"), 600,
       "short_compressed.pcd:10: POINTS (10000000) needs at least 1200000 bytes of data"},
      // The fuzzer's first finding: PCL's reader crashed on a header without FIELDS.
      {"no_fields.pcd", "# .PCD v0.7\nPOINTS 3\nDATA ascii\n", 0,
       "no_fields.pcd:3: the header names no FIELDS before DATA"},
      {"sizes.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n", 0,
       "sizes.pcd:6: the header's SIZE gives 2 entries for its 3 FIELDS"},
      {"size3.pcd", "FIELDS x y z\nSIZE 4 3 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n", 0,
       "size3.pcd:2: SIZE (3) must be 1, 2, 4 or 8"},
      {"short.ply", Fill(kPlyHeader, "60", "binary_little_endian"), 600,
       "short.ply:3: element vertex (60) needs at least 720 bytes of data, but the file holds "
       "600 after its header"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteCloud(dir + "/" + c.file, c.header, c.data_bytes);
    SCOPED_TRACE(c.file);
    EXPECT_THAT([&] { ReadCloud(path); }, ThrowsMessage<InputError>(HasSubstr(c.message)));
  }
  // A header that fits its data still reads.
  const std::string fits = WriteCloud(dir + "/fits.pcd", Fill(kPcdHeader, "50", "binary"), 600);
  EXPECT_EQ(ReadCloud(fits).points.size(), 50u);
}

// A 4 x 3 image: the pixel values and where they must land.
constexpr CameraIntrinsics kTinyCamera{100, 200, 1.5, 1.0};

void ExpectTinyScan(const Scan& scan, double z00) {
  // Pixels (0,0) = z00, (3,2) = 2 m, (1,1) = 0 (no point), the rest NaN or 0.
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_TRUE(scan.points[0].isApprox(Eigen::Vector3d(-1.5 * z00 / 100, -1.0 * z00 / 200, z00)));
  EXPECT_TRUE(scan.points[1].isApprox(Eigen::Vector3d(1.5 * 2 / 100, 1.0 * 2 / 200, 2)));
}

TEST(ReadDepthImageTest, SixteenBitPngInMillimetres) {
  const std::string dir = testing::FreshDir("depth16");
  cv::Mat image(3, 4, CV_16UC1, cv::Scalar(0));
  image.at<std::uint16_t>(0, 0) = 750;
  image.at<std::uint16_t>(2, 3) = 2000;
  ASSERT_TRUE(cv::imwrite(dir + "/d.png", image));
  ExpectTinyScan(ReadDepthImage(dir + "/d.png", kTinyCamera), 0.75);
}

TEST(ReadDepthImageTest, FloatTiffAndExrInMetres) {
  const std::string dir = testing::FreshDir("depth32");
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  cv::Mat image(3, 4, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  image.at<float>(0, 0) = 0.75f;
  image.at<float>(2, 3) = 2.0f;
  image.at<float>(1, 1) = 0.0f;
  image.at<float>(1, 2) = std::numeric_limits<float>::infinity();
  for (const char* name : {"/d.tiff", "/d.exr"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(cv::imwrite(dir + name, image));
    ExpectTinyScan(ReadDepthImage(dir + name, kTinyCamera), 0.75);
  }
}

TEST(ReadDepthImageTest, EightBitImagesAreRejected) {
  const std::string dir = testing::FreshDir("depth8");
  ASSERT_TRUE(cv::imwrite(dir + "/colour.png", cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(cv::imwrite(dir + "/grey.png", cv::Mat(3, 4, CV_8UC1, cv::Scalar(7))));
  EXPECT_THAT([&] { ReadDepthImage(dir + "/colour.png", kTinyCamera); },
              ThrowsMessage<InputError>(
                  AllOf(HasSubstr("colour.png: 8-bit, 3 channels; a depth image must be 16-bit "
                                  "single-channel PNG (mm) or 32-bit float (m)"))));
  EXPECT_THAT([&] { ReadDepthImage(dir + "/grey.png", kTinyCamera); },
              ThrowsMessage<InputError>(HasSubstr("grey.png: 8-bit, 1 channel;")));
}

TEST(ReadDepthImageTest, UnreadableAndMissingImages) {
  const std::string dir = testing::FreshDir("depth_bad");
  std::ofstream(dir + "/junk.png") << "not a png";
  EXPECT_THAT([&] { ReadDepthImage(dir + "/junk.png", kTinyCamera); },
              ThrowsMessage<InputError>(HasSubstr("junk.png: unreadable image")));
  EXPECT_THAT([&] { ReadDepthImage(dir + "/none.png", kTinyCamera); },
              ThrowsMessage<InputError>(HasSubstr("none.png: no such file")));
}

TEST(ReadScanTest, DepthWithIntrinsicsAndGivenPose) {
  const std::string dir = testing::FreshDir("read_scan");
  cv::Mat image(3, 4, CV_16UC1, cv::Scalar(0));
  image.at<std::uint16_t>(0, 0) = 750;
  image.at<std::uint16_t>(2, 3) = 2000;
  ASSERT_TRUE(cv::imwrite(dir + "/d.png", image));
  std::ofstream(dir + "/camera.yaml") << "fx: 100\nfy: 200\ncx: 1.5\ncy: 1.0\n";
  CaptureSettings settings;
  settings.depth = dir + "/d.png";
  settings.intrinsics = dir + "/camera.yaml";
  Eigen::Isometry3d X_AS = Eigen::Isometry3d::Identity();
  X_AS.translation() = Eigen::Vector3d(0, 0, 1);
  settings.X_AS = X_AS;
  const Scan scan = ReadScan(settings);
  ExpectTinyScan(scan, 0.75);
  EXPECT_TRUE(scan.X_AS.isApprox(X_AS));

  settings.intrinsics.clear();
  EXPECT_THAT(
      [&] { ReadScan(settings); },
      ThrowsMessage<InputError>(HasSubstr("d.png: a depth image needs capture.intrinsics")));
}

TEST(ReadScanTest, CloudPoseReplacedBySettings) {
  const std::string dir = testing::FreshDir("read_scan_cloud");
  pcl::PointCloud<pcl::PointXYZ> cloud = SmallCloud();
  cloud.sensor_origin_ = Eigen::Vector4f(0.1f, 0.2f, 0.3f, 0.0f);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/c.pcd", cloud), 0);
  CaptureSettings settings;
  settings.cloud = dir + "/c.pcd";
  EXPECT_TRUE(ReadScan(settings).X_AS.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-6));
  settings.X_AS = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(ReadScan(settings).X_AS.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THAT([] { ReadScan(CaptureSettings{}); },
              ThrowsMessage<InputError>(HasSubstr("names neither a cloud nor a depth image")));
}

}  // namespace
}  // namespace ge::scene
