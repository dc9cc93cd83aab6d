// docs/configuration.md is the reference users read: it must name every section a scenario has.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "conisim/config/scenario.hpp"

namespace conisim {
namespace {

/// Collects the top-level keys of a struct's visit().
struct TopLevelKeys {
  std::vector<std::string> keys;
  template <class T> void operator()(const char* key, T&) { keys.emplace_back(key); }
  template <class T> void operator()(const char* key, T&, const char*, const Check&) { keys.emplace_back(key); }
};

TEST(ConfigurationDocs, NameEverySectionOfAScenario) {
  std::ifstream in(std::string(CONISIM_SOURCE_DIR) + "/docs/configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  Scenario sc;
  TopLevelKeys top;
  sc.visit(top);
  ASSERT_GE(top.keys.size(), 14u);  // name, sim, uav, ugv, ..., faults
  for (const std::string& key : top.keys)
    EXPECT_NE(text.str().find("`" + key + "`"), std::string::npos)
        << "docs/configuration.md does not name `" << key << "`";
}

}  // namespace
}  // namespace conisim
