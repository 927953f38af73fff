#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cgpip/genome/mutation.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "genome/genome_builder.hpp"

using namespace cgpip;
using namespace cgpip::test;

TEST_CASE("active nodes follow Algorithm 1: the last node and what it reads, by arity") {
  // 0: INP  1: gauss(0)  2: add(1, 0)  3: sqrt (neutral)  4: mulc(reads 2)
  const Genome g = genome({node("INP"), node("gauss", 1), node("add", 1, 2), node("sqrt", 1), node("mulc", 2, 1)});
  CHECK(active_nodes(g) == std::vector<int>{0, 1, 2, 4});
  // A unary function does not mark its second connection.
  const Genome h = genome({node("INP"), node("INP"), node("sqrt", 1, 2)});
  CHECK(active_nodes(h) == std::vector<int>{1, 2});
}

TEST_CASE("the input pointer moves only on active INP, INPP and SKIP nodes, in genome order") {
  NodeParams skip3;
  skip3.p0 = 3.7;  // truncated to 3
  // 0: INP -> plane 0, ptr 1;  1: INP (inactive);  2: SKIP(3.7) -> ptr 4, plane 4;  3: INPP -> ptr 3, plane 3
  // 4: add(node 3, node 2) ; 5: add(node 4, node 0) ; 6: absDiff(node 5, connection past start -> plane 3)
  const Genome g = genome({node("INP"), node("INP"), node("SKIP", 1, 1, skip3), node("INPP"), node("add", 1, 2),
                           node("add", 1, 5), node("absDiff", 1, 7)});
  const Phenotype p = decode(g);
  REQUIRE(p.ops.size() == 3);
  CHECK(p.ops[0].inputs == std::vector<Operand>{Operand::plane(3), Operand::plane(4)});
  CHECK(p.ops[1].inputs == std::vector<Operand>{Operand::op(0), Operand::plane(0)});
  CHECK(p.ops[2].inputs == std::vector<Operand>{Operand::op(1), Operand::plane(3)});
  CHECK(p.output == Operand::op(2));
  CHECK(p.ops[2].genome_node == 6);
}

TEST_CASE("the input pointer wraps around the number of planes in both directions") {
  NodeParams back;
  back.p0 = -9;  // -9 mod 7 = 5
  const Genome g = genome({node("INPP"), node("SKIP", 1, 1, back), node("max", 1, 2)});
  const Phenotype p = decode(g);
  REQUIRE(p.ops.size() == 1);
  // INPP: ptr 0 -> 6; SKIP -9: 6 - 9 = -3 -> 4.
  CHECK(p.ops[0].inputs == std::vector<Operand>{Operand::plane(4), Operand::plane(6)});
}

TEST_CASE("NOP passes its first input through and repeated structure is computed once") {
  // 0: INP(plane 0) 1: gauss(0) 2: NOP(1) 3: gauss(0) — same structure as node 1 — 4: add(2, 3)
  const Genome g = genome({node("INP"), node("gauss", 1), node("NOP", 1), node("gauss", 3), node("add", 2, 1)});
  const Phenotype p = decode(g);
  REQUIRE(p.ops.size() == 2);
  CHECK(p.ops[1].inputs == std::vector<Operand>{Operand::op(0), Operand::op(0)});
}

TEST_CASE("phenotype identity ignores inactive genes and genes a function does not read") {
  NodeParams a, b;
  a.p1 = 3;
  b.p1 = 3;
  b.p0 = 77;  // gauss2 reads P1 and P2 only
  b.frequency = 5;
  const Genome g1 = genome({node("INP"), node("sqrt", 1), node("gauss2", 2, 1, a)});
  Genome g2 = genome({node("INP"), node("exp", 1), node("gauss2", 2, 2, b)});
  // Node 1 is inactive in both (gauss2 reads connection 0 = 2 back = node 0).
  CHECK(decode(g1) == decode(g2));
  CHECK(decode(g1).key == decode(g2).key);

  Genome g3 = g1;
  g3.nodes[2].params.p2 = 5;  // read by gauss2
  CHECK_FALSE(decode(g1) == decode(g3));
  Genome g4 = g1;
  g4.threshold = 101;
  CHECK_FALSE(decode(g1) == decode(g4));
  CHECK(decode(g1).output_key == decode(g4).output_key);
}

TEST_CASE("mutating only inactive genes never changes the phenotype; active genes usually do") {
  Rng rng(21);
  int same = 0, checked = 0;
  for (int t = 0; t < 300; ++t) {
    const Genome g = random_genome(50, 7, rng);
    const std::vector<int> active = active_nodes(g);
    std::vector<char> is_active(50, 0);
    for (int i : active) is_active[static_cast<std::size_t>(i)] = 1;
    Genome h = g;
    for (int i = 0; i < 50; ++i) {
      if (is_active[static_cast<std::size_t>(i)]) continue;
      h.nodes[static_cast<std::size_t>(i)] = random_genome(50, 7, rng).nodes[static_cast<std::size_t>(i)];
    }
    REQUIRE(decode(g) == decode(h));
    // Changing the output node's function to a different binary function changes the program.
    Genome k = g;
    k.nodes.back().function = fn("add");
    Genome m = g;
    m.nodes.back().function = fn("sub");
    m.nodes.back().connections = k.nodes.back().connections;
    if (k.nodes.back().connections[0] != k.nodes.back().connections[1]) {
      ++checked;
      same += decode(k) == decode(m);
    }
  }
  CHECK(checked > 200);
  CHECK(same == 0);
}

TEST_CASE("decoding an all-input genome gives a program without operations") {
  const Genome g = genome({node("INP"), node("INP"), node("NOP", 1)});
  const Phenotype p = decode(g);
  CHECK(p.ops.empty());
  // Node 0 is inactive, so it does not move the pointer: the active INP reads plane 0.
  CHECK(p.output == Operand::plane(0));
}

TEST_CASE("genes that the sanitising rules merge give the same phenotype") {
  NodeParams a, b;
  a.p1 = 2;   // odd_size(2) = 3
  b.p1 = -3;  // odd_size(-3) = 3
  a.p2 = b.p2 = 6;
  const Genome g1 = genome({node("INP"), node("localMin", 1, 1, a)});
  const Genome g2 = genome({node("INP"), node("localMin", 1, 1, b)});
  CHECK(decode(g1) == decode(g2));
  CHECK(decode(g1).ops[0].params.p1 == 3);
  Genome g3 = g2;
  g3.nodes[1].params.p1 = 4;  // a 5-pixel neighbourhood
  CHECK_FALSE(decode(g1) == decode(g3));
}

// Run by the next test in a process of its own: prints this process's key of one program.
TEST_CASE("print the key of one program", "[.key-of-one-program]") {
  const Phenotype p = decode(genome({node("INP"), node("gauss", 1), node("add", 1, 2)}, 100.0));
  std::printf("key %016llx%016llx\n", static_cast<unsigned long long>(p.key.hi),
              static_cast<unsigned long long>(p.key.lo));
}

TEST_CASE("structure keys start from a secret of the process: the same within it, another in the next") {
  // The same program has one key within a process, whichever way it was built, so phenotype identity, the node
  // cache and the program memo hold; another process (this test binary run again) keys it differently, so no
  // peer can aim a genome at a key it cannot see.
  const Genome g = genome({node("INP"), node("gauss", 1), node("add", 1, 2)}, 100.0);
  const Phenotype a = decode(g), b = decode(g);
  CHECK(a.key == b.key);
  CHECK(process_key_seed() == process_key_seed());
  CHECK_FALSE(process_key_seed() == StructureKey{});
  // This binary, named here: in popen's shell /proc/self/exe is the shell.
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const auto key_in_new_process = [&] {
    FILE* child = popen(("'" + self + "' \"[.key-of-one-program]\" 2>&1").c_str(), "r");
    REQUIRE(child != nullptr);
    std::string out;
    char line[256];
    while (std::fgets(line, sizeof line, child)) out += line;
    REQUIRE(pclose(child) == 0);
    const auto at = out.find("key ");
    REQUIRE(at != std::string::npos);
    return out.substr(at + 4, 32);
  };
  const std::string first = key_in_new_process(), second = key_in_new_process();
  char here[33];
  std::snprintf(here, sizeof here, "%016llx%016llx", static_cast<unsigned long long>(a.key.hi),
                static_cast<unsigned long long>(a.key.lo));
  CHECK(first.size() == 32);
  CHECK(first != second);
  CHECK(first != std::string(here));
}
