#include "firmware/config/robot_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "control/robot/viper_kinematics.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

const std::string kGood = R"(
[dh]
a_m              = [0.075, 0.365, 0.090, 0.0,   0.0,   0.0]
d_m              = [0.335, 0.0,   0.0,   0.405, 0.0,   0.0]
alpha_deg        = [-90.0, 0.0,   -90.0, 90.0,  -90.0, 0.0]
theta_offset_deg = [0.0,   0.0,   -180.0, 0.0,  0.0,   -180.0]
flange_d_m       = 0.1816
[limits]
lower_deg  = [-170.0, -190.0, -29.0, -190.0, -120.0, -360.0]
upper_deg  = [ 170.0,   45.0, 256.0,  190.0,  120.0,  360.0]
margin_deg = [   2.0,    2.0,   2.0,    2.0,    2.0,    2.0]
)";

ViperModel parse(const std::string& text) {
  TomlReader reader = TomlReader::parse(text, "robot.toml");
  ViperModel model = readViperModel(reader);
  reader.finish();
  return model;
}

TEST(RobotConfig, EmbeddedDefaultIsTheViSPModel) {
  const ViperModel model = defaultViperModel();
  const ViperModel reference = test::viper850();
  const JointVector q = (JointVector() << 0.1, -0.7, 1.9, 0.4, -0.6, 2.0).finished();
  EXPECT_LT((flangePose(model, q).p - flangePose(reference, q).p).norm(), 1e-15);
  EXPECT_LT((model.limits().upper - reference.limits().upper).norm(), 1e-15);
}

TEST(RobotConfig, ShippedFileMatchesTheEmbeddedDefault) {
  const ViperModel file = loadViperModel(std::string(ISC_SOURCE_DIR) + "/config/robot/viper850.toml");
  EXPECT_EQ(file.parameters().flange_d, defaultViperModel().parameters().flange_d);
}

struct BadCase {
  const char* name;
  std::string from;   // text replaced in kGood
  std::string to;
  const char* key;    // the key the error must name
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class RobotConfigRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(RobotConfigRejects, NamingTheKey) {
  const BadCase& c = GetParam();
  std::string text = kGood;
  const auto at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, c.from.size(), c.to);
  try {
    parse(text);
    FAIL() << "accepted: " << c.name;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "robot.toml");
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, RobotConfigRejects,
    ::testing::Values(
        BadCase{"missing key", "flange_d_m       = 0.1816", "", "dh.flange_d_m"},
        BadCase{"wrong type", "flange_d_m       = 0.1816", "flange_d_m = \"long\"", "dh.flange_d_m"},
        BadCase{"out of range", "flange_d_m       = 0.1816", "flange_d_m = -1.0", "dh.flange_d_m"},
        BadCase{"short array", "a_m              = [0.075, 0.365, 0.090, 0.0,   0.0,   0.0]", "a_m = [0.075]",
                "dh.a_m"},
        BadCase{"non-number entry", "a_m              = [0.075,", "a_m = [\"x\",", "dh.a_m[0]"},
        BadCase{"unknown key", "[limits]", "colour = 1\n[limits]", "dh.colour"},
        BadCase{"unknown table", "[limits]", "[extra]\nx = 1\n[limits]", "extra"},
        BadCase{"misspelt table", "[limits]", "[limitz]", "limitz"},  // the unknown key is named, not the missing one
        BadCase{"inverted limits", "lower_deg  = [-170.0", "lower_deg  = [ 171.0", "limits.lower_deg[0]"},
        BadCase{"margin too wide", "margin_deg = [   2.0", "margin_deg = [  95.0", "limits.margin_deg[0]"},
        BadCase{"not a spherical wrist", "alpha_deg        = [-90.0, 0.0,   -90.0, 90.0",
                "alpha_deg        = [-90.0, 0.0,   -90.0, 80.0", "dh.alpha_deg[3]"},
        BadCase{"no forearm", "d_m              = [0.335, 0.0,   0.0,   0.405", "d_m = [0.335, 0.0, 0.0, 0.0",
                "dh.d_m[3]"}),
    [](const ::testing::TestParamInfo<BadCase>& p) {
      std::string n = p.param.name;
      for (char& ch : n) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(RobotConfig, SyntaxErrorNamesFileAndLine) {
  try {
    parse("[dh\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.toml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos) << e.what();
  }
}

TEST(RobotConfig, MissingFileIsAClearError) {
  EXPECT_THROW(loadViperModel("/nonexistent/robot.toml"), ConfigError);
}

}  // namespace
}  // namespace isc
