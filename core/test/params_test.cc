#include "ge/core/params.h"

#include <set>

#include "ge/core/task_spec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ge {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The defaults of every section validate, and every section names each key once.
template <typename P>
void ExpectDefaultsValidAndKeysUnique() {
  EXPECT_TRUE(P{}.IsValid()) << P::Spec().section;
  EXPECT_NO_THROW(P{}.ValidateOrThrow()) << P::Spec().section;
  std::set<std::string> keys;
  for (const ParamField<P>& field : P::Spec().fields) {
    EXPECT_TRUE(keys.insert(field.info.key).second) << P::Spec().section << "." << field.info.key;
    EXPECT_FALSE(field.info.must.empty()) << field.info.key;
  }
}

TEST(ParamsTest, DefaultsValidate) {
  ExpectDefaultsValidAndKeysUnique<SamplerParams>();
  ExpectDefaultsValidAndKeysUnique<FilterParams>();
  ExpectDefaultsValidAndKeysUnique<ApproachSpec>();
  ExpectDefaultsValidAndKeysUnique<Thresholds>();
  ExpectDefaultsValidAndKeysUnique<SimParams>();
  ExpectDefaultsValidAndKeysUnique<PlanningParams>();
  ExpectDefaultsValidAndKeysUnique<CaptureSettings>();
}

TEST(ParamsTest, EverySimParamsFieldIsDescribed) {
  // 28 members, SimParams' whole list: a new member needs a key in the task file.
  EXPECT_EQ(SimParams::Spec().fields.size(), 28u);
}

// Outside a file, a message names the field as the file would and quotes the value in the
// file's units (an angle in degrees).
TEST(ParamsTest, ValidateOrThrowNamesTheFieldAndItsValue) {
  SimParams sim;
  sim.time_step = 0.5;
  EXPECT_FALSE(sim.IsValid());
  EXPECT_THAT(
      [&] { sim.ValidateOrThrow(); },
      ThrowsMessage<InputError>(HasSubstr("simulation.time_step (0.5) must be in (0, 0.02] s")));
  ApproachSpec approach;
  approach.cone_angle = M_PI / 180.0 * 200;
  EXPECT_THAT([&] { approach.ValidateOrThrow(); },
              ThrowsMessage<InputError>(
                  HasSubstr("approach.cone_deg (200) must be between 0 and 180 degrees")));
  PlanningParams planning;
  planning.planner = "prm";
  EXPECT_FALSE(planning.IsValid());
  EXPECT_THAT([&] { planning.ValidateOrThrow(); },
              ThrowsMessage<InputError>(
                  HasSubstr("planning.planner (prm) must be one of: rrtconnect, rrt")));
  CaptureSettings capture;
  capture.crop = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, -1, 1));
  EXPECT_THAT([&] { capture.ValidateOrThrow(); },
              ThrowsMessage<InputError>(HasSubstr(
                  "environment.capture.crop ({min: [0, 0, 0], max: [1, -1, 1]}) must have max")));
}

// A check may read other fields: it runs on the whole struct.
TEST(ParamsTest, ACheckMaySpanFields) {
  SimParams sim;
  sim.touch_distance = 0.003;
  const ParamField<SimParams>* bad = FirstInvalidField(SimParams::Spec(), sim);
  ASSERT_NE(bad, nullptr);
  EXPECT_EQ(bad->info.key, "contact_threshold");
  sim.contact_threshold = 0.003;
  EXPECT_TRUE(sim.IsValid());
}

TEST(ParamsTest, ValuesAreDescribedInTheFilesUnits) {
  const auto field = [](const std::string& key) {
    for (const ParamField<FilterParams>& f : FilterParams::Spec().fields) {
      if (f.info.key == key) return f;
    }
    ADD_FAILURE() << key;
    return FilterParams::Spec().fields.front();
  };
  FilterParams filter;
  filter.angle = M_PI / 4;
  filter.distance = 0.0125;
  EXPECT_EQ(field("angle").Describe(filter), "45");
  EXPECT_EQ(field("distance").Describe(filter), "0.0125");
}

}  // namespace
}  // namespace ge
