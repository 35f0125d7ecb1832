#include "thicket/core/yaml_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "thicket/core/errors.h"

namespace thicket::core {
namespace {

std::string error_of(const std::string& text) {
  try {
    load_yaml_string(text, "t.yml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFile, ReadsAFileAndNamesWhatCannotBeRead) {
  const auto path =
      (std::filesystem::temp_directory_path() / "thicket_yaml_file_test.yml").string();
  std::ofstream(path) << "a:\n  b: [1, 2]\n";
  const YAML::Node root = load_yaml_file(path);
  EXPECT_EQ(root["a"]["b"][1].as<int>(), 2);
  EXPECT_EQ(yaml_where(path, root["a"]["b"]), path + ":2");
  try {
    load_yaml_file(path + ".absent", "world file");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ".absent: cannot open the world file");
  }
}

TEST(YamlFile, SyntaxErrorsAndDuplicateKeysNameTheLine) {
  EXPECT_EQ(error_of("a: 1\nb: [\n").rfind("t.yml:", 0), 0u);
  EXPECT_NE(error_of("a: 1\nb: [\n").find("not valid YAML"), std::string::npos);
  EXPECT_EQ(error_of("a: 1\nb: 2\na: 3\n"), "t.yml:3: duplicate key 'a'");
  EXPECT_EQ(error_of("list:\n  - {x: 1, y: 2}\n  - x: 1\n    x: 2\n"),
            "t.yml:4: duplicate key 'x'");
  EXPECT_EQ(error_of("a: {x: 1}\nb: {x: 1}\n"), "");  // the same key in two mappings is fine
}

TEST(YamlFile, ASecondDocumentIsRefused) {
  EXPECT_EQ(error_of("a: 1\n---\na: 2\n").rfind("t.yml:", 0), 0u);
  EXPECT_NE(error_of("a: 1\n---\na: 2\n").find("second YAML document"), std::string::npos);
  EXPECT_EQ(error_of("---\na: 1\n"), "");  // one document, marked
  EXPECT_EQ(error_of(""), "");
}

// Nested aliases that expand to 10^9 nodes ("billion laughs") are refused, not walked; a few
// aliases still read.
TEST(YamlFile, AliasesThatExpandBeyondBoundAreRefused) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string name = std::to_string(i), prev = std::to_string(i - 1);
    bomb += 'a';
    bomb += name + ": &a" + name + " [";
    for (int k = 0; k < 10; ++k) {
      bomb += k > 0 ? ", *a" : "*a";
      bomb += prev;
    }
    bomb += "]\n";
  }
  EXPECT_NE(error_of(bomb).find("YAML nodes once its aliases are expanded"), std::string::npos)
      << error_of(bomb);
  const YAML::Node ok = load_yaml_string("base: &b {x: 1}\ncopy: *b\n", "t.yml");
  EXPECT_EQ(ok["copy"]["x"].as<int>(), 1);
}

}  // namespace
}  // namespace thicket::core
