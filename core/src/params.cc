#include "ge/core/params.h"

#include <sstream>

namespace ge::internal {

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string FormatVector(const Eigen::Vector3d& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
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
  return info.kind == FieldKind::kAngle ? info.key + "_deg" : info.key;
}

void ThrowInvalidField(const std::string& section, const FieldInfo& info,
                       const std::string& value) {
  const std::string prefix = section.empty() ? "" : section + ".";
  throw InputError(prefix + DisplayKey(info) + " (" + value + ") must " + info.must);
}

}  // namespace ge::internal
