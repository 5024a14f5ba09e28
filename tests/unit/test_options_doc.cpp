// docs/options.md is the generated option reference: it must match the schemas;
// and every file in inputs/ must load against its schema (case files, flutter
// boundary files and the case files these name), so no committed input
// carries a stale or misspelt key.
#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config.hpp"
#include "driver/case_schema.hpp"
#include "structure/structure_options.hpp"

TEST(OptionsDoc, DocsMatchTheSchemas) {
  std::ifstream in(std::string(OSPREY_SOURCE_DIR) + "/docs/options.md");
  ASSERT_TRUE(in) << "docs/options.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), osprey::driver::options_reference())
      << "docs/options.md is stale: regenerate with `osprey options > docs/options.md`";
}

TEST(OptionsDoc, EveryInputFileLoads) {
  namespace fs = std::filesystem;
  using osprey::Config;
  using osprey::Schema;
  Schema cases;
  osprey::driver::declare_case_options(cases);
  const Schema boundary = osprey::structure::flutter_boundary_schema();
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(OSPREY_SOURCE_DIR) + "/inputs")) {
    if (e.path().extension() != ".toml") continue;
    const std::string f = e.path().string();
    try {
      const toml::table t = toml::parse_file(f);
      if (t.contains("sweep")) continue;  // osprey sweep files: a base case plus overrides
      if (t.contains("flutter")) {
        const Config c = Config::load(boundary, f, {});
        if (c.string("flutter.aero") == "cfd") Config::load(cases, c.file("flutter.case"), {});
      } else {
        Config::load(cases, f, {});
      }
      ++n;
    } catch (const std::exception& x) {
      ADD_FAILURE() << f << ": " << x.what();
    }
  }
  EXPECT_GE(n, 20);
}
