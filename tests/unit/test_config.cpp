// TOML validation: every error names the file, the key and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/config.hpp"
#include "core/error.hpp"

using namespace osprey;

namespace {
Schema schema() {
  Schema s;
  s.add("flow.mach", OptType::Real, "Mach").min(0.0, true).max(5.0);
  s.add("flow.alpha_deg", OptType::Real, "alpha").def(0.0).range(-90, 90);
  s.add("run.max_iterations", OptType::Int, "its").def(100).range(1, 1e9);
  s.choice("numerics.smoothing", {"off", "constant"}, "smoothing").def("constant");
  s.add("numerics.rk_alpha", OptType::RealList, "alphas")
      .def(std::vector<double>{0.5, 1.0})
      .range(0, 1);
  s.add("grid.file", OptType::File, "grid").optional();
  s.add("output.plots", OptType::Bool, "plots").def(true);
  s.add("output.tags", OptType::StringList, "tags").def(std::vector<std::string>{});
  return s;
}

std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  const Schema s = schema();
  try {
    Config::parse(s, toml, "case.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ValidFileAndDefaults) {
  const Schema s = schema();
  const Config c = Config::parse(s, "[flow]\nmach = 0.8\n[run]\nmax_iterations = 5\n", "case.toml");
  EXPECT_DOUBLE_EQ(c.real("flow.mach"), 0.8);
  EXPECT_DOUBLE_EQ(c.real("flow.alpha_deg"), 0.0);
  EXPECT_EQ(c.integer("run.max_iterations"), 5);
  EXPECT_EQ(c.string("numerics.smoothing"), "constant");
  EXPECT_EQ(c.reals("numerics.rk_alpha").size(), 2u);
  EXPECT_FALSE(c.has("grid.file"));
  EXPECT_TRUE(c.boolean("output.plots"));
}

TEST(Config, UnknownKeyIsNamedWithASuggestion) {
  const std::string m = error_of("[flow]\nmach = 0.8\nmahc = 0.7\n");
  EXPECT_NE(m.find("case.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("flow.mahc"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("flow.mach"), std::string::npos) << m;  // did you mean
}

TEST(Config, WrongTypeOutOfRangeMissingAndBadChoice) {
  EXPECT_NE(error_of("[flow]\nmach = \"fast\"\n").find("expected a number"), std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 7.0\n").find("outside the allowed range"), std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.0\n").find("(0, 5]"), std::string::npos);
  EXPECT_NE(error_of("[flow]\nalpha_deg = 1.0\n").find("'flow.mach': required key is missing"),
            std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.5\n[numerics]\nsmoothing = \"lots\"\n")
                .find("not one of: off, constant"),
            std::string::npos);
  EXPECT_NE(
      error_of("[flow]\nmach = 0.5\n[run]\nmax_iterations = 2.5\n").find("expected a integer"),
      std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.5\n[numerics]\nrk_alpha = [0.5, 2.0]\n").find("outside"),
            std::string::npos);
  EXPECT_NE(
      error_of("[flow]\nmach = 0.5\n[grid]\nfile = \"/no/such/grid.x\"\n").find("file not found"),
      std::string::npos);
}

TEST(Config, SyntaxErrorsGiveLineAndColumn) {
  const std::string m = error_of("[flow]\nmach = = 0.8\n");
  EXPECT_NE(m.find("case.toml:2:"), std::string::npos) << m;
}

TEST(Config, OverridesAreValidatedLikeTheFile) {
  const Schema s = schema();
  const Config c = Config::parse(s, "[flow]\nmach = 0.8\n", "case.toml",
                                 {"flow.mach=0.5", "numerics.smoothing=off", "output.plots=false"});
  EXPECT_DOUBLE_EQ(c.real("flow.mach"), 0.5);
  EXPECT_EQ(c.string("numerics.smoothing"), "off");  // a bare word is a string
  EXPECT_FALSE(c.boolean("output.plots"));
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"flow.speed=2"})
                .find("--set 'flow.speed=2': key 'flow.speed'"),
            std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"flow.mach"}).find("expected section.key=value"),
            std::string::npos);
}

TEST(Config, MarkdownListsEveryKey) {
  const std::string md = schema().markdown("Options");
  for (const char* k : {"`mach`", "`alpha_deg`", "`max_iterations`", "`smoothing`", "`rk_alpha`"})
    EXPECT_NE(md.find(k), std::string::npos) << k;
  EXPECT_NE(md.find("**required**"), std::string::npos);
}

// A list of strings (e.g. flutter.mach_case_set) reads, refuses other element
// types, and dump() writes TOML that reads back to the same values, quotes and
// backslashes included.
TEST(Config, StringListsReadAndDumpBack) {
  const Schema s = schema();
  const Config c = Config::parse(
      s, "[flow]\nmach = 0.8\n[output]\ntags = [\"0.9: a.b=1\", 'say \"hi\" \\\\ ok']\n",
      "case.toml");
  ASSERT_EQ(c.strings("output.tags").size(), 2u);
  EXPECT_EQ(c.strings("output.tags")[0], "0.9: a.b=1");
  EXPECT_EQ(c.strings("output.tags")[1], "say \"hi\" \\\\ ok");
  EXPECT_TRUE(Config::parse(s, "[flow]\nmach = 0.8\n", "case.toml").strings("output.tags").empty());
  const Config back = Config::parse(s, c.dump(), "dump.toml");
  EXPECT_EQ(back.strings("output.tags"), c.strings("output.tags"));
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n[output]\ntags = [\"a\", 2]\n")
                .find("'output.tags': expected a list of strings"),
            std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"output.tags=\"a\""}).find("list of strings"),
            std::string::npos);
}

// Integers are kept in an int by most callers: a value past the declared range,
// or past int where a side is open, is refused with the value as given instead
// of wrapping (2147483648 read as -2147483648) or rounding through a double.
TEST(Config, IntegersOutsideIntAreRefusedAsGiven) {
  Schema s;
  s.add("grid.cells", OptType::Int, "cells").def(8).min(4);
  s.add("grid.sizes", OptType::IntList, "sizes").def(std::vector<long long>{});
  s.add("run.steps", OptType::Int, "steps").def(1).range(1, 1e12);  // read into a long long
  auto err = [&](const std::vector<std::string>& sets) -> std::string {
    try {
      Config::parse(s, "", "case.toml", sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(Config::parse(s, "", "c", {"grid.cells=2147483647"}).integer("grid.cells"),
            2147483647LL);
  const std::string m = err({"grid.cells=2147483648"});
  EXPECT_NE(m.find("key 'grid.cells'"), std::string::npos) << m;
  EXPECT_NE(m.find("value 2147483648 is outside the allowed range [4, 2147483647]"),
            std::string::npos)
      << m;
  EXPECT_NE(err({"grid.sizes=[1, -2147483649]"}).find("value -2147483649 is outside"),
            std::string::npos);
  // Past 2^53 a double would round; past 2^63 converting it back is undefined.
  EXPECT_NE(err({"grid.cells=9223372036854775807"}).find("value 9223372036854775807"),
            std::string::npos);
  EXPECT_NE(err({"run.steps=1000000000001"}).find("value 1000000000001"), std::string::npos);
  EXPECT_EQ(Config::parse(s, "", "c", {"run.steps=1000000000000"}).integer("run.steps"),
            1000000000000LL);
  Schema big;
  big.add("run.n", OptType::Int, "n").def(1).range(1, 9007199254740992.0);  // 2^53
  EXPECT_THROW(Config::parse(big, "[run]\nn = 9007199254740993\n", "c"), InputError);
}

// A check that combines keys blames Config::source(): with overrides it names
// them, since either may be the culprit; a bad override names its argument.
TEST(Config, OverridesAreNamedWhereTheyMayBeTheCause) {
  const Schema s = schema();
  const Config c = Config::parse(s, "[flow]\nmach = 0.8\n", "case.toml",
                                 {"run.max_iterations=5", "flow.alpha_deg=2"});
  EXPECT_EQ(c.source(), "case.toml with --set 'run.max_iterations=5' --set 'flow.alpha_deg=2'");
  EXPECT_EQ(c.origin("flow.mach"), "case.toml");
  EXPECT_EQ(c.origin("run.max_iterations"), "--set 'run.max_iterations=5'");
  EXPECT_EQ(c.origin("numerics.smoothing"), "the default");
  EXPECT_EQ(Config::parse(s, "[flow]\nmach = 0.8\n", "case.toml").source(), "case.toml");
  const std::string m =
      error_of("[flow]\nmach = 0.8\n", {"run.max_iterations=5", "run.max_iterations=x"});
  EXPECT_NE(m.find("--set 'run.max_iterations=x': key 'run.max_iterations'"), std::string::npos)
      << m;
  EXPECT_EQ(m.find("case.toml"), std::string::npos) << m;
  // A value that is two TOML keys would lose the second one silently.
  EXPECT_NE(
      error_of("[flow]\nmach = 0.8\n", {"flow.mach=0.5\nalpha_deg = 3"}).find("not one TOML value"),
      std::string::npos);
  // An empty file name is refused as such (std::filesystem::absolute throws on it).
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"grid.file="}).find("empty file name"),
            std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"grid.file=\"\""}).find("empty file name"),
            std::string::npos);
}

// dump() is the run record (out/<case>/case.toml): it must be TOML that reads
// back to the same values, for a section whose keys are declared apart (the
// viscous options add [numerics] keys after other sections), strings with
// control characters, and reals that 12 digits would round.
TEST(Config, RunRecordReadsBackToTheSameValues) {
  Schema s;
  s.add("numerics.cfl", OptType::Real, "cfl").def(2.0 / 3.0);
  s.add("grid.cells", OptType::Int, "cells").def(8);
  s.add("numerics.eps", OptType::Real, "eps").def(0.1);
  s.add("case.name", OptType::String, "name").def("");
  s.add("case.tags", OptType::StringList, "tags").def(std::vector<std::string>{});
  s.add("flow.alphas", OptType::RealList, "alphas").def(std::vector<double>{});
  const Config c = Config::parse(
      s, "[numerics]\neps = 0.30000000000000004\n[flow]\nalphas = [-0.0, 1e300, 5e-324]\n",
      "case.toml", {"case.name=\"a\\nb\\t\\u0001\\u007f\\\"q\\\\\"", "case.tags=[\"x\\ry\"]"});
  const std::string record = c.dump();
  Config back = Config::parse(s, "", "empty");
  ASSERT_NO_THROW(back = Config::parse(s, record, "record.toml")) << record;
  EXPECT_EQ(back.real("numerics.cfl"), 2.0 / 3.0) << record;
  EXPECT_EQ(back.real("numerics.eps"), 0.30000000000000004) << record;
  EXPECT_EQ(back.string("case.name"), "a\nb\t\x01\x7f\"q\\") << record;
  EXPECT_EQ(back.strings("case.tags"), std::vector<std::string>{"x\ry"}) << record;
  const std::vector<double> a = back.reals("flow.alphas");
  ASSERT_EQ(a.size(), 3u) << record;
  EXPECT_TRUE(std::signbit(a[0])) << record;
  EXPECT_EQ(a[1], 1e300);
  EXPECT_EQ(a[2], 5e-324);
  EXPECT_EQ(back.dump(), record);
  // The option reference keeps its 12 digits.
  EXPECT_NE(s.markdown("o").find("`0.666666666667`"), std::string::npos);
}

// A run record read by a later build (flutter-boundary --resume): only the
// options that build added, at their defaults, may differ; a changed value, a
// key the later build lacks or a new key given explicitly makes it another case.
TEST(Config, ResolvedCaseDiffTellsAddedDefaultsFromChanges) {
  const Schema old_schema = schema();
  Schema new_schema = schema();
  new_schema.add("run.new_key", OptType::Int, "added later").def(3);
  const std::string text = "[flow]\nmach = 0.8\n";
  const std::string record = Config::parse(old_schema, text, "case.toml").dump();

  const ResolvedCaseDiff later = diff_resolved_cases(record, Config::parse(new_schema, text, "c"));
  EXPECT_TRUE(later.same_but_added_defaults());
  EXPECT_EQ(later.added_default, std::vector<std::string>{"run.new_key"});
  EXPECT_TRUE(diff_resolved_cases(record, Config::parse(old_schema, text, "c")).changed.empty());

  const ResolvedCaseDiff given =
      diff_resolved_cases(record, Config::parse(new_schema, text, "c", {"run.new_key=3"}));
  EXPECT_FALSE(given.same_but_added_defaults());
  EXPECT_EQ(given.added_given, std::vector<std::string>{"run.new_key"});

  const ResolvedCaseDiff changed = diff_resolved_cases(
      record, Config::parse(new_schema, "[flow]\nmach = 0.85\n", "c", {"output.tags=[\"a b\"]"}));
  EXPECT_FALSE(changed.same_but_added_defaults());
  ASSERT_EQ(changed.changed.size(), 2u);
  EXPECT_EQ(changed.changed[0], "flow.mach (0.8 -> 0.85)");
  EXPECT_EQ(changed.changed[1], "output.tags ([] -> [\"a b\"])");

  const std::string newer = Config::parse(new_schema, text, "c").dump();
  const ResolvedCaseDiff removed = diff_resolved_cases(newer, Config::parse(old_schema, text, "c"));
  EXPECT_FALSE(removed.same_but_added_defaults());
  EXPECT_EQ(removed.removed, std::vector<std::string>{"run.new_key"});
  // Every key of the record is read back, sections included.
  EXPECT_EQ(dump_entries(newer).at("flow.mach"), "0.8");
  EXPECT_EQ(dump_entries(newer).size(), dump_entries(record).size() + 1);
}

// A bare --set word is taken as a string; TOML text is UTF-8, so one that is
// not would make a run record that does not read back.
TEST(Config, BareOverrideWordsMustBeUtf8) {
  Schema s;
  s.add("case.name", OptType::String, "name").def("");
  EXPECT_EQ(Config::parse(s, "", "c", {"case.name=caf\xc3\xa9"}).string("case.name"),
            "caf\xc3\xa9");
  for (const char* bad :
       {"case.name=a\xff", "case.name=\xc3", "case.name=\xed\xa0\x80x", "case.name=\xc0\xafx"}) {
    try {
      Config::parse(s, "", "c", {bad});
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not UTF-8"), std::string::npos) << e.what();
    }
  }
}

// toml++ parses a dotted key by recursion, one level per part: 60 000 parts
// (a 120 KB line) overflowed the stack (a segfault of `osprey run`). Lines
// with more than 65 key parts are refused first; dots in numbers, strings and
// comments do not count.
TEST(Config, DeeplyDottedKeysAreRefusedBeforeTheParser) {
  std::string deep = "a";
  for (int k = 0; k < 100000; ++k) deep += ".a";
  for (const std::string& t : {deep + " = 1\n", "[" + deep + "]\n", "x = {" + deep + " = 1}\n"}) {
    const std::string m = error_of("[flow]\nmach = 0.5\n" + t);
    EXPECT_NE(m.find("case.toml:3: keys of more than 65 dotted parts"), std::string::npos) << m;
  }
  EXPECT_NE(error_of("[flow]\nmach = 0.5\n", {"output.tags={" + deep + " = 1}"})
                .find("--set 'output.tags={a.a.a"),
            std::string::npos);
  // 65 parts reach toml++ (an unknown key); numbers, strings and comments pass.
  std::string parts = "a";
  for (int k = 0; k < 64; ++k) parts += ".a";
  EXPECT_NE(error_of(parts + " = 1\n").find("unknown key"), std::string::npos);
  std::string floats = "[", dots(1000, '.');
  for (int k = 0; k < 300; ++k) floats += (k ? ", 0." : "0.") + std::to_string(k);
  const Schema s = schema();
  const Config c =
      Config::parse(s,
                    "[flow]\nmach = 0.5 # " + dots + "\n[numerics]\nrk_alpha = " + floats +
                        "]\n[output]\ntags = [\"" + dots + "\", '" + dots + "', \"\"\"\n" + dots +
                        "\\\n\"\"\"]\n",
                    "case.toml");
  EXPECT_EQ(c.strings("output.tags").size(), 3u);
}

// File names the file system refuses are missing files to the user: a name
// past NAME_MAX made std::filesystem::exists throw filesystem_error (exit 1,
// "osprey: error"), and a case "file" that is a folder read as an empty file.
TEST(Config, FileNamesTheFileSystemRefusesAreInputErrors) {
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n[grid]\nfile = \"" + std::string(5000, 'x') + "\"\n")
                .find("file not found"),
            std::string::npos);
  EXPECT_NE(error_of("[flow]\nmach = 0.8\n", {"grid.file=" + std::string(5000, 'y')})
                .find("file not found"),
            std::string::npos);
  try {
    Config::load(schema(), std::filesystem::temp_directory_path().string());
    ADD_FAILURE() << "a folder loaded as a case file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}
