#include <catch2/catch.hpp>

#include "cgpip/functions/function_costs.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/program_cost.hpp"
#include "cgpip/genome/rng.hpp"

using namespace cgpip;

TEST_CASE("every function of the table has a measured cost that never falls as its kernel grows") {
  for (int f = 0; f < static_cast<int>(function_set().size()); ++f) {
    const FunctionInfo& info = function_info(f);
    INFO(info.name);
    if (!info.impl) {
      CHECK(estimated_call_us(f, {}) == 0);
      continue;
    }
    CHECK(has_measured_cost(f));  // run `bench_functions --table` after adding a function
    double previous = 0;
    for (int k = 0; k <= 16; ++k) {
      const double c = estimated_call_us(f, NodeParams{40.0, k, k, 4, 2});
      CHECK(c > 0);
      CHECK(c >= previous);
      previous = c;
    }
    if (!(info.genes & (kGeneP1 | kGeneP2)))
      CHECK(estimated_call_us(f, NodeParams{40.0, 1, 1, 4, 2}) == estimated_call_us(f, NodeParams{40.0, 16, 16, 4, 2}));
  }
}

TEST_CASE("a program's estimate is the sum of its calls, in proportion to the frame's pixels") {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Phenotype p = decode(random_genome(50, 7, rng));
    double us = 0;
    for (const Operation& op : p.ops) us += estimated_call_us(op.function, op.params);
    CHECK(estimated_program_ms(p) == Approx(us / 1000.0));
    CHECK(estimated_program_ms(p, {640, 480}) == Approx(4 * estimated_program_ms(p)));
  }
}
