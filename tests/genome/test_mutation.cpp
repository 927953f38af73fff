#include <catch2/catch.hpp>

#include <cmath>

#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/mutation.hpp"

using namespace cgpip;

namespace {

int genes_differing(const Genome& a, const Genome& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const Node &x = a.nodes[i], &y = b.nodes[i];
    d += x.function != y.function;
    d += x.connections[0] != y.connections[0];
    d += x.connections[1] != y.connections[1];
    d += x.params.p0 != y.params.p0;
    d += x.params.p1 != y.params.p1;
    d += x.params.p2 != y.params.p2;
    d += x.params.frequency != y.params.frequency;
    d += x.params.orientation != y.params.orientation;
  }
  return d;
}

}  // namespace

TEST_CASE("random genomes are valid and cover every gene range") {
  Rng rng(7);
  int min_c = 1000, max_c = 0, min_o = 100, max_o = -100;
  for (int k = 0; k < 200; ++k) {
    const Genome g = random_genome(50, 7, rng);
    REQUIRE(validate(g).empty());
    for (const Node& n : g.nodes) {
      min_c = std::min({min_c, n.connections[0], n.connections[1]});
      max_c = std::max({max_c, n.connections[0], n.connections[1]});
      min_o = std::min(min_o, n.params.orientation);
      max_o = std::max(max_o, n.params.orientation);
    }
  }
  CHECK(min_c == 1);
  CHECK(max_c == 50);
  CHECK(min_o == -8);
  CHECK(max_o == 8);
}

TEST_CASE("mutation changes 10% of the node genes, each gene kind alike, within range") {
  Rng rng(11);
  const Genome parent = random_genome(50, 7, rng);
  REQUIRE(mutated_gene_count(50, {}) == 40);
  double total = 0;
  int threshold_changes = 0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    const Genome child = mutate(parent, rng);
    REQUIRE(validate(child).empty());
    const int d = genes_differing(parent, child);
    REQUIRE(d <= 40);
    total += d;
    threshold_changes += child.threshold != parent.threshold;
  }
  // A redrawn gene can land on its old value (e.g. 1 in 33 for p1), so slightly fewer than 40 differ.
  const double mean = total / trials;
  CHECK(mean > 36.0);
  CHECK(mean <= 40.0);
  // The threshold moves with probability 1%: 40 expected in 4000, a wide 4-sigma band.
  CHECK(threshold_changes >= 15);
  CHECK(threshold_changes <= 70);
}

TEST_CASE("every gene position is equally likely to be mutated") {
  Rng rng(3);
  Genome parent = random_genome(10, 7, rng);
  std::vector<int> hits(10 * kGenesPerNode, 0);
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    const Genome child = mutate(parent, rng);
    for (std::size_t i = 0; i < parent.nodes.size(); ++i) {
      const Node &x = parent.nodes[i], &y = child.nodes[i];
      const bool changed[kGenesPerNode] = {x.function != y.function,
                                           x.connections[0] != y.connections[0],
                                           x.connections[1] != y.connections[1],
                                           x.params.p0 != y.params.p0,
                                           x.params.p1 != y.params.p1,
                                           x.params.p2 != y.params.p2,
                                           x.params.frequency != y.params.frequency,
                                           x.params.orientation != y.params.orientation};
      for (int g = 0; g < kGenesPerNode; ++g) hits[i * kGenesPerNode + static_cast<std::size_t>(g)] += changed[g];
    }
  }
  // 8 of 80 genes per offspring: p = 0.1, expected 2000 per gene; redraws onto the same value remove
  // at most 1/9 (connections of a length-10 graph, the smallest range).
  for (int h : hits) {
    CHECK(h > 1650);
    CHECK(h < 2200);
  }
}

TEST_CASE("parameter 0 is either redrawn or nudged by at most 10%") {
  Rng rng(5);
  Genome parent = random_genome(1, 7, rng);
  parent.nodes[0].params.p0 = 100.0;
  int nudged = 0, redrawn = 0;
  for (int t = 0; t < 20000; ++t) {
    const Genome child = mutate(parent, rng);
    const double p0 = child.nodes[0].params.p0;
    if (p0 == 100.0) continue;
    REQUIRE(std::abs(p0) <= 255.0);
    if (p0 >= 90.0 && p0 <= 110.0)
      ++nudged;
    else
      ++redrawn;
  }
  // A redraw lands in 90..110 with probability 20/510, so about 52% of changes look like nudges.
  const double share = static_cast<double>(nudged) / (nudged + redrawn);
  CHECK(share > 0.47);
  CHECK(share < 0.57);
}

TEST_CASE("mutation is a function of the generator state alone") {
  Rng a(99), b(99);
  const Genome pa = random_genome(50, 7, a), pb = random_genome(50, 7, b);
  REQUIRE(pa == pb);
  for (int t = 0; t < 50; ++t) REQUIRE(mutate(pa, a) == mutate(pb, b));
}

TEST_CASE("Rng draws are uniform over inclusive ranges") {
  Rng rng(1);
  std::vector<int> counts(33, 0);
  for (int i = 0; i < 33000; ++i) {
    const int v = rng.uniform_int(-16, 16);
    REQUIRE(v >= -16);
    REQUIRE(v <= 16);
    ++counts[static_cast<std::size_t>(v + 16)];
  }
  for (int c : counts) {
    CHECK(c > 850);
    CHECK(c < 1150);
  }
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.uniform_real(-255, 255);
    REQUIRE(x >= -255);
    REQUIRE(x < 255);
  }
}
