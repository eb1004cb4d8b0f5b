#include "ge/core/design_space.h"

#include <cmath>

#include "ge/core/gripper_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::ThrowsMessage;

constexpr double kDeg = M_PI / 180;

const std::string kStandard = std::string(GE_SOURCE_DIR) + "/data/grippers/a_standard.yaml";

// Every parameter a space may vary, with bounds the standard jaw lies within.
constexpr char kEveryParameter[] = R"(parameters:
  jaw.length: {min_mm: 60, max_mm: 140}
  jaw.width: {min_mm: 10, max_mm: 30}
  jaw.depth: {min_mm: 10, max_mm: 40}
  jaw.chamfer.depth: {min_mm: 0, max_mm: 20}
  jaw.chamfer.angle: {min_deg: 0, max_deg: 60}
  jaw.cutout.depth: {min_mm: 0, max_mm: 10}
  jaw.cutout.radius: {min_mm: 0, max_mm: 10}
  jaw.cutout.position: {min_mm: 0, max_mm: 50}
  jaw.cutout.angle: {min_deg: 0, max_deg: 150}
  tcp_offset: {min_mm: 0, max_mm: 40}
  max_opening: {min_mm: 50, max_mm: 150}
  max_force: {min: 20, max: 80}
  friction: {min: 0.2, max: 0.8}
  base.width: {min_mm: 20, max_mm: 60}
  base.height: {min: 0.01, max: 0.05}
)";

class DesignSpaceTest : public ::testing::Test {
 protected:
  std::string Space(const std::string& body) const { return dir_.Write("space.yaml", body); }
  testing::TempDir dir_;
};

TEST_F(DesignSpaceTest, ReadsEveryKeyInSI) {
  const DesignSpace space = LoadDesignSpace(Space(R"(parameters:
  jaw.length: {min_mm: 60, max_mm: 140}
  jaw.depth: {min_mm: 10, max_mm: 40}
  jaw.chamfer.angle: {min_deg: 10, max_deg: 60}
  max_force: {min: 20, max: 80}
objective: {success: 1, coverage: 1, wrench: 1, robustness: 1, stress: 1, volume: 1}
constraints: {stress: 0.5}
samples: 300
seeds: 3
algorithm: cobyla
budget: 60
)"));
  EXPECT_EQ(space.source, dir_.Path("space.yaml"));
  ASSERT_EQ(space.parameters.size(), 4u);
  EXPECT_EQ(space.parameters[0].name, "jaw.length");
  EXPECT_DOUBLE_EQ(space.parameters[0].lower, 0.06);
  EXPECT_DOUBLE_EQ(space.parameters[0].upper, 0.14);
  EXPECT_EQ(space.parameters[1].name, "jaw.depth");
  EXPECT_DOUBLE_EQ(space.parameters[1].lower, 0.01);
  EXPECT_DOUBLE_EQ(space.parameters[1].upper, 0.04);
  EXPECT_EQ(space.parameters[2].name, "jaw.chamfer.angle");
  EXPECT_DOUBLE_EQ(space.parameters[2].lower, 10 * kDeg);
  EXPECT_DOUBLE_EQ(space.parameters[2].upper, 60 * kDeg);
  EXPECT_EQ(space.parameters[3].name, "max_force");
  EXPECT_EQ(space.parameters[3].lower, 20);
  EXPECT_EQ(space.parameters[3].upper, 80);
  ASSERT_TRUE(space.objective.has_value());
  EXPECT_EQ(space.objective->wrench_top20, 0);  // the quality section's defaults underneath
  EXPECT_EQ(space.objective->volume, 1);
  ASSERT_EQ(space.constraints.size(), 1u);
  EXPECT_EQ(space.constraints[0].index, "stress");
  EXPECT_EQ(space.constraints[0].at_least, 0.5);
  EXPECT_EQ(space.samples, 300);
  EXPECT_THAT(space.seeds, ElementsAre(1u, 2u, 3u));
  EXPECT_EQ(space.algorithm, "cobyla");
  EXPECT_EQ(space.budget, 60);
}

TEST_F(DesignSpaceTest, OnlyTheParametersAreRequired) {
  const DesignSpace space =
      LoadDesignSpace(Space("parameters:\n  tcp_offset: {min: 0.01, max_mm: 30}\n"));
  ASSERT_EQ(space.parameters.size(), 1u);
  EXPECT_DOUBLE_EQ(space.parameters[0].lower, 0.01);
  EXPECT_DOUBLE_EQ(space.parameters[0].upper, 0.03);
  EXPECT_EQ(space.objective, std::nullopt);
  EXPECT_THAT(space.constraints, IsEmpty());
  EXPECT_EQ(space.samples, std::nullopt);
  EXPECT_THAT(space.seeds, ElementsAre(1u));
  EXPECT_EQ(space.algorithm, "bobyqa");
  EXPECT_EQ(space.budget, 150);
}

TEST_F(DesignSpaceTest, TheReferenceSpaceLoads) {
  const DesignSpace space =
      LoadDesignSpace(std::string(GE_SOURCE_DIR) + "/data/optimize/rotorcap_space.yaml");
  EXPECT_EQ(space.parameters.size(), 6u);
  ASSERT_EQ(space.constraints.size(), 1u);
  EXPECT_EQ(space.constraints[0].index, "stress");
  EXPECT_EQ(space.constraints[0].at_least, 0.5);
  EXPECT_EQ(space.samples, 300);
  EXPECT_THAT(space.seeds, ElementsAre(1u, 2u, 3u));
  EXPECT_EQ(space.budget, 60);
  ASSERT_EQ(space.compare.size(), 7u);
  EXPECT_EQ(space.compare[0].name, "a_standard");
  EXPECT_EQ(space.compare[6].name, "g_clumsy");
}

TEST_F(DesignSpaceTest, ParameterValuesOfTheStandardGripper) {
  const DesignSpace space = LoadDesignSpace(Space(kEveryParameter));
  EXPECT_THAT(ParameterValues(LoadGripperFile(kStandard), space),
              ElementsAre(0.1, 0.02, 0.025, 0, 0, 0, 0, 0, 0, 0.02, 0.1, 50, 0.4, 0.04, 0.03));
}

TEST_F(DesignSpaceTest, WithParametersSetsEachOneAndNothingElse) {
  const DesignSpace space = LoadDesignSpace(Space(kEveryParameter));
  const GripperDesign standard = LoadGripperFile(kStandard);
  std::vector<double> x;
  for (std::size_t i = 0; i < space.parameters.size(); ++i) {
    x.push_back(std::nextafter(0.5 * (space.parameters[i].lower + space.parameters[i].upper), 1.0));
  }
  const GripperDesign g = WithParameters(standard, space, x);
  EXPECT_EQ(ParameterValues(g, space), x);
  EXPECT_EQ(g.name, standard.name);
  EXPECT_EQ(g.max_speed, standard.max_speed);
  EXPECT_EQ(g.stress_limit, standard.stress_limit);
  EXPECT_EQ(g.jaw.cutout.type, standard.jaw.cutout.type);
}

TEST_F(DesignSpaceTest, AMissingFileOrOneThatIsNotYamlIsNamed) {
  EXPECT_THAT([&] { LoadDesignSpace(dir_.Path("none.yaml")); },
              ThrowsMessage<InputError>(HasSubstr(dir_.Path("none.yaml") + ": file not found")));
  const std::string path = Space("parameters: {jaw.length: [1, 2}\n");
  EXPECT_THAT([&] { LoadDesignSpace(path); },
              ThrowsMessage<InputError>(AllOf(HasSubstr(path + ":1:"), HasSubstr("YAML syntax"))));
}

struct BadSpace {
  const char* body;
  const char* message;  // after "file:"
};

class BadSpaceTest : public DesignSpaceTest, public ::testing::WithParamInterface<BadSpace> {};

TEST_P(BadSpaceTest, NamesTheFileTheLineAndTheReason) {
  const std::string path = Space(GetParam().body);
  EXPECT_THAT([&] { LoadDesignSpace(path); },
              ThrowsMessage<InputError>(HasSubstr(path + ":" + GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSpaceTest,
    ::testing::Values(
        BadSpace{"parameters:\n  jaw.lenght: {min_mm: 60, max_mm: 140}\n",
                 "2:3: unknown parameter parameters.jaw.lenght (it must be one of: jaw.length, "
                 "jaw.width, jaw.depth, jaw.chamfer.depth, jaw.chamfer.angle, jaw.cutout.depth, "
                 "jaw.cutout.radius, jaw.cutout.position, jaw.cutout.angle, tcp_offset, "
                 "max_opening, max_force, friction, base.width, base.height)"},
        BadSpace{"parameters:\n  jaw.length: {min_mm: 60, max_mm: 60}\n",
                 "2:36: parameters.jaw.length.max_mm (60) must be more than min_mm (60): the "
                 "range is empty"},
        BadSpace{"parameters:\n  jaw.length: {min: 0.14, max_mm: 60}\n",
                 "2:35: parameters.jaw.length.max_mm (60) must be more than min (0.14)"},
        BadSpace{"parameters:\n  jaw.depth: {min_mm: 10, max_mm: 40}\n"
                 "  jaw.depth: {min_mm: 20, max_mm: 30}\n",
                 "3:3: parameters.jaw.depth is given twice (first on line 2)"},
        BadSpace{"parameters: {}\n",
                 "1:13: parameters ({}) must be a mapping of one parameter or more to its {min, "
                 "max}"},
        BadSpace{"budget: 5\n", "1:1: parameters (missing) must be a mapping"},
        BadSpace{"parameters:\n  friction: {min: 0.2}\n",
                 "2:13: parameters.friction.max (missing) must be given"},
        BadSpace{"parameters:\n  jaw.chamfer.angle: {min: 10, max: 60}\n",
                 "2:22: parameters.jaw.chamfer.angle.min_deg (missing) must be given (in "
                 "degrees)"},
        BadSpace{"parameters:\n  jaw.length: {min_mm: 60, maxx_mm: 140}\n",
                 "2:28: unknown key parameters.jaw.length.maxx_mm (did you mean "
                 "parameters.jaw.length.max_mm?)"},
        BadSpace{"parameters:\n  ? [a, b]\n  : {min: 1, max: 2}\n",
                 "2:5: parameters.key ([a, b]) must be a name"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nobjective: {success: -1}\n",
                 "2:22: objective.success (-1) must be zero or more, with some weight above zero"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nobjective: {sucess: 1}\n",
                 "2:13: unknown key objective.sucess (did you mean objective.success?)"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nconstraints: {strength: 0.5}\n",
                 "2:15: unknown index constraints.strength (it must be one of: success, "
                 "coverage, wrench, wrench_top20, robustness, alignment, stress, volume)"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nconstraints: {stress: 1.5}\n",
                 "2:23: constraints.stress (1.5) must be between 0 and 1"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nsamples: 0\n",
                 "2:10: samples (0) must be between 1 and 10000000"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nseeds: [3, 3]\n",
                 "2:12: seeds[1] (3) repeats an earlier seed"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nalgorithm: lbfgs\n",
                 "2:12: algorithm (lbfgs) must be one of: bobyqa, neldermead, cobyla, direct, "
                 "crs"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nbudget: 0\n",
                 "2:9: budget (0) must be between 1 and 1000000"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\nbudgte: 5\n",
                 "2:1: unknown key budgte (did you mean budget?)"},
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\ncompare: [none.yaml]\n",
                 "2:11: compare[0] (none.yaml) must name an existing file"},
        // Block style, so that the column does not depend on where the sources are.
        BadSpace{"parameters: {friction: {min: 0.2, max: 0.8}}\ncompare:\n  - " GE_SOURCE_DIR
                 "/data/grippers/a_standard.yaml\n  - " GE_SOURCE_DIR
                 "/data/grippers/a_standard.yaml\n",
                 "4:5: compare[1]: " GE_SOURCE_DIR
                 "/data/grippers/a_standard.yaml is named 'a_standard', like an earlier entry; "
                 "names must be unique in a space's compare list"}));

}  // namespace
}  // namespace ge
