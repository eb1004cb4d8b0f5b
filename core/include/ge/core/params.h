#pragma once

// One description per parameter struct: each field's file key, how it is written, the
// member it fills and its check. core's YAML loader reads a struct through it, and
// IsValid()/ValidateOrThrow() run the same checks, so every rule is written once.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "ge/core/error.h"

namespace ge {

/// How a field is written in a file.
enum class FieldKind {
  kNumber,        // `key: 0.5`
  kInteger,       // `key: 20`
  kLength,        // `key: 0.01` in m, or `key_mm: 10`
  kAngle,         // `key_deg: 15`; radians in code
  kStress,        // `key_mpa: 25`; Pa in code
  kVolume,        // `key_cm3: 200`; m^3 in code
  kBool,          // `key: true`
  kChoice,        // `key: rrt`, one of `choices`
  kVector,        // `key: [x, y, z]`
  kLengthVector,  // `key: [x, y, z]` in m, or `key_mm: [...]`
  kBox,           // `key: {min: [x, y, z], max: [x, y, z]}`, each a length vector
};

/// How a kind written only with a unit suffix (`key_deg`, `key_mpa`, `key_cm3`) is read:
/// the suffix, what it is called, and the factor from it to SI. Other kinds have none.
struct UnitSuffix {
  const char* suffix{nullptr};
  const char* unit{nullptr};
  double to_si{1};
};
UnitSuffix SuffixOf(FieldKind kind);

/// A length written as `key_mm` is read as this many metres per unit.
inline constexpr double kMetresPerMm = 1e-3;

/// The part of a field that does not depend on its struct.
struct FieldInfo {
  std::string key;  // as in the file, without the `_mm` or another unit suffix
  FieldKind kind{FieldKind::kNumber};
  std::string must;                  // "be positive (m)": what a valid value is
  std::vector<std::string> choices;  // kChoice only
  bool required{false};              // no default: the file must give it
};

template <typename P>
using ParamMember =
    std::variant<double P::*, int P::*, std::int64_t P::*, bool P::*, std::string P::*,
                 Eigen::Vector3d P::*, std::optional<Eigen::AlignedBox3d> P::*>;

/// One field of the parameter struct P.
template <typename P>
struct ParamField {
  FieldInfo info;
  ParamMember<P> member;
  bool (*ok)(const P&){nullptr};  // nullptr: any value (a choice is checked against its list)

  bool IsValidIn(const P& p) const;
  /// This field of `p` as the file would spell it (an angle in degrees).
  std::string Describe(const P& p) const;
};

/// The fields of P, in the order they are read and checked.
template <typename P>
struct ParamSpec {
  std::string section;  // the fields' dotted prefix in messages: "simulation"; may be empty
  std::vector<ParamField<P>> fields;
};

namespace internal {

template <typename T>
struct NoDeduce {
  using type = T;
};
template <typename P>
using Check = typename NoDeduce<bool (*)(const P&)>::type;

std::string FormatNumber(double x);
std::string FormatVector(const Eigen::Vector3d& v);
/// A size in metres as messages give it: "100 x 20 x 25 mm".
std::string FormatSizeMm(const Eigen::Vector3d& v);
std::string FormatBox(const std::optional<Eigen::AlignedBox3d>& box);
std::string ChoiceMust(const std::vector<std::string>& choices);
/// The key as it names the field in a message: `key_deg` for an angle, else `key`.
std::string DisplayKey(const FieldInfo& info);
/// "section.key (value) must ...", the key as DisplayKey names it.
std::string InvalidFieldMessage(const std::string& section, const FieldInfo& info,
                                const std::string& value);

template <typename P, typename T>
ParamField<P> MakeField(const char* key, FieldKind kind, T P::*member, Check<P> ok,
                        const char* must) {
  return {FieldInfo{key, kind, must, {}, false}, member, ok};
}

}  // namespace internal

// The field makers: P is deduced from the member; `ok` is a captureless lambda over the
// whole struct (so a check may compare fields), or nullptr for none.
template <typename P>
ParamField<P> NumberField(const char* key, double P::*member, internal::Check<P> ok,
                          const char* must) {
  return internal::MakeField(key, FieldKind::kNumber, member, ok, must);
}
template <typename P>
ParamField<P> LengthField(const char* key, double P::*member, internal::Check<P> ok,
                          const char* must) {
  return internal::MakeField(key, FieldKind::kLength, member, ok, must);
}
template <typename P>
ParamField<P> AngleField(const char* key, double P::*member, internal::Check<P> ok,
                         const char* must) {
  return internal::MakeField(key, FieldKind::kAngle, member, ok, must);
}
// A number written with the unit suffix of `kind` (kStress, kVolume: SuffixOf), SI in code.
template <typename P>
ParamField<P> UnitField(FieldKind kind, const char* key, double P::*member, internal::Check<P> ok,
                        const char* must) {
  return internal::MakeField(key, kind, member, ok, must);
}
template <typename P, typename Int>
ParamField<P> IntegerField(const char* key, Int P::*member, internal::Check<P> ok,
                           const char* must) {
  return internal::MakeField(key, FieldKind::kInteger, member, ok, must);
}
template <typename P>
ParamField<P> BoolField(const char* key, bool P::*member) {
  return internal::MakeField<P>(key, FieldKind::kBool, member, nullptr, "be true or false");
}
template <typename P>
ParamField<P> ChoiceField(const char* key, std::string P::*member,
                          const std::vector<std::string>& choices) {
  ParamField<P> field = internal::MakeField<P>(key, FieldKind::kChoice, member, nullptr, "");
  field.info.must = internal::ChoiceMust(choices);
  field.info.choices = choices;
  return field;
}
template <typename P>
ParamField<P> VectorField(const char* key, Eigen::Vector3d P::*member, internal::Check<P> ok,
                          const char* must) {
  return internal::MakeField(key, FieldKind::kVector, member, ok, must);
}
template <typename P>
ParamField<P> LengthVectorField(const char* key, Eigen::Vector3d P::*member, internal::Check<P> ok,
                                const char* must) {
  return internal::MakeField(key, FieldKind::kLengthVector, member, ok, must);
}
template <typename P>
ParamField<P> BoxField(const char* key, std::optional<Eigen::AlignedBox3d> P::*member,
                       internal::Check<P> ok, const char* must) {
  return internal::MakeField(key, FieldKind::kBox, member, ok, must);
}

/// `field` with no default: a file that leaves it out is refused.
template <typename P>
ParamField<P> Required(ParamField<P> field) {
  field.info.required = true;
  return field;
}

template <typename P>
bool ParamField<P>::IsValidIn(const P& p) const {
  if (info.kind == FieldKind::kChoice) {
    const std::string& value = p.*std::get<std::string P::*>(member);
    for (const std::string& c : info.choices) {
      if (value == c) return true;
    }
    return false;
  }
  return ok == nullptr || ok(p);
}

template <typename P>
std::string ParamField<P>::Describe(const P& p) const {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::decay_t<decltype(p.*m)>;
        const T& value = p.*m;
        if constexpr (std::is_same_v<T, double>) {
          return internal::FormatNumber(value / SuffixOf(info.kind).to_si);
        } else if constexpr (std::is_same_v<T, bool>) {
          return value ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return value;
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          return internal::FormatVector(value);
        } else if constexpr (std::is_same_v<T, std::optional<Eigen::AlignedBox3d>>) {
          return internal::FormatBox(value);
        } else {
          return std::to_string(value);
        }
      },
      member);
}

/// The first field of `p` that fails its check, or nullptr.
template <typename P>
const ParamField<P>* FirstInvalidField(const ParamSpec<P>& spec, const P& p) {
  for (const ParamField<P>& field : spec.fields) {
    if (!field.IsValidIn(p)) return &field;
  }
  return nullptr;
}

/// "section.key (value) must ..." for the first field that fails, or "" when none does.
template <typename P>
std::string ParamsProblem(const ParamSpec<P>& spec, const P& p) {
  const ParamField<P>* bad = FirstInvalidField(spec, p);
  return bad ? internal::InvalidFieldMessage(spec.section, bad->info, bad->Describe(p)) : "";
}

/// Throws InputError(ParamsProblem(spec, p)) when some field fails.
template <typename P>
void ValidateParamsOrThrow(const ParamSpec<P>& spec, const P& p) {
  const std::string problem = ParamsProblem(spec, p);
  if (!problem.empty()) throw InputError(problem);
}

}  // namespace ge
