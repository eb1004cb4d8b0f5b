#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ge/core/error.h"
#include "ge/scene_capture/scene_capture.h"
#include "image_header.h"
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

// Our PCD reader gives what PCL's does, to the bit: on every real PCD we have, and on clouds
// PCL writes in each format with fields of several types around x y z.
TEST(ReadCloudTest, PcdReadsAsPclReadsIt) {
  const std::string dir = testing::FreshDir("pcd_as_pcl");
  pcl::PointCloud<pcl::PointXYZRGBNormal> rich;
  for (int i = 0; i < 300; ++i) {
    pcl::PointXYZRGBNormal p;
    p.x = 0.37f * std::sin(0.1f * i);
    p.y = i % 17 == 0 ? std::numeric_limits<float>::quiet_NaN() : 1e-3f * i;
    p.z = 2.0f + 1e-7f * i;
    p.rgba = 0x01020304u * static_cast<std::uint32_t>(i);
    p.normal_x = 0.5f;
    p.curvature = 0.25f * i;
    rich.push_back(p);
  }
  rich.width = 30;
  rich.height = 10;
  rich.sensor_origin_ = Eigen::Vector4f(0.5f, -0.25f, 1.0f, 0.0f);
  rich.sensor_orientation_ = Eigen::Quaternionf(0.3f, 0.4f, -0.5f, 0.7f);
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/a.pcd", rich), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/b.pcd", rich), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir + "/c.pcd", rich), 0);
  std::vector<std::string> paths = {dir + "/a.pcd", dir + "/b.pcd", dir + "/c.pcd"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(
           std::filesystem::path(testing::RealScanPath()).parent_path().parent_path())) {
    if (entry.path().extension() == ".pcd") paths.push_back(entry.path().string());
  }
  ASSERT_GE(paths.size(), 8u);
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    pcl::PointCloud<pcl::PointXYZ> theirs;
    ASSERT_EQ(pcl::io::loadPCDFile(path, theirs), 0);
    const Scan ours = ReadCloud(path);
    ASSERT_EQ(ours.points.size(), theirs.size());
    for (std::size_t i = 0; i < theirs.size(); ++i) {
      const Eigen::Vector3d p = theirs[i].getVector3fMap().cast<double>();
      for (int axis = 0; axis < 3; ++axis) {
        if (std::isnan(p[axis])) {
          ASSERT_TRUE(std::isnan(ours.points[i][axis])) << i;
        } else {
          ASSERT_EQ(ours.points[i][axis], p[axis]) << i;
        }
      }
    }
    const Eigen::Matrix3d R =
        theirs.sensor_orientation_.cast<double>().normalized().toRotationMatrix();
    EXPECT_EQ(ours.X_AS.linear(), R);
    EXPECT_EQ(ours.X_AS.translation(), theirs.sensor_origin_.head<3>().cast<double>());
  }
}

// Files PCL's reader crashed on or misread, and the message each now gives.
TEST(ReadCloudTest, MalformedPcdIsNamedAtItsLine) {
  const std::string dir = testing::FreshDir("pcd_malformed");
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\n";
  // The real scan's compressed data, one byte of it changed.
  std::ifstream real(testing::RealScanPath(), std::ios::binary);
  std::string scan((std::istreambuf_iterator<char>(real)), std::istreambuf_iterator<char>());
  const std::size_t data = scan.find("DATA binary_compressed\n") + 23;
  std::string damaged = scan;  // its packed size said to be 1000 bytes: they end mid-stream
  const std::uint32_t packed = 1000;
  damaged.replace(data, 4, reinterpret_cast<const char*>(&packed), 4);
  const std::string short_lzf = scan.substr(0, data + 8 + 60000);
  struct Case {
    std::string file, text, message;
  };
  const std::vector<Case> cases = {
      // The fuzzer's crash: a header cut inside a line, binary bytes, then a whole header.
      {"garbled.pcd",
       "# .PCD v0.7\nVERSION 0.7\nFI@\xf6Z\xbe\xb1\n" + head + "DATA ascii\n1 2 3\n4 5 6\n",
       "garbled.pcd:3: 'FI@?Z?"
       "?' is not a PCD header line"},
      {"twice.pcd", head + "WIDTH 2\nDATA ascii\n1 2 3\n4 5 6\n",
       "twice.pcd:6: the header gives WIDTH twice"},
      {"points.pcd", head + "POINTS 3\nDATA ascii\n1 2 3\n4 5 6\n7 8 9\n",
       "points.pcd:6: POINTS (3) differs from WIDTH x HEIGHT (2)"},
      {"format.pcd", head + "DATA text\n", "format.pcd:6: DATA (text) must be ascii, binary or"},
      {"type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nWIDTH 2\nHEIGHT 1\nDATA ascii\n",
       "type.pcd:3: TYPE (Q) must be I, U or F"},
      {"half.pcd", "FIELDS x y z\nSIZE 4 2 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n",
       "half.pcd: the cloud's 'y' field (TYPE F, SIZE 2) is not a number"},
      {"viewpoint.pcd", head + "VIEWPOINT 0 0 0 0 0 0 0\nDATA ascii\n1 2 3\n4 5 6\n",
       "viewpoint.pcd:6: VIEWPOINT (0 0 0 0 0 0 0) must be 7 finite numbers"},
      {"values.pcd", head + "DATA ascii\n10 20 30\n40 50\n", "values.pcd:8: a point of 2 values"},
      {"word.pcd", head + "DATA ascii\n1 2 3\n4 5 six\n",
       "word.pcd:8: 'six' is not a value of field z (TYPE F, SIZE 4)"},
      {"range.pcd",
       "FIELDS x y z\nSIZE 4 4 1\nTYPE F F U\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 256\n",
       "range.pcd:7: '256' is not a value of field z (TYPE U, SIZE 1)"},
      {"lines.pcd", head + "DATA ascii\n10 20 30\n\n\n\n",
       "lines.pcd: holds 1 of the 2 points its header gives: it is truncated"},
      {"damaged.pcd", damaged, "damaged.pcd: its compressed data is damaged"},
      {"short_lzf.pcd", short_lzf, "short_lzf.pcd: its compressed data of"},
  };
  for (const Case& c : cases) {
    const std::string path = dir + "/" + c.file;
    std::ofstream(path, std::ios::binary) << c.text;
    SCOPED_TRACE(c.file);
    EXPECT_THAT([&] { ReadCloud(path); }, ThrowsMessage<InputError>(HasSubstr(c.message)));
  }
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

// Each format's header gives its size before OpenCV reads it: a header claiming too many
// pixels is refused before anything is allocated.
TEST(ReadDepthImageTest, ThePixelsTheHeaderGivesAreCheckedFirst) {
  const std::string dir = testing::FreshDir("depth_header");
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  ASSERT_TRUE(cv::imwrite(dir + "/d.png", cv::Mat(3, 4, CV_16UC1, cv::Scalar(7))));
  ASSERT_TRUE(cv::imwrite(dir + "/d.tiff", cv::Mat(3, 4, CV_32FC1, cv::Scalar(1))));
  ASSERT_TRUE(cv::imwrite(dir + "/d.exr", cv::Mat(3, 4, CV_32FC1, cv::Scalar(1))));
  for (const char* name : {"/d.png", "/d.tiff", "/d.exr"}) {
    SCOPED_TRACE(name);
    const std::optional<internal::ImageSize> size = internal::ReadImageSize(dir + name);
    ASSERT_TRUE(size.has_value());
    EXPECT_EQ(size->width, 4u);
    EXPECT_EQ(size->height, 3u);
  }
  const std::string kinect = GE_SOURCE_DIR
      "/../shared/data/recorded/kinect_box_laptop/frame_20121214T142255.814212_depth.tiff";
  ASSERT_TRUE(internal::ReadImageSize(kinect).has_value());
  EXPECT_EQ(internal::ReadImageSize(kinect)->width, 640u);
  EXPECT_EQ(internal::ReadImageSize(kinect)->height, 480u);

  const auto le32 = [](std::uint32_t v) { return std::string(reinterpret_cast<char*>(&v), 4); };
  std::string png = "\x89PNG\r\n\x1a\n" + std::string(4, '\0') + "IHDR";
  png += std::string("\x00\x01\x86\xa0", 4) + std::string("\x00\x01\x86\xa0", 4);  // 100000
  const std::string tiff = std::string("II*\0", 4) + le32(8) + std::string("\x02\x00", 2) +
                           std::string("\x00\x01\x04\x00", 4) + le32(1) + le32(100000) +
                           std::string("\x01\x01\x04\x00", 4) + le32(1) + le32(100000);
  const std::string exr = std::string("\x76\x2f\x31\x01", 4) + le32(2) +
                          std::string("dataWindow\0box2i\0", 17) + le32(16) + le32(0) + le32(0) +
                          le32(99999) + le32(99999) + std::string(1, '\0');
  for (const auto& [file, bytes] : {std::pair<std::string, std::string>("/huge.png", png),
                                    {"/huge.tiff", tiff},
                                    {"/huge.exr", exr}}) {
    const std::string name = file;  // a lambda cannot capture a structured binding
    SCOPED_TRACE(name);
    std::ofstream(dir + name, std::ios::binary) << bytes;
    EXPECT_THAT([&] { ReadDepthImage(dir + name, kTinyCamera); },
                ThrowsMessage<InputError>(HasSubstr(
                    name + ": its header gives 100000 x 100000 pixels (10000000000); a depth "
                           "image may have at most 100000000")));
  }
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
