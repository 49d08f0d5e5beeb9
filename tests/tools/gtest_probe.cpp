// gtest_probe.cpp — a GoogleTest binary for the tests of scripts/run_tests.py
// (tests/python/test_run_tests.py): one test passes, one skips when PROBE_SKIP is set,
// one fails when PROBE_FAIL is set, one is disabled. Built without any test case (the
// macro GTEST_PROBE_EMPTY) it is the "binary that runs nothing".
#include <gtest/gtest.h>

#include <cstdlib>

#ifndef GTEST_PROBE_EMPTY
TEST(Probe, Passes) { EXPECT_EQ(1 + 1, 2); }

TEST(Probe, SkipsWhenAsked) {
    if (std::getenv("PROBE_SKIP")) GTEST_SKIP() << "PROBE_SKIP is set";
    EXPECT_TRUE(true);
}

TEST(Probe, FailsWhenAsked) { EXPECT_EQ(std::getenv("PROBE_FAIL"), nullptr) << "PROBE_FAIL is set"; }

TEST(Probe, DISABLED_NeverRuns) { FAIL() << "a disabled test ran"; }
#endif
