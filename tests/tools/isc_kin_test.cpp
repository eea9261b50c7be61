#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "control/robot/viper_kinematics.hpp"
#include "tests/support/test_data.hpp"
#include "tools/kin/kin_cli.hpp"

namespace isc {
namespace {

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result kin(const std::vector<std::string>& args, const std::string& input = "") {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int code = kin::run(args, in, out, err);
  return {code, out.str(), err.str()};
}

std::vector<double> numbers(const std::string& line) {
  std::istringstream s(line);
  std::vector<double> v;
  for (double x; s >> x;) v.push_back(x);
  return v;
}

TEST(IscKin, FkPrintsPositionAndUnitQuaternionWithNonNegativeW) {
  const Result r = kin({"fk", "0", "-1.5707963267948966", "3.141592653589793", "0", "1.5707963267948966", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto v = numbers(r.out);
  ASSERT_EQ(v.size(), 7u);
  EXPECT_NEAR(v[0], 0.48, 1e-12);
  EXPECT_NEAR(v[2], 0.6084, 1e-12);
  // R = diag(-1, 1, -1): a half turn about y.
  EXPECT_NEAR(std::fabs(v[5]), 1.0, 1e-12);
  EXPECT_GE(v[3], 0.0);
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1);
}

TEST(IscKin, PrintsSeventeenSignificantDigits) {
  const Result r = kin({"fk", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"});
  ASSERT_EQ(r.code, 0);
  const auto v = numbers(r.out);
  const Pose T = flangePose(test::viper850(), (JointVector() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6).finished());
  EXPECT_EQ(v[0], T.p.x());  // round-trips exactly
  EXPECT_EQ(v[1], T.p.y());
}

TEST(IscKin, JacPrints36RowMajorEntries) {
  const Result r = kin({"jac", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6"});
  ASSERT_EQ(r.code, 0);
  const auto v = numbers(r.out);
  ASSERT_EQ(v.size(), 36u);
  const Mat6 J = flangeJacobian(test::viper850(), (JointVector() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6).finished());
  EXPECT_EQ(v[1], J(0, 1));
  EXPECT_EQ(v[6 * 4 + 2], J(4, 2));
}

TEST(IscKin, IkInvertsFkNearTheGivenSeed) {
  const Result fk = kin({"fk", "0.1", "-0.8", "1.9", "0.4", "0.7", "-0.3"});
  std::vector<std::string> args{"ik"};
  std::istringstream s(fk.out);
  for (std::string w; s >> w;) args.push_back(w);
  for (const char* q : {"--near", "0.12", "-0.82", "1.88", "0.42", "0.68", "-0.28"}) args.push_back(q);
  const Result r = kin(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto v = numbers(r.out);
  ASSERT_EQ(v.size(), 6u);
  const double expected[] = {0.1, -0.8, 1.9, 0.4, 0.7, -0.3};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(v[static_cast<std::size_t>(i)], expected[i], 1e-9);
}

TEST(IscKin, UnreachableIkExitsThree) {
  const Result r = kin({"ik", "3", "0", "0", "1", "0", "0", "0"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("reach"), std::string::npos) << r.err;
}

TEST(IscKin, BadArgumentsExitTwoWithUsage) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {}, {"fk", "1", "2"}, {"fk", "1", "2", "3", "4", "5", "x"}, {"frob"}, {"ik", "0", "0", "0", "2", "0", "0", "0"},
           {"fk", "1", "2", "3", "4", "5", "nan"}, {"--batch", "extra"}}) {
    const Result r = kin(args);
    EXPECT_EQ(r.code, 2) << (args.empty() ? "" : args[0]);
    EXPECT_NE(r.err.find("sage"), std::string::npos) << r.err;  // "usage:" or CLI11's "Usage:"
  }
}

TEST(IscKin, HelpAndVersionGoToStdoutAndExitZero) {
  const Result help = kin({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("Exit codes"), std::string::npos) << help.out;
  EXPECT_TRUE(help.err.empty());
  const Result version = kin({"--version"});
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("isc-kin (isc ", 0), 0u) << version.out;
  EXPECT_NE(version.out.find("commit "), std::string::npos) << version.out;
}

TEST(IscKin, UnknownOptionExitsTwo) {
  const Result r = kin({"--frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
}

TEST(IscKin, BatchOfGoodLinesExitsZero) {
  const Result r = kin({"--batch"}, "fk 0 0 0 0 0 0\njac 0.1 0.2 0.3 0.4 0.5 0.6\n");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(IscKin, BatchAnswersEveryLineInOrderAndReportsMalformedOnes) {
  const std::string input =
      "fk 0 0 0 0 0 0\n"
      "bogus\n"
      "jac 0 0 0 0 0 0\n"
      "ik 3 0 0 1 0 0 0\n"
      "fk 1 2\n"
      "fk 0.1 -0.8 1.9 0.4 0.7 -0.3\n";
  const Result r = kin({"--batch"}, input);
  ASSERT_EQ(r.code, 1);  // three lines failed: the exit code says so
  EXPECT_NE(r.err.find("3 requests failed"), std::string::npos) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::string> out;
  for (std::string l; std::getline(lines, l);) out.push_back(l);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(numbers(out[0]).size(), 7u);
  EXPECT_EQ(out[1].rfind("error: ", 0), 0u);
  EXPECT_EQ(numbers(out[2]).size(), 36u);
  EXPECT_EQ(out[3].rfind("error: ", 0), 0u);
  EXPECT_EQ(out[4].rfind("error: ", 0), 0u);
  EXPECT_EQ(out[5], kin({"fk", "0.1", "-0.8", "1.9", "0.4", "0.7", "-0.3"}).out.substr(0, out[5].size()));
}

}  // namespace
}  // namespace isc
