#include "config/yaml_fields.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

enum class Shape { kEllipse, kCone };
const EnumNames<Shape> kShapes{{Shape::kEllipse, "ellipse"}, {Shape::kCone, "cone"}};

struct Item {
  std::string name;
  double weight = 1.0;
};

struct Child {
  int count = 3;
  void Validate() const {
    if (count > 10) throw std::invalid_argument("count: expected <= 10");
  }
};

// One field of every kind the archives visit.
struct Sample {
  double rate = 30.0;
  uint64_t seed = 7;
  Shape shape = Shape::kEllipse;
  std::vector<Shape> shapes{Shape::kCone};
  std::vector<Item> items;
  double lo = 0.0;
  double hi = 1.0;
  int min_count = 1;
  int max_count = 2;
  std::optional<Child> child;
};

template <typename Archive>
void Serialize(Archive* a, Item* item) {
  a->Visit("name", &item->name, Presence::kRequired);
  a->VisitChecked("weight", &item->weight, "a number > 0", [](double w) { return w > 0.0; });
}

template <typename Archive>
void Serialize(Archive* a, Child* child) {
  a->Visit("count", &child->count);
}

template <typename Archive>
void Serialize(Archive* a, Sample* s) {
  a->VisitChecked("rate", &s->rate, "a rate > 0 Hz", [](double hz) { return hz > 0.0; });
  a->Visit("seed", &s->seed);
  a->VisitEnum("shape", &s->shape, kShapes);
  a->VisitEnumList("shapes", &s->shapes, kShapes);
  a->VisitSequence("items", &s->items);
  a->VisitRange("range", &s->lo, &s->hi);
  a->VisitRange("counts", &s->min_count, &s->max_count, "[min, max] counts");
  a->VisitChild("child", &s->child, "a valid child");
  a->Note("span", std::to_string(s->hi - s->lo));
}

Sample Read(const std::string& text) {
  Sample sample;
  ReadYamlFields(YamlReader::FromString(text, "s.yaml"), &sample);
  return sample;
}

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { Read(text); });
}

TEST(YamlFieldsTest, AbsentKeysKeepTheDefaults) {
  const Sample s = Read("{}");
  EXPECT_EQ(s.rate, 30.0);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.shapes, std::vector<Shape>{Shape::kCone});
  EXPECT_TRUE(s.items.empty());
  EXPECT_FALSE(s.child.has_value());
}

TEST(YamlFieldsTest, ReadsEveryKind) {
  const Sample s = Read(
      "rate: 15\nseed: 42\nshape: cone\nshapes: ellipse, cone\n"
      "items:\n  - {name: a, weight: 2}\n  - {name: b}\nrange: [-1, 4]\ncounts: [2, 5]\n"
      "child: {count: 4}\n");
  EXPECT_EQ(s.rate, 15.0);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.shape, Shape::kCone);
  EXPECT_EQ(s.shapes, (std::vector<Shape>{Shape::kEllipse, Shape::kCone}));
  ASSERT_EQ(s.items.size(), 2u);
  EXPECT_EQ(s.items[0].name, "a");
  EXPECT_EQ(s.items[0].weight, 2.0);
  EXPECT_EQ(s.items[1].weight, 1.0);
  EXPECT_EQ(s.lo, -1.0);
  EXPECT_EQ(s.hi, 4.0);
  EXPECT_EQ(s.min_count, 2);
  EXPECT_EQ(s.max_count, 5);
  ASSERT_TRUE(s.child.has_value());
  EXPECT_EQ(s.child->count, 4);
}

TEST(YamlFieldsTest, ErrorsNameTheKeyWhatWasExpectedAndWhatWasReceived) {
  EXPECT_TRUE(Contains(ErrorOf("rate: -2\n"), "key 'rate': expected a rate > 0 Hz, received -2"));
  EXPECT_TRUE(Contains(ErrorOf("seed: -1\n"), "key 'seed': expected an integer >= 0, received -1"));
  EXPECT_TRUE(Contains(ErrorOf("shape: box\n"), "expected 'ellipse' or 'cone', received 'box'"));
  EXPECT_TRUE(Contains(ErrorOf("shapes: cone, box\n"), "received 'box'"));
  EXPECT_TRUE(Contains(ErrorOf("items:\n  - {weight: 2}\n"), "name"));
  EXPECT_TRUE(Contains(ErrorOf("items:\n  - {name: a, weight: 0}\n"), "expected a number > 0"));
  EXPECT_TRUE(Contains(ErrorOf("items:\n  - {name: a, wieght: 1}\n"), "wieght"));
  EXPECT_TRUE(Contains(ErrorOf("counts: [1, 2, 3]\n"),
                       "key 'counts': expected [min, max] counts, received 3 values"));
  EXPECT_TRUE(Contains(ErrorOf("child: {count: 11}\n"), "a valid child"));
  EXPECT_TRUE(Contains(ErrorOf("rat: 1\n"), "rat"));
  // The default is checked too: a wrong default is a bug the first load shows.
  Sample bad;
  bad.rate = 0.0;
  EXPECT_THROW(ReadYamlFields(YamlReader::FromString("{}", "s.yaml"), &bad), ConfigError);
}

TEST(YamlFieldsTest, TheEchoReloadsToTheSameStruct) {
  const Sample s = Read(
      "rate: 12.5\nseed: 3\nshape: cone\nshapes: cone, ellipse\n"
      "items:\n  - {name: a, weight: 2}\nrange: [0.5, 2]\ncounts: [1, 9]\nchild: {count: 2}\n");
  const std::string echo = WriteYamlFields(s);
  EXPECT_TRUE(Contains(echo, "items:\n  - {name: a, weight: 2}\n")) << echo;
  EXPECT_TRUE(Contains(echo, "span: ")) << echo;  // echo-only text
  // The Note is not a key of the file: drop it before reloading.
  const std::string reload = echo.substr(0, echo.find("span: "));
  const Sample again = Read(reload);
  EXPECT_EQ(WriteYamlFields(again), echo);
  EXPECT_EQ(WriteYamlFields(Read("{}"), /*indent=*/2).substr(0, 2), "  ");
}

TEST(YamlFieldsTest, KeysListsTheDeclaredKeysThenTheCallers) {
  const std::vector<std::string> keys = YamlFieldKeys<Sample>({"file"});
  ASSERT_EQ(keys.size(), 9u);
  EXPECT_EQ(keys.front(), "rate");
  EXPECT_EQ(keys[7], "child");
  EXPECT_EQ(keys.back(), "file");  // Note adds no key
}

}  // namespace
}  // namespace pbvs
