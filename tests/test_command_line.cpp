// The command line as declared: every --help lists every flag its command
// accepts, every command takes -h, --version and -q, and values keep the
// unit rules.

#include <gtest/gtest.h>

#include <cmath>

#include "cli/command_line.h"
#include "core/diagnostics.h"
#include "core/units.h"
#include "test_util.h"

using dzbrief::testing::CommandResult;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

namespace dzbrief {
namespace {

TEST(CommandLine, EveryHelpListsEveryFlagItsCommandDeclares) {
  const CommandLine cli;
  ASSERT_GE(cli.subcommands().size(), 8u);  // brief plan site-check site-render bench compare forecast verify
  for (const Subcommand& s : cli.subcommands()) {
    const std::string path = commandPath(*s.app);
    const CommandResult r = runDzbrief(path + " --help");
    EXPECT_EQ(r.status, 0) << path << "\n" << r.err;
    size_t flags = 0;
    for (const CLI::Option* o : s.app->get_options()) {
      for (const std::string& name : o->get_lnames()) {
        ++flags;
        EXPECT_NE(r.out.find("--" + name), std::string::npos) << path << " --help does not list --" << name;
      }
      if (o->get_positional())
        EXPECT_NE(r.out.find(o->get_name()), std::string::npos) << path << " --help does not list " << o->get_name();
    }
    EXPECT_GE(flags, 3u) << path;  // --help, --version, --quiet at least
    EXPECT_NE(r.out.find("exit status"), std::string::npos) << path;
    EXPECT_NE(r.out.find("Usage: dzbrief " + path), std::string::npos) << r.out;
  }
}

TEST(CommandLine, EveryCommandTakesShortHelpAndVersion) {
  const CommandLine cli;
  for (const Subcommand& s : cli.subcommands()) {
    const std::string path = commandPath(*s.app);
    const CommandResult h = runDzbrief(path + " -h");
    EXPECT_EQ(h.status, 0) << path << "\n" << h.err;
    const CommandResult v = runDzbrief(path + " --version");
    EXPECT_EQ(v.status, 0) << path << "\n" << v.err;
    EXPECT_EQ(v.out, "dzbrief " DZBRIEF_VERSION "\n") << path;
  }
}

TEST(CommandLine, ADoubleDashEndsTheFlagsAndQuietSilencesProgress) {
  ScratchDir out;
  const std::string base = "plan --site " + sourcePath("sites/paper-sample.json") + " --out " + out.path() +
                           " --iterations 1500";
  const CommandResult loud = runDzbrief(base + " --");
  EXPECT_EQ(loud.status, 0) << loud.err;
  const CommandResult brief = runDzbrief("brief -q --site " + sourcePath("sites/paper-sample.json") + " --out " +
                                         out.path() + "/b --wind-grid 0:0:45@5kt --iterations 1500");
  EXPECT_EQ(brief.status, 0) << brief.err;
  EXPECT_EQ(brief.err.find("[1/1]"), std::string::npos) << brief.err;  // no progress line
  EXPECT_NE(brief.err.find("1 of 1 conditions verified"), std::string::npos) << brief.err;  // the result still prints
}

// Golden values, exact to 1e-12 m/s: every unit spelling the issue lists.
TEST(Units, SpeedSpellings) {
  const struct {
    const char* text;
    double ms;
  } cases[] = {{"10kt", knotsToMs(10)}, {"10KT", knotsToMs(10)},  {"10kn", knotsToMs(10)}, {"10kts", knotsToMs(10)},
               {"5ms", 5.0},           {"5m/s", 5.0},             {"12mph", 12 * kMsPerMph}, {"20kmh", 20 / 3.6},
               {"20km/h", 20 / 3.6},   {"0kt", 0.0},              {"2.5ms", 2.5}};
  for (const auto& c : cases) EXPECT_NEAR(parseSpeed("--x", c.text), c.ms, 1e-12) << c.text;
  // Expected failures: no unit, a unit alone, not a number, negative, absurd, NaN, infinite, empty.
  for (const char* bad : {"10", "kt", "tenkt", "-1kt", "1000kt", "nankt", "infms", "", "10 kt", "10knots"})
    EXPECT_THROW(parseSpeed("--x", bad), InputError) << bad;
}

TEST(Units, LengthSpellings) {
  EXPECT_NEAR(parseLength("--x", "1000ft"), 304.8, 1e-9);
  EXPECT_NEAR(parseLength("--x", "300m"), 300.0, 1e-12);
  EXPECT_NEAR(parseLength("--x", "-600"), -600.0, 1e-12);  // a bare number is metres
  for (const char* bad : {"ft", "1e999m", "nan", "", "3 ft"}) EXPECT_THROW(parseLength("--x", bad), InputError) << bad;
}

TEST(CommandLine, NearestNameSuggestsOnlyLikelyTypos) {
  const std::vector<std::string> flags = {"--seed", "--site", "--speed", "--start", "--winds", "--wind-from"};
  EXPECT_EQ(nearestName("--sed", flags), "--seed");
  EXPECT_EQ(nearestName("--wind", flags), "--winds");
  EXPECT_EQ(nearestName("--frobnicate", flags), "");
}

}  // namespace
}  // namespace dzbrief
