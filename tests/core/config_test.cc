#include "thicket/core/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"

namespace thicket::core {
namespace {

struct Opts {
  double radius_m = 1.0;
  int count = 3;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<double> xyz_m{0, 0, 0};
  double lo_m = 0, hi_m = 1;
};

struct Fixture : ::testing::Test {
  Opts o;
  ConfigSchema s;
  std::filesystem::path dir = test::scratch_dir();
  void SetUp() override {
    s.add("a.radius_m", &o.radius_m, "m", "a radius").min(0, true);
    s.add("a.count", &o.count, "", "a count").min(1).max(10);
    s.add("a.enabled", &o.enabled, "", "a switch");
    s.add("b.mode", &o.mode, "", "a mode").one_of({"fast", "slow"});
    s.add("b.xyz_m", &o.xyz_m, "m", "a point").size(3);
    s.add("b.lo_m", &o.lo_m, "m", "low end");
    s.add("b.hi_m", &o.hi_m, "m", "high end");
    s.check("b.hi_m", "must be >= b.lo_m", [this] { return o.hi_m >= o.lo_m; });
    std::filesystem::create_directories(dir);
  }
  std::string write(const std::string& name, const std::string& text) {
    auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Fixture, LoadsNestedKeysAndRecordsWhere) {
  auto path =
      write("ok.yml", "a:\n  radius_m: 2.5\n  count: 4\nb:\n  mode: slow\n  xyz_m: [1, 2, 3]\n");
  s.load_file(path);
  s.validate();
  EXPECT_DOUBLE_EQ(o.radius_m, 2.5);
  EXPECT_EQ(o.count, 4);
  EXPECT_EQ(o.mode, "slow");
  EXPECT_EQ(o.xyz_m, (std::vector<double>{1, 2, 3}));
  EXPECT_NE(s.dump().find("a.radius_m = 2.5 [m]"), std::string::npos);
  EXPECT_NE(s.dump().find(path + ":2"), std::string::npos);
}

TEST_F(Fixture, UnknownKeyNamesKeyFileLineAndSuggests) {
  auto path = write("unknown.yml", "a:\n  radius_m: 2\n  radious_m: 3\n");
  const std::string msg = error_of([&] { s.load_file(path); });
  EXPECT_NE(msg.find("a.radious_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean a.radius_m"), std::string::npos) << msg;
}

TEST_F(Fixture, WrongTypesAreNamed) {
  EXPECT_NE(error_of([&] {
              s.load_file(write("t1.yml", "a:\n  radius_m: wide\n"));
            }).find("a.radius_m (" + (dir / "t1.yml").string() + ":2): expected a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              s.load_file(write("t2.yml", "a:\n  count: 2.5\n"));
            }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              s.load_file(write("t3.yml", "a:\n  enabled: maybe\n"));
            }).find("true or false"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { s.load_file(write("t4.yml", "b:\n  xyz_m: 3\n")); }).find("list of numbers"),
      std::string::npos);
  EXPECT_NE(error_of([&] { s.load_file(write("t5.yml", "a: 3\n")); }).find("is a section"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.load_file(write("t6.yml", "a: [\n")); }).find("not valid YAML"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.load_file((dir / "absent.yml").string()); }).find("cannot open"),
            std::string::npos);
}

TEST_F(Fixture, RulesAreNamed) {
  EXPECT_NE(error_of([&] { s.set("a.radius_m=0"); }).find("a.radius_m = 0 (--set): must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set("a.count=11"); }).find("must be >= 1, <= 10"), std::string::npos);
  EXPECT_NE(error_of([&] { s.set("b.mode=medium"); }).find("one of fast|slow"), std::string::npos);
  EXPECT_NE(error_of([&] { s.set("b.xyz_m=[1, 2]"); }).find("3 values"), std::string::npos);
  s.set("b.lo_m=5");
  EXPECT_NE(error_of([&] { s.validate(); }).find("b.hi_m (default): must be >= b.lo_m"),
            std::string::npos);
  s.set("b.hi_m=6");
  EXPECT_NO_THROW(s.validate());
}

TEST_F(Fixture, SetParsesValuesAndRejectsBadAssignments) {
  s.set("a.radius_m=0.25");
  s.set("b.xyz_m=[4, 5, 6]");
  s.set("a.enabled=false");
  EXPECT_DOUBLE_EQ(o.radius_m, 0.25);
  EXPECT_EQ(o.xyz_m[2], 6);
  EXPECT_FALSE(o.enabled);
  EXPECT_NE(error_of([&] { s.set("a.radius"); }).find("expected key.path=value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set("c.x=1"); }).find("c.x (--set): unknown key"), std::string::npos);
}

TEST_F(Fixture, AKeyGivenNestedAndDottedInOneFileIsRefused) {
  const auto path = write("twice.yml", "a:\n  count: 2\na.count: 3\n");
  EXPECT_NE(error_of([&] {
              s.load_file(path);
            }).find("a.count (" + path + ":3): given twice (also at " + path + ":2)"),
            std::string::npos)
      << error_of([&] { s.load_file(path); });
  // Two files, or a file and --set, may set the same key: the later wins.
  s.load_file(write("once.yml", "a.count: 3\n"));
  s.set("a.count=4");
  EXPECT_EQ(o.count, 4);
}

TEST_F(Fixture, NestedListsAndMappingsAreConfigErrors) {
  EXPECT_NE(error_of([&] { s.set("b.xyz_m=[[1], 2, 3]"); }).find("nested lists"),
            std::string::npos);
  EXPECT_NE(error_of([&] { s.set("a.radius_m={x: 1}"); }).find("got a mapping"), std::string::npos);
  EXPECT_NE(
      error_of([&] { s.set("a.radius_m=-2", "--radius"); }).find("a.radius_m = -2 (--radius)"),
      std::string::npos);
}

TEST_F(Fixture, DumpYamlReloadsToTheSameValues) {
  s.set("a.radius_m=0.125");
  s.set("b.mode=slow");
  s.set("b.xyz_m=[7, 8, 9]");
  o.lo_m = 1.0 / 36;  // not a short decimal
  o.mode = "fast";
  const std::string yaml = s.dump_yaml();
  Opts fresh;
  ConfigSchema t;
  t.add("a.radius_m", &fresh.radius_m, "m", "");
  t.add("a.count", &fresh.count, "", "");
  t.add("a.enabled", &fresh.enabled, "", "");
  t.add("b.mode", &fresh.mode, "", "");  // written quoted
  t.add("b.xyz_m", &fresh.xyz_m, "m", "");
  t.add("b.lo_m", &fresh.lo_m, "m", "");
  t.add("b.hi_m", &fresh.hi_m, "m", "");
  t.load_string(yaml, "dump");
  EXPECT_DOUBLE_EQ(fresh.radius_m, 0.125);
  EXPECT_EQ(fresh.lo_m, 1.0 / 36);  // exactly
  EXPECT_EQ(fresh.mode, "fast");
  EXPECT_EQ(fresh.xyz_m, (std::vector<double>{7, 8, 9}));
  EXPECT_NE(yaml.find("# a radius [m] (> 0)"), std::string::npos) << yaml;
}

TEST(ConfigSchemaYaml, ASectionRegisteredInPiecesIsWrittenOnceAndReadsBack) {
  double a1 = 1, b1 = 2, a2 = 3, a3 = 4;
  ConfigSchema s;
  s.add("a.x.one_m", &a1, "m", "");
  s.add("b.one_m", &b1, "m", "");
  s.add("a.two_m", &a2, "m", "");
  s.add("a.x.three_m", &a3, "m", "");
  const std::string yaml = s.dump_yaml();
  EXPECT_EQ(yaml.find("a:\n"), yaml.rfind("a:\n")) << yaml;
  EXPECT_EQ(yaml.find("  x:\n"), yaml.rfind("  x:\n")) << yaml;
  // Each section where its first key was registered, keys in their order within it.
  EXPECT_LT(yaml.find("three_m"), yaml.find("two_m")) << yaml;
  EXPECT_LT(yaml.find("two_m"), yaml.find("b:\n")) << yaml;
  a1 = b1 = a2 = a3 = 0;
  s.load_string(yaml, "dump");
  EXPECT_EQ(a1, 1);
  EXPECT_EQ(b1, 2);
  EXPECT_EQ(a2, 3);
  EXPECT_EQ(a3, 4);
}

enum class Shape { kRound, kSquare };
const EnumNames<Shape>& enum_names(Shape) {
  static const EnumNames<Shape> names{{"round", Shape::kRound}, {"square", Shape::kSquare}};
  return names;
}

struct EnumFixture : Fixture {
  Shape shape = Shape::kRound;
  void SetUp() override {
    Fixture::SetUp();
    s.add_enum("c.shape", &shape, "a shape");
  }
};

TEST_F(EnumFixture, EnumsReadAndWriteTheirNames) {
  s.load_file(write("enum.yml", "c:\n  shape: square\n"));
  EXPECT_EQ(shape, Shape::kSquare);
  s.set("c.shape=round");
  EXPECT_EQ(shape, Shape::kRound);
  EXPECT_NE(s.dump().find("c.shape = \"round\""), std::string::npos) << s.dump();
  EXPECT_NE(s.dump().find("(one of round|square)"), std::string::npos) << s.dump();
  shape = Shape::kSquare;
  const std::string yaml = s.dump_yaml("c");
  EXPECT_EQ(yaml.rfind("c:\n  shape: \"square\"  # a shape", 0), 0u) << yaml;
  Shape back = Shape::kRound;
  ConfigSchema t;
  t.add_enum("c.shape", &back, "");
  t.load_string(yaml, "dump");
  EXPECT_EQ(back, Shape::kSquare);
}

TEST_F(EnumFixture, BadEnumNamesKeyWhereAndChoicesAndKeepsTheValue) {
  const auto path = write("bad_enum.yml", "a:\n  count: 2\nc:\n  shape: oval\n");
  EXPECT_NE(error_of([&] {
              s.load_file(path);
            }).find("c.shape = oval (" + path + ":4): must be one of round|square"),
            std::string::npos);
  EXPECT_EQ(shape, Shape::kRound);
  EXPECT_NE(error_of([&] { s.set("c.shape=[round]"); }).find("expected a single value"),
            std::string::npos);
  EXPECT_EQ(enum_name(Shape::kSquare), "square");
  EXPECT_EQ(enum_from_name<Shape>("square", "--shape"), Shape::kSquare);
  try {
    enum_from_name<Shape>("oval", "--shape");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--shape: 'oval' is not one of round|square");
  }
}

TEST_F(Fixture, DuplicateKeysAreRefusedWithTheirLine) {
  const auto path = write("dup.yml", "a:\n  radius_m: 2\n  count: 3\n  radius_m: 4\n");
  EXPECT_NE(error_of([&] { s.load_file(path); }).find(path + ":4: duplicate key 'radius_m'"),
            std::string::npos);
}

// Options set in code, checked against the rules their describe() declares.
struct Plain {
  double radius_m = 1.0;
  int count = 3;
  double lo_m = 0, hi_m = 1;
  Shape shape = Shape::kRound;
};
void describe(ConfigSchema& s, const std::string& p, Plain& o) {
  s.add(p + ".radius_m", &o.radius_m, "m", "a radius").min(0, true);
  s.add(p + ".count", &o.count, "", "a count").min(1).max(10);
  s.add(p + ".lo_m", &o.lo_m, "m", "low end");
  s.add(p + ".hi_m", &o.hi_m, "m", "high end");
  s.check(p + ".hi_m", "must be >= lo_m", [&o] { return o.hi_m >= o.lo_m; });
  s.add_enum(p + ".shape", &o.shape, "a shape");
}

std::string validate_error(const Plain& o) {
  try {
    validate(o, "x.plain");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Validate, OptionsBuiltInCodeMeetTheDescribedRules) {
  EXPECT_EQ(validate_error(Plain{}), "");
  Plain o;
  o.radius_m = -1;
  EXPECT_EQ(validate_error(o), "x.plain.radius_m = -1: must be > 0");
  o = {};
  o.count = 11;
  EXPECT_EQ(validate_error(o), "x.plain.count = 11: must be >= 1, <= 10");
  o = {};
  o.lo_m = 2;
  EXPECT_EQ(validate_error(o), "x.plain.hi_m: must be >= lo_m");
  o = {};
  o.shape = static_cast<Shape>(7);
  EXPECT_EQ(validate_error(o), "x.plain.shape = ?: must be one of round|square");
  o = {};
  o.count = 0;
  EXPECT_THROW(validated(o, "x.plain"), ConfigError);
  EXPECT_EQ(validated(Plain{}, "x.plain").count, 3);
}

}  // namespace
}  // namespace thicket::core
