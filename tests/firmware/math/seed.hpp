// Replayable randomness for the math property tests.
//
// Every randomized test draws from std::mt19937_64 seeded with test_seed(): a fixed default so
// CI is deterministic, or the value of the environment variable WINDHOVER_SEED (decimal or
// 0x-prefixed hex) to explore or to replay a reported failure:
//   WINDHOVER_SEED=0x1234 build/bin/windhover_math_tests --gtest_filter='*Random*'
// The seed is printed on stdout and recorded as the gtest property "seed" (in --gtest_output
// XML/JSON). WINDHOVER_CASES overrides the number of cases per randomized test.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace windhover::math::test {

inline constexpr std::uint64_t kDefaultSeed = 0x57'1D'40'7E'20'25'00'03ULL;
inline constexpr std::uint64_t kDefaultCases = 1'000'000;

inline std::uint64_t env_u64(const char* name, std::uint64_t fallback) {
  const char* s = std::getenv(name);
  if (s == nullptr || *s == '\0') return fallback;
  return std::strtoull(s, nullptr, 0);
}

inline std::uint64_t test_seed() { return env_u64("WINDHOVER_SEED", kDefaultSeed); }
inline std::uint64_t test_cases() { return env_u64("WINDHOVER_CASES", kDefaultCases); }

/// A generator seeded with test_seed(), after printing and recording the seed.
inline std::mt19937_64 seeded_rng() {
  const std::uint64_t seed = test_seed();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::printf("[   seed   ] %s.%s: WINDHOVER_SEED=0x%016llx cases=%llu\n",
              info != nullptr ? info->test_suite_name() : "?",
              info != nullptr ? info->name() : "?", static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(test_cases()));
  std::fflush(stdout);
  ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return std::mt19937_64(seed);
}

}  // namespace windhover::math::test
