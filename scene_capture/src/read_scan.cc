// Scan readers: our PCD reader, PCL's PLY reader, OpenCV's image readers.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "ge/core/error.h"
#include "ge/core/file_header.h"
#include "ge/core/params.h"
#include "ge/scene_capture/scene_capture.h"
#include "image_header.h"
#include "pcd.h"
#include "pcl_stages.h"

namespace ge::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& reason) {
  throw InputError(path + ": " + reason);
}

void RequireFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) Fail(path, "no such file");
  if (!fs::is_regular_file(path, ec)) Fail(path, "is not a regular file");
}

std::string DescribeImageType(const cv::Mat& image) {
  static const char* const kDepths[] = {"8-bit",         "8-bit signed",  "16-bit",
                                        "16-bit signed", "32-bit signed", "32-bit float",
                                        "64-bit float",  "16-bit float"};
  const int depth = image.depth();
  const std::string name = depth >= 0 && depth < 8 ? kDepths[depth] : "unknown-depth";
  const int channels = image.channels();
  return name + ", " + std::to_string(channels) + (channels == 1 ? " channel" : " channels");
}

std::size_t FieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32:
      return 4;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

// One coordinate of the point at `point`, whatever the field's numeric type.
double ReadNumber(const std::uint8_t* point, const pcl::PCLPointField& field) {
  const std::uint8_t* at = point + field.offset;
  const auto read = [at](auto value) {
    std::memcpy(&value, at, sizeof(value));
    return static_cast<double>(value);
  };
  switch (field.datatype) {
    case pcl::PCLPointField::INT8:
      return read(std::int8_t{});
    case pcl::PCLPointField::UINT8:
      return read(std::uint8_t{});
    case pcl::PCLPointField::INT16:
      return read(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return read(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return read(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return read(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32:
      return read(float{});
    default:
      return read(double{});
  }
}

}  // namespace

Scan ReadCloud(const std::string& path) {
  RequireFile(path);
  const std::string ext = LowerExtension(path);
  if (ext == ".pcd") return internal::ReadPcd(path);
  if (ext != ".ply") Fail(path, "unknown cloud format '" + ext + "' (expected .pcd or .ply)");
  internal::SilencePcl();
  CheckPlyHeader(path, {{"vertex", internal::kMaxCloudPoints, "the points a cloud may hold"}});
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int status = -1;
  try {
    status = pcl::io::loadPLYFile(path, blob, origin, orientation);
  } catch (const pcl::PCLException& e) {
    Fail(path, std::string("unreadable cloud: ") + e.what());
  }
  if (status < 0) Fail(path, "unreadable or truncated cloud data");
  if (static_cast<std::int64_t>(blob.width) * blob.height == 0) Fail(path, "holds no points");
  const pcl::PCLPointField* fields[3] = {nullptr, nullptr, nullptr};
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name(1, "xyz"[axis]);
    for (const pcl::PCLPointField& f : blob.fields) {
      if (f.name == name) fields[axis] = &f;
    }
    if (!fields[axis]) Fail(path, "the cloud has no '" + name + "' field");
    if (FieldSize(fields[axis]->datatype) == 0 ||
        fields[axis]->offset + FieldSize(fields[axis]->datatype) > blob.point_step) {
      Fail(path, "the cloud's '" + name + "' field is not a number PCL can read");
    }
  }
  if (blob.data.size() < static_cast<std::size_t>(blob.row_step) * blob.height ||
      blob.row_step < static_cast<std::uint64_t>(blob.point_step) * blob.width) {
    Fail(path, "unreadable or truncated cloud data");
  }

  Scan scan;
  scan.source = path;
  scan.points.reserve(static_cast<std::size_t>(blob.width) * blob.height);
  for (std::uint32_t row = 0; row < blob.height; ++row) {
    for (std::uint32_t col = 0; col < blob.width; ++col) {
      const std::uint8_t* point = blob.data.data() + static_cast<std::size_t>(row) * blob.row_step +
                                  static_cast<std::size_t>(col) * blob.point_step;
      scan.points.emplace_back(ReadNumber(point, *fields[0]), ReadNumber(point, *fields[1]),
                               ReadNumber(point, *fields[2]));
    }
  }
  scan.X_AS.linear() = orientation.cast<double>().normalized().toRotationMatrix();
  scan.X_AS.translation() = origin.head<3>().cast<double>();
  return scan;
}

Scan ReadDepthImage(const std::string& path, const CameraIntrinsics& k) {
  RequireFile(path);
  if (!(k.fx > 0 && k.fy > 0)) {
    Fail(path, "the camera's focal lengths (fx " + std::to_string(k.fx) + ", fy " +
                   std::to_string(k.fy) + ") must be positive");
  }
  internal::CheckImageHeader(path);
  // OpenCV 4 reads EXR only when this is set before its first use of the codec.
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", /*overwrite=*/0);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    Fail(path, "unreadable image: " + e.msg);
  }
  if (image.empty()) Fail(path, "unreadable image (not a PNG, TIFF or EXR OpenCV can decode)");
  double to_metres = 0;
  if (image.type() == CV_16UC1) {
    to_metres = 0.001;
  } else if (image.type() == CV_32FC1) {
    to_metres = 1.0;
  } else {
    Fail(path, DescribeImageType(image) +
                   "; a depth image must be 16-bit single-channel PNG (mm) or 32-bit float (m)");
  }

  const auto size = [](int width, int height) {
    return std::to_string(width) + " x " + std::to_string(height);
  };
  if ((k.width > 0 && k.width != image.cols) || (k.height > 0 && k.height != image.rows)) {
    Fail(path, "the image is " + size(image.cols, image.rows) + " pixels; its intrinsics say " +
                   size(k.width, k.height));
  }
  if (!(k.cx >= 0 && k.cx <= image.cols && k.cy >= 0 && k.cy <= image.rows)) {
    Fail(path, "the intrinsics' principal point (" + ge::internal::FormatNumber(k.cx) + ", " +
                   ge::internal::FormatNumber(k.cy) + ") lies outside the image's " +
                   size(image.cols, image.rows) + " pixels: are they this camera's?");
  }

  Scan scan;
  scan.source = path;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double raw = image.type() == CV_16UC1 ? image.at<std::uint16_t>(v, u)
                                                  : static_cast<double>(image.at<float>(v, u));
      const double z = raw * to_metres;
      if (!std::isfinite(z) || z <= 0) continue;
      scan.points.emplace_back((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
    }
  }
  return scan;
}

Scan ReadScan(const CaptureSettings& settings) {
  Scan scan;
  if (!settings.cloud.empty()) {
    scan = ReadCloud(settings.cloud);
  } else if (!settings.depth.empty()) {
    if (settings.intrinsics.empty()) {
      Fail(settings.depth, "a depth image needs capture.intrinsics (a YAML file of fx fy cx cy)");
    }
    scan = ReadDepthImage(settings.depth, LoadIntrinsicsFile(settings.intrinsics));
  } else {
    throw InputError("capture: names neither a cloud nor a depth image");
  }
  if (settings.X_AS) scan.X_AS = *settings.X_AS;
  return scan;
}

}  // namespace ge::scene
