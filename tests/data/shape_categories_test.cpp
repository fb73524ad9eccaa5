#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "data/categories.h"

namespace sixpack::data {
namespace {

using ::testing::HasSubstr;

TEST(Categories, NocsOrderIdsAndSymmetry) {
  const std::vector<std::string> names = {"bottle", "bowl", "camera", "can", "laptop", "mug"};
  ASSERT_EQ(categories().size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const Category& c = categories()[i];
    EXPECT_EQ(c.name, names[i]);
    EXPECT_EQ(c.id, static_cast<int>(i) + 1);
    EXPECT_EQ(c.index(), static_cast<int>(i));
    EXPECT_EQ(&category_by_name(c.name), &c);
    EXPECT_EQ(&category_by_id(c.id), &c);
    EXPECT_TRUE((c.typical_size.array() > 0.03).all() && (c.typical_size.array() < 0.4).all());
  }
  for (const char* symmetric : {"bottle", "bowl", "can"}) {
    EXPECT_TRUE(category_by_name(symmetric).symmetric) << symmetric;
  }
  for (const char* asymmetric : {"camera", "laptop", "mug"}) {
    EXPECT_FALSE(category_by_name(asymmetric).symmetric) << asymmetric;
  }
}

TEST(Categories, UnknownNameOrIdIsAnErrorNamingIt) {
  EXPECT_THAT([] { category_by_name("teapot"); },
              ::testing::ThrowsMessage<core::Error>(
                  ::testing::AllOf(HasSubstr("'teapot'"), HasSubstr("mug"))));
  EXPECT_THAT([] { category_by_id(7); }, ::testing::ThrowsMessage<core::Error>(HasSubstr("id 7")));
  EXPECT_THROW(category_by_id(0), core::Error);
}

}  // namespace
}  // namespace sixpack::data
