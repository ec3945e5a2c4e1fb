#include "ss/analogy/options.hpp"

#include <gtest/gtest.h>

#include "ss_testing/fields_contract.hpp"

namespace ss::analogy {
namespace {

TEST(Options, EveryFieldIsInTheRegistryOnce) { ss::testing::expect_registry_covers_struct(option_fields()); }

TEST(Options, CheckRefusesWhatTheRegistrysRangesExclude) {
  ss::testing::expect_check_follows_ranges<Options>(option_fields(), [](const Options& o) { o.check(); });
}

}  // namespace
}  // namespace ss::analogy
