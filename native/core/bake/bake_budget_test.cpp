#include "core/bake/bake_budget.h"

#include <gtest/gtest.h>

#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(BakeBudget, SmallBakesPassHugeOnesAreRefusedWithTheirSize) {
  EXPECT_NO_THROW(check_bake_budget(1024, 1024, 16));
  EXPECT_GT(available_memory_bytes(), 0u);
  EXPECT_THROW(check_bake_budget(0, 16, 1), InvalidInput);
  EXPECT_THROW(check_bake_budget(16385, 16, 1), InvalidInput);
  try {
    check_bake_budget(16384, 16384, 4000);  // ~4 TB
    FAIL() << "a 4 TB bake was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos);
  }
}

}  // namespace
}  // namespace corrode
