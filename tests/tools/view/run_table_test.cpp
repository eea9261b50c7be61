// GIVEN a run's CSV, WHEN isc-view reads it, THEN rows are found by time and columns by name,
// whatever order or extra columns a later version writes; a malformed file names the line.
#include "tools/view/run_table.hpp"

#include <gtest/gtest.h>

namespace isc::view {
namespace {

TEST(RunTable, NearestRowByBisectionAndTheEarlierOfTwoEquals) {
  const RunTable t = RunTable::parseCsv("t,q_1\n0,10\n0.1,11\n0.2,12\n0.3,13\n", "x.csv");
  ASSERT_EQ(t.rows(), 4u);
  EXPECT_EQ(t.nearest(-5.0), 0u);
  EXPECT_EQ(t.nearest(0.14), 1u);
  EXPECT_EQ(t.nearest(0.16), 2u);
  EXPECT_EQ(t.nearest(0.25), 2u);  // halfway: the earlier row
  EXPECT_EQ(t.nearest(99.0), 3u);
  EXPECT_EQ(t.nearest(std::nan("")), 4u);  // no row for a non-number
}

TEST(RunTable, AnAppendedRecordingAfterARestartIsSearchedWhole) {
  // isc-record appends after a firmware restart: t starts again at 0.
  const RunTable t = RunTable::parseCsv("t,u\n0,0\n1,0.1\n2,0.2\n0.5,0.7\n1.5,0.8\n", "x.csv");
  EXPECT_EQ(t.nearest(0.45), 3u);
  EXPECT_EQ(t.nearest(1.9), 2u);
}

TEST(RunTable, ColumnsByNameWithExtraColumnsAndNulls) {
  const RunTable t = RunTable::parseCsv("t,img_g_x,u\n0,nan,0.5\n", "x.csv");
  EXPECT_EQ(t.column("u"), 2);
  EXPECT_EQ(t.column("nope"), -1);
  EXPECT_DOUBLE_EQ(t.value(0, "nope", -3.0), -3.0);
  const Json row = t.rowJson(0);
  EXPECT_EQ(row.begin().key(), "t");
  EXPECT_TRUE(row["img_g_x"].is_null());
  EXPECT_DOUBLE_EQ(row["u"].get<double>(), 0.5);
}

TEST(RunTable, SeriesIsDecimatedToTheAskedNumberOfPoints) {
  std::string csv = "t,a\n";
  for (int i = 0; i < 1000; ++i) csv += std::to_string(i * 0.01) + "," + std::to_string(i) + "\n";
  const RunTable t = RunTable::parseCsv(csv, "x.csv");
  const Json s = t.series({"a", "missing"}, 1.0, 5.0, 100);
  EXPECT_FALSE(s.contains("missing"));
  EXPECT_LE(s["a"].size(), 100u);
  EXPECT_GE(s["t"].front().get<double>(), 1.0 - 1e-12);
  EXPECT_LE(s["t"].back().get<double>(), 5.0 + 1e-12);
}

TEST(RunTable, AMalformedFileNamesTheLineAndTheColumn) {
  EXPECT_THROW(RunTable::parseCsv("", "e.csv"), std::runtime_error);
  EXPECT_THROW(RunTable::parseCsv("u,t\n1,2\n", "e.csv"), std::runtime_error);
  try {
    RunTable::parseCsv("t,u\n0,1\n0.1,x\n", "bad.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column u"), std::string::npos) << e.what();
  }
  try {
    RunTable::parseCsv("t,u\n0,1,2\n", "short.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isc::view
