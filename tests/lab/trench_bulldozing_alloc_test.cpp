// The trench_bulldozing effect allocates nothing in steady-state evaluation
// (the global malloc hook of tests/support; label alloc).
#include <gtest/gtest.h>

#include <cmath>

#include "allocation_hook.h"
#include "wtim/config/model_config.h"
#include "wtim/evaluator.h"

namespace wtim {
namespace {

TEST(TrenchBulldozing, SteadyStateEvaluationAllocatesNothing) {
  ModelConfig c = load_model_config(std::string(WTIM_SOURCE_DIR) + "/lab/examples/cmu_k10mini_smooth.toml");
  c.options.enable<TrenchBulldozing>();
  const auto run = [&](int n) {
    double sink = 0.0;
    for (int i = 0; i < n; ++i) {
      WheelOutput<double> o;
      evaluate_at_sinkage(c.params, c.options, 0.01 + 0.002 * (i % 9), -0.5 + 0.1 * (i % 11),
                          (i % 7) * 15.0 * kDegToRad, &o);
      sink += o.wrench.force_N.y();
    }
    return sink;
  };
  run(10);
  long allocations = 0;
  double sink = 0.0;
  {
    test::CountAllocations guard;
    sink = run(1000);
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace wtim
