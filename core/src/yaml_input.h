#pragma once

// Location-aware reading of the project's YAML files: every value read through a
// MapReader can be blamed on its file, line and column, and unknown keys are errors.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "ge/core/error.h"
#include "ge/core/params.h"

namespace ge::internal {

/// Parses a YAML file; a missing file or a syntax error throws InputError with the place.
YAML::Node LoadYamlFile(const std::string& path);

SourceLocation LocationOf(const std::string& file, const YAML::Node& node);

/// A mapping's key as text; a key that is not a scalar throws "prefix.key (...) must be a name".
std::string KeyText(const std::string& file, const std::string& prefix, const YAML::Node& key);

/// Reads the keys of one YAML mapping. Each getter marks its key as known; Finish()
/// throws on any key nobody asked for. Keys are reported with their full dotted path.
class MapReader {
 public:
  MapReader(std::string file, const YAML::Node& node, std::string prefix = "");

  bool Has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

  /// The child node, or an undefined node when absent (and the key is marked known).
  YAML::Node Child(const std::string& key);
  MapReader Map(const std::string& key);                      // requires the key to be a mapping
  std::optional<MapReader> MaybeMap(const std::string& key);  // nullopt when absent

  std::string String(const std::string& key, const std::optional<std::string>& fallback);
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  bool Bool(const std::string& key, bool fallback);
  double Number(const std::string& key, const std::optional<double>& fallback);
  std::int64_t Integer(const std::string& key, const std::optional<std::int64_t>& fallback);
  /// A length given as `key` (metres) or `key_mm` (millimetres); returns metres.
  double Length(const std::string& key, const std::optional<double>& fallback_m);
  /// A number given only as key + unit.suffix (an angle as `key_deg`); returns it in SI.
  double Suffixed(const std::string& key, const UnitSuffix& unit,
                  const std::optional<double>& fallback_si);
  Eigen::Vector3d Vector(const std::string& key, const std::optional<Eigen::Vector3d>& fallback);
  /// A length triple given as `key` (m) or `key_mm`.
  Eigen::Vector3d LengthVector(const std::string& key,
                               const std::optional<Eigen::Vector3d>& fallback_m);
  /// A pose mapping {xyz | xyz_mm, rpy_deg}; identity when absent.
  Eigen::Isometry3d Pose(const std::string& key);

  /// Throws "file:line:col: prefix.key (value) must be ...".
  [[noreturn]] void Fail(const std::string& key, const std::string& must) const;
  void Require(bool ok, const std::string& key, const std::string& must) const {
    if (!ok) Fail(key, must);
  }

  /// Throws on the first key that no getter asked for.
  void Finish() const;

 private:
  // The key actually present among `names`; at most one may be present.
  std::optional<std::string> OneOf(const std::vector<std::string>& names);
  double ScalarNumber(const std::string& key, const YAML::Node& value) const;

  std::string file_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> known_;
};

// Read one field as `info` says it is written; an absent field keeps *value, its default.
void ReadField(MapReader& in, const FieldInfo& info, double* value);
void ReadField(MapReader& in, const FieldInfo& info, int* value);
void ReadField(MapReader& in, const FieldInfo& info, std::int64_t* value);
void ReadField(MapReader& in, const FieldInfo& info, bool* value);
void ReadField(MapReader& in, const FieldInfo& info, std::string* value);
void ReadField(MapReader& in, const FieldInfo& info, Eigen::Vector3d* value);
void ReadField(MapReader& in, const FieldInfo& info, std::optional<Eigen::AlignedBox3d>* value);

/// Throws for a field that failed its check: blamed on its value when the file gives it,
/// else on the mapping, quoting `default_value`.
[[noreturn]] void FailField(const MapReader& in, const FieldInfo& info,
                            const std::string& default_value);

/// Reads every field of `spec` from the mapping `in` into *params, then checks them all
/// and blames the first bad one on its own line. Other keys are left to the caller, as
/// is Finish().
template <typename P>
void ReadParams(MapReader& in, const ParamSpec<P>& spec, P* params) {
  for (const ParamField<P>& field : spec.fields) {
    std::visit([&](auto member) { ReadField(in, field.info, &(params->*member)); }, field.member);
  }
  if (const ParamField<P>* bad = FirstInvalidField(spec, *params)) {
    FailField(in, bad->info, bad->Describe(*params));
  }
}

/// ReadParams on the optional mapping `key` of `in`, then Finish(); false when it is absent.
template <typename P>
bool ReadParamsMap(MapReader& in, const std::string& key, const ParamSpec<P>& spec, P* params) {
  std::optional<MapReader> map = in.MaybeMap(key);
  if (!map) return false;
  ReadParams(*map, spec, params);
  map->Finish();
  return true;
}

}  // namespace ge::internal
