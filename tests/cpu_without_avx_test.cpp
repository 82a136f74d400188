// The build must run, and give the same results, on a CPU without AVX: the
// ray casts and readings have AVX-512 and AVX2 clones beside a plain one,
// chosen when the program loads, and the contact solver an AVX-512 path beside
// the one-at-a-time solve. On an AVX-512 machine only the widest paths run,
// so this test runs the same binary under qemu's x86-64 emulation of a
// Westmere (SSE4.2, no AVX), where the loader picks the plain ones, and of a
// Haswell (AVX2), and asks for the same runs to the bit. tools/setup.sh installs qemu-user for the tests.
//
// glibc's libm has its own variants: on a CPU with FMA it runs exp, log, sin,
// cos, atan2, pow... compiled with FMA, whose last bits differ from the plain
// ones now and then (docs/performance.md, "On other CPUs"). So the Westmere
// run is compared with a native run told by GLIBC_TUNABLES not to use them:
// what differs then is forage's own code.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/forage_process.hpp"

namespace {

// The command's standard output (its progress lines on standard error are left out).
std::string output_of(const std::string& command) {
  const auto run = forage::test_support::run_shell("{ " + command + " 2> /dev/null; }");
  EXPECT_EQ(run.status, 0) << command;
  return run.output;
}

bool qemu_available() { return std::system("command -v qemu-x86_64 > /dev/null 2>&1") == 0; }

// The runs' rows, without the provenance (which names the machine's time).
nlohmann::json runs_of(const std::string& prefix, const std::string& arguments) {
  const std::string command = prefix + std::string(FORAGE_BINARY) + " evaluate " + arguments + " --json --threads 1";
  const nlohmann::json result = nlohmann::json::parse(output_of(command));
  return result.at("evaluations");
}

// Westmere (no AVX) runs the plain paths; Haswell (AVX2, no AVX-512) the AVX2
// clones and the one-at-a-time contact solve.
void expect_same_without_avx(const std::string& arguments) {
  if (!qemu_available()) GTEST_SKIP() << "qemu-x86_64 (Debian's qemu-user) is not installed";
  const nlohmann::json native = runs_of("", arguments);
  ASSERT_FALSE(native.empty());
  EXPECT_EQ(native, runs_of("qemu-x86_64 -cpu Haswell ", arguments)) << "Haswell: " << arguments;
  const nlohmann::json native_plain_libm = runs_of("GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA ", arguments);
  EXPECT_EQ(native_plain_libm, runs_of("qemu-x86_64 -cpu Westmere ", arguments)) << "Westmere: " << arguments;
}

}  // namespace

// Run only under qemu, by the test below: the CPU it sees has no AVX.
TEST(CpuWithoutAvx, DISABLED_SeesNoAvx) {
  EXPECT_FALSE(__builtin_cpu_supports("avx"));
  EXPECT_FALSE(__builtin_cpu_supports("avx2"));
  EXPECT_FALSE(__builtin_cpu_supports("avx512f"));
}

TEST(CpuWithoutAvx, DISABLED_SeesAvx2ButNoAvx512) {
  EXPECT_TRUE(__builtin_cpu_supports("avx2"));
  EXPECT_FALSE(__builtin_cpu_supports("avx512f"));
}

TEST(CpuWithoutAvx, TheQemuCpusHaveWhatTheComparisonsNeed) {
  if (!qemu_available()) GTEST_SKIP() << "qemu-x86_64 (Debian's qemu-user) is not installed";
  // Otherwise the comparisons below would run the same paths twice.
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string probe = " --gtest_also_run_disabled_tests --gtest_filter=CpuWithoutAvx.";
  output_of("qemu-x86_64 -cpu Westmere " + self + probe + "DISABLED_SeesNoAvx > /dev/null 2>&1");
  output_of("qemu-x86_64 -cpu Haswell " + self + probe + "DISABLED_SeesAvx2ButNoAvx512 > /dev/null 2>&1");
}

TEST(CpuWithoutAvx, ACrowdAtTheNestGivesTheSameRuns) {
  // 48 robots for two minutes: every look casts rays at neighbours, bodies press.
  expect_same_without_avx("CPFA_u -d uniform --trials 2 --set robots=48 --set duration=120");
}

TEST(CpuWithoutAvx, ALargeJamGivesTheSameRuns) {
  // 240 robots in the default arena: the tick's pair search and contacts in waves.
  expect_same_without_avx("CPFA_c -d clustered --trials 1 --set robots=240 --set duration=30");
}

TEST(CpuWithoutAvx, DdsaAndAdmaGiveTheSameRuns) {
  expect_same_without_avx("DDSA -d powerlaw --trials 1 --set duration=300");
  expect_same_without_avx("ADMA -d clustered --trials 1 --set duration=300");
}
