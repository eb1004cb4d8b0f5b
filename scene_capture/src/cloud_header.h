#pragma once

#include <cstdint>
#include <string>

namespace ge::scene::internal {

// The most points a cloud file may hold (some 2.4 GB once read): a header claiming more is
// refused before anything is allocated.
constexpr std::uint64_t kMaxCloudPoints = 100'000'000;

// Reads the header of a PCD (`pcd` true) or PLY cloud and checks every count in it against
// kMaxCloudPoints and against the bytes that follow the header, so that PCL never allocates
// for points the file cannot hold. Throws InputError naming the file, the header line and
// the figure.
void CheckCloudHeader(const std::string& path, bool pcd);

}  // namespace ge::scene::internal
