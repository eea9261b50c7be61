// The CPU-level check: what an older CPU lacks is named, level by level, and this machine
// (which runs the build) lacks nothing of it.
#include "firmware/runtime/cpu_level.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace isc {
namespace {

/// An x86-64-v2 CPU without AVX and the rest: a typical older industrial PC.
bool sandyBridgeLess(const char* feature) {
  for (const char* lacking : {"avx", "avx2", "bmi", "bmi2", "fma"}) {
    if (std::strcmp(feature, lacking) == 0) return false;
  }
  return std::strncmp(feature, "avx512", 6) != 0;
}

bool everything(const char*) { return true; }

TEST(CpuLevel, AnOlderCpuIsToldWhatItLacksForEachLevel) {
  char missing[160];
  EXPECT_EQ(missingCpuFeatures("x86-64-v3", sandyBridgeLess, missing, sizeof missing), 5);
  EXPECT_STREQ(missing, "avx avx2 bmi bmi2 fma");
  EXPECT_EQ(missingCpuFeatures("x86-64-v4", sandyBridgeLess, missing, sizeof missing), 10);
  EXPECT_EQ(std::string(missing).rfind("avx512vl"), std::string(missing).size() - 8);
  EXPECT_EQ(missingCpuFeatures("x86-64-v2", sandyBridgeLess, missing, sizeof missing), 0);
  EXPECT_STREQ(missing, "");
  EXPECT_EQ(missingCpuFeatures("x86-64", sandyBridgeLess, missing, sizeof missing), 0);
  EXPECT_EQ(missingCpuFeatures("x86-64-v4", everything, missing, sizeof missing), 0);
}

TEST(CpuLevel, ACpuNameOrNativeIsNotChecked) {
  char missing[16] = "stale";
  EXPECT_EQ(missingCpuFeatures("native", sandyBridgeLess, missing, sizeof missing), -1);
  EXPECT_EQ(missingCpuFeatures("", sandyBridgeLess, missing, sizeof missing), -1);
  EXPECT_EQ(missingCpuFeatures("skylake", sandyBridgeLess, missing, sizeof missing), -1);
  EXPECT_STREQ(missing, "");
}

TEST(CpuLevel, ASmallBufferIsTruncatedNotOverrun) {
  char missing[8];
  EXPECT_EQ(missingCpuFeatures("x86-64-v3", sandyBridgeLess, missing, sizeof missing), 5);
  EXPECT_LT(std::strlen(missing), sizeof missing);
}

TEST(CpuLevel, ThisMachineHasTheLevelThisBuildIsFor) {
  __builtin_cpu_init();
  char missing[160];
  const int count = missingCpuFeatures(cpuLevel(), hostCpuSupports, missing, sizeof missing);
  EXPECT_LE(count, 0) << "missing: " << missing;
  EXPECT_TRUE(hostCpuSupports("sse3"));  // every x86-64 PC of this century
  EXPECT_FALSE(hostCpuSupports("no-such-feature"));
}

}  // namespace
}  // namespace isc
