#include "yaml_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "ge/core/geometry.h"

namespace ge::internal {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Every way a file may spell `key`: bare, in mm, or with a unit suffix.
std::vector<std::string> KeyForms(const std::string& key) {
  std::vector<std::string> forms{key, key + "_mm"};
  for (FieldKind kind : {FieldKind::kAngle, FieldKind::kStress, FieldKind::kVolume}) {
    forms.push_back(key + SuffixOf(kind).suffix);
  }
  return forms;
}

std::string Describe(const YAML::Node& value) {
  if (!value.IsDefined() || value.IsNull()) return "missing";
  if (value.IsScalar()) return value.Scalar();
  std::ostringstream out;
  out << YAML::Dump(value);
  std::string text = out.str();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text;
}

// Keys closer than this many edits to a known key are taken for typos of it.
constexpr size_t kSuggestDistance = 3;

// Edit distance, to suggest the key a typo was meant to be.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

// A key that is itself a list or a map (YAML allows `? [a, b]: 1`) names no setting.
std::string KeyText(const std::string& file, const std::string& prefix, const YAML::Node& key) {
  if (!key.IsScalar()) {
    ThrowInputError(LocationOf(file, key), prefix + "key (" + Describe(key) + ") must be a name");
  }
  return key.Scalar();
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError({path}, "file not found");
  try {
    YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) ThrowInputError({path, 1, 1}, "the file must be a YAML mapping of keys");
    return root;
  } catch (const YAML::Exception& e) {
    ThrowInputError({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
}

SourceLocation LocationOf(const std::string& file, const YAML::Node& node) {
  // yaml-cpp marks are 0-based.
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {file};
  return {file, mark.line + 1, mark.column + 1};
}

MapReader::MapReader(std::string file, const YAML::Node& node, std::string prefix)
    : file_(std::move(file)), node_(node), prefix_(std::move(prefix)) {}

bool MapReader::Has(const std::string& key) const { return node_[key].IsDefined(); }

YAML::Node MapReader::Child(const std::string& key) {
  known_.insert(key);
  return node_[key];
}

MapReader MapReader::Map(const std::string& key) {
  YAML::Node child = Child(key);
  Require(child.IsMap(), key, "be a mapping of keys");
  return MapReader(file_, child, prefix_ + key + ".");
}

std::optional<MapReader> MapReader::MaybeMap(const std::string& key) {
  known_.insert(key);
  if (!Has(key)) return std::nullopt;
  return Map(key);
}

void MapReader::Fail(const std::string& given_key, const std::string& must) const {
  // Blame the key as the file spells it: `length` may have been given as `length_mm`.
  std::string key = given_key;
  for (const std::string& form : KeyForms(given_key)) {
    if (!Has(given_key) && Has(form)) key = form;
  }
  const YAML::Node value = node_[key];
  if (!value.IsDefined()) {
    // A required key that is missing is most often a typo of a key that is present.
    for (const auto& entry : node_) {
      const std::string present = KeyText(file_, prefix_, entry.first);
      if (known_.count(present)) continue;
      for (const std::string& form : KeyForms(key)) {
        if (EditDistance(present, form) < kSuggestDistance) {
          ThrowInputError(
              LocationOf(file_, entry.first),
              "unknown key " + prefix_ + present + " (did you mean " + prefix_ + form + "?)");
        }
      }
    }
  }
  const SourceLocation at = LocationOf(file_, value.IsDefined() ? value : node_);
  ThrowInputError(at, prefix_ + key + " (" + Describe(value) + ") must " + must);
}

std::optional<std::string> MapReader::OneOf(const std::vector<std::string>& names) {
  std::optional<std::string> found;
  for (const std::string& name : names) {
    known_.insert(name);
    if (!Has(name)) continue;
    if (found) Fail(name, "not be given together with " + prefix_ + *found);
    found = name;
  }
  return found;
}

double MapReader::ScalarNumber(const std::string& key, const YAML::Node& value) const {
  double x = 0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x)) Fail(key, "be a number");
  Require(std::isfinite(x), key, "be finite");
  return x;
}

std::string MapReader::String(const std::string& key, const std::optional<std::string>& fallback) {
  const YAML::Node value = Child(key);
  if (!value.IsDefined()) {
    if (!fallback) Fail(key, "be given");
    return *fallback;
  }
  Require(value.IsScalar(), key, "be a string");
  return value.Scalar();
}

std::string MapReader::Choice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  const std::string value = String(key, fallback);
  for (const std::string& c : choices) {
    if (value == c) return value;
  }
  Fail(key, ChoiceMust(choices));
}

double MapReader::Number(const std::string& key, const std::optional<double>& fallback) {
  const YAML::Node value = Child(key);
  if (!value.IsDefined()) {
    if (!fallback) Fail(key, "be given");
    return *fallback;
  }
  return ScalarNumber(key, value);
}

std::int64_t MapReader::Integer(const std::string& key,
                                const std::optional<std::int64_t>& fallback) {
  const YAML::Node value = Child(key);
  if (!value.IsDefined()) {
    if (!fallback) Fail(key, "be given");
    return *fallback;
  }
  long long x = 0;
  if (!value.IsScalar() || !YAML::convert<long long>::decode(value, x)) {
    Fail(key, "be a whole number");
  }
  return x;
}

double MapReader::Length(const std::string& key, const std::optional<double>& fallback_m) {
  const std::optional<std::string> name = OneOf({key, key + "_mm"});
  if (!name) {
    if (!fallback_m) Fail(key, "be given (in metres, or as " + key + "_mm)");
    return *fallback_m;
  }
  const double x = ScalarNumber(*name, node_[*name]);
  return *name == key ? x : kMetresPerMm * x;
}

double MapReader::Suffixed(const std::string& key, const UnitSuffix& unit,
                           const std::optional<double>& fallback_si) {
  const std::string name = key + unit.suffix;
  if (!Has(name)) {
    known_.insert(name);
    if (!fallback_si) Fail(name, std::string("be given (in ") + unit.unit + ")");
    return *fallback_si;
  }
  return unit.to_si * Number(name, std::nullopt);
}

Eigen::Vector3d MapReader::Vector(const std::string& key,
                                  const std::optional<Eigen::Vector3d>& fallback) {
  const YAML::Node value = Child(key);
  if (!value.IsDefined()) {
    if (!fallback) Fail(key, "be given as [x, y, z]");
    return *fallback;
  }
  Require(value.IsSequence() && value.size() == 3, key, "be a list of three numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    double x = 0;
    if (!value[i].IsScalar() || !YAML::convert<double>::decode(value[i], x)) {
      Fail(key, "be a list of three numbers [x, y, z]");
    }
    Require(std::isfinite(x), key, "hold finite numbers");
    v[i] = x;
  }
  return v;
}

Eigen::Vector3d MapReader::LengthVector(const std::string& key,
                                        const std::optional<Eigen::Vector3d>& fallback_m) {
  const std::optional<std::string> name = OneOf({key, key + "_mm"});
  if (!name) {
    if (!fallback_m) Fail(key, "be given as [x, y, z] (in metres, or as " + key + "_mm)");
    return *fallback_m;
  }
  const Eigen::Vector3d v = Vector(*name, std::nullopt);
  return *name == key ? v : Eigen::Vector3d(kMetresPerMm * v);
}

bool MapReader::Bool(const std::string& key, bool fallback) {
  const YAML::Node value = Child(key);
  if (!value.IsDefined()) return fallback;
  bool out = fallback;
  Require(value.IsScalar() && YAML::convert<bool>::decode(value, out), key, "be true or false");
  return out;
}

Eigen::Isometry3d MapReader::Pose(const std::string& key) {
  std::optional<MapReader> pose = MaybeMap(key);
  if (!pose) return Eigen::Isometry3d::Identity();
  const Eigen::Vector3d rpy = kDegToRad * pose->Vector("rpy_deg", Eigen::Vector3d::Zero());
  const Eigen::Isometry3d X =
      PoseFromXyzRpy(pose->LengthVector("xyz", Eigen::Vector3d::Zero()), rpy);
  pose->Finish();
  return X;
}

void MapReader::Finish() const {
  for (const auto& entry : node_) {
    const std::string key = KeyText(file_, prefix_, entry.first);
    if (known_.count(key)) continue;
    std::string message = "unknown key " + prefix_ + key;
    const std::string* best = nullptr;
    size_t best_distance = kSuggestDistance;
    for (const std::string& k : known_) {
      const size_t d = EditDistance(key, k);
      if (d < best_distance) best = &k, best_distance = d;
    }
    if (best) message += " (did you mean " + prefix_ + *best + "?)";
    ThrowInputError(LocationOf(file_, entry.first), message);
  }
}

namespace {

template <typename T>
std::optional<T> Fallback(const FieldInfo& info, const T& value) {
  return info.required ? std::nullopt : std::optional<T>(value);
}

}  // namespace

void ReadField(MapReader& in, const FieldInfo& info, double* value) {
  switch (info.kind) {
    case FieldKind::kLength:
      *value = in.Length(info.key, Fallback(info, *value));
      return;
    case FieldKind::kAngle:
    case FieldKind::kStress:
    case FieldKind::kVolume:
      *value = in.Suffixed(info.key, SuffixOf(info.kind), Fallback(info, *value));
      return;
    default:
      GE_DEMAND(info.kind == FieldKind::kNumber);
      *value = in.Number(info.key, Fallback(info, *value));
  }
}

void ReadField(MapReader& in, const FieldInfo& info, int* value) {
  GE_DEMAND(info.kind == FieldKind::kInteger);
  *value = static_cast<int>(in.Integer(info.key, Fallback<std::int64_t>(info, *value)));
}

void ReadField(MapReader& in, const FieldInfo& info, std::int64_t* value) {
  GE_DEMAND(info.kind == FieldKind::kInteger);
  *value = in.Integer(info.key, Fallback(info, *value));
}

void ReadField(MapReader& in, const FieldInfo& info, bool* value) {
  GE_DEMAND(info.kind == FieldKind::kBool && !info.required);
  *value = in.Bool(info.key, *value);
}

void ReadField(MapReader& in, const FieldInfo& info, std::string* value) {
  GE_DEMAND(info.kind == FieldKind::kChoice && !info.required);
  *value = in.Choice(info.key, info.choices, *value);
}

void ReadField(MapReader& in, const FieldInfo& info, Eigen::Vector3d* value) {
  if (info.kind == FieldKind::kLengthVector) {
    *value = in.LengthVector(info.key, Fallback(info, *value));
    return;
  }
  GE_DEMAND(info.kind == FieldKind::kVector);
  *value = in.Vector(info.key, Fallback(info, *value));
}

void ReadField(MapReader& in, const FieldInfo& info, std::optional<Eigen::AlignedBox3d>* value) {
  GE_DEMAND(info.kind == FieldKind::kBox && !info.required);
  std::optional<MapReader> box = in.MaybeMap(info.key);
  if (!box) return;
  *value = Eigen::AlignedBox3d(box->LengthVector("min", std::nullopt),
                               box->LengthVector("max", std::nullopt));
  box->Finish();
}

void FailField(const MapReader& in, const FieldInfo& info, const std::string& default_value) {
  for (const std::string& form : KeyForms(info.key)) {
    if (in.Has(form)) in.Fail(info.key, info.must);
  }
  ThrowInputError(
      LocationOf(in.file(), in.node()),
      in.prefix() + DisplayKey(info) + " (" + default_value + ", the default) must " + info.must);
}

}  // namespace ge::internal
