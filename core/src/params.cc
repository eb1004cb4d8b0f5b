#include "ge/core/params.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ge {

UnitSuffix SuffixOf(FieldKind kind) {
  switch (kind) {
    case FieldKind::kAngle:
      return {"_deg", "degrees", M_PI / 180};
    case FieldKind::kStress:
      return {"_mpa", "MPa", 1e6};
    case FieldKind::kVolume:
      return {"_cm3", "cm^3", 1e-6};
    default:
      return {};
  }
}

namespace internal {

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string FormatVector(const Eigen::Vector3d& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
}

std::string FormatSizeMm(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%.0f x %.0f x %.0f mm", 1e3 * v.x(), 1e3 * v.y(), 1e3 * v.z());
  return text;
}

std::string FormatBox(const std::optional<Eigen::AlignedBox3d>& box) {
  if (!box) return "none";
  return "{min: " + FormatVector(box->min()) + ", max: " + FormatVector(box->max()) + "}";
}

std::string ChoiceMust(const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  return "be one of: " + list;
}

std::string DisplayKey(const FieldInfo& info) {
  const char* suffix = SuffixOf(info.kind).suffix;
  return suffix ? info.key + suffix : info.key;
}

std::string InvalidFieldMessage(const std::string& section, const FieldInfo& info,
                                const std::string& value) {
  const std::string prefix = section.empty() ? "" : section + ".";
  return prefix + DisplayKey(info) + " (" + value + ") must " + info.must;
}

}  // namespace internal
}  // namespace ge
