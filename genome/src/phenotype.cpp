#include "cgpip/genome/phenotype.hpp"

#include <unordered_map>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

namespace {

int inputs_read(const FunctionInfo& f) { return f.is_nop ? 1 : f.arity; }

int wrap(long long value, int modulus) {
  const long long r = value % modulus;
  return static_cast<int>(r < 0 ? r + modulus : r);
}

// Keep only the genes the function reads, so unread genes cannot split identical programs.
NodeParams genes_read(const NodeParams& p, std::uint8_t genes) {
  NodeParams r;
  if (genes & kGeneP0) r.p0 = p.p0;
  if (genes & kGeneP1) r.p1 = p.p1;
  if (genes & kGeneP2) r.p2 = p.p2;
  if (genes & kGeneFrequency) r.frequency = p.frequency;
  if (genes & kGeneOrientation) r.orientation = p.orientation;
  return r;
}

StructureKey operation_key(int function, const NodeParams& p, const std::vector<StructureKey>& inputs) {
  StructureKey k = process_key_seed();
  k.mix(std::uint64_t{0x6f70}).mix(static_cast<std::uint64_t>(function));
  k.mix(p.p0).mix(static_cast<std::uint64_t>(p.p1)).mix(static_cast<std::uint64_t>(p.p2));
  k.mix(static_cast<std::uint64_t>(p.frequency)).mix(static_cast<std::uint64_t>(p.orientation));
  for (const StructureKey& in : inputs) k.mix(in);
  return k;
}

}  // namespace

StructureKey plane_key(int plane) {
  StructureKey k = process_key_seed();
  return k.mix(std::uint64_t{0x706c}).mix(static_cast<std::uint64_t>(plane));
}

std::vector<int> active_nodes(const Genome& genome) {
  const int length = genome.graph_length();
  std::vector<char> used(static_cast<std::size_t>(length), 0);
  if (length == 0) return {};
  used.back() = 1;
  for (int i = length - 1; i >= 0; --i) {
    if (!used[static_cast<std::size_t>(i)]) continue;
    const Node& n = genome.nodes[static_cast<std::size_t>(i)];
    const int reads = inputs_read(function_info(n.function));
    for (int j = 0; j < reads; ++j) {
      const int source = i - n.connections[static_cast<std::size_t>(j)];
      if (source >= 0) used[static_cast<std::size_t>(source)] = 1;
    }
  }
  std::vector<int> active;
  for (int i = 0; i < length; ++i)
    if (used[static_cast<std::size_t>(i)]) active.push_back(i);
  return active;
}

Phenotype decode(const Genome& genome) {
  Phenotype ph;
  ph.threshold = genome.threshold;
  ph.endpoint = genome.endpoint;
  ph.input_count = genome.input_count;
  ph.active_nodes = active_nodes(genome);

  std::vector<Operand> value(genome.nodes.size());
  std::unordered_map<StructureKey, int, StructureKeyHash> merged;
  auto key_of = [&](const Operand& o) {
    return o.kind == Operand::Kind::plane ? plane_key(o.index) : ph.ops[static_cast<std::size_t>(o.index)].key;
  };

  int pointer = 0;
  for (const int i : ph.active_nodes) {
    const Node& n = genome.nodes[static_cast<std::size_t>(i)];
    const FunctionInfo& f = function_info(n.function);
    std::vector<Operand> inputs;
    for (int j = 0; j < inputs_read(f); ++j) {
      const int source = i - n.connections[static_cast<std::size_t>(j)];
      inputs.push_back(source >= 0 ? value[static_cast<std::size_t>(source)] : Operand::plane(pointer));
    }
    Operand& out = value[static_cast<std::size_t>(i)];
    switch (f.input_move) {
      case InputMove::next:
        out = Operand::plane(pointer);
        pointer = wrap(pointer + 1LL, genome.input_count);
        continue;
      case InputMove::previous:
        pointer = wrap(pointer - 1LL, genome.input_count);
        out = Operand::plane(pointer);
        continue;
      case InputMove::skip:
        pointer = wrap(pointer + static_cast<long long>(n.params.p0), genome.input_count);
        out = Operand::plane(pointer);
        continue;
      case InputMove::none:
        break;
    }
    if (f.is_nop) {
      out = inputs[0];
      continue;
    }
    Operation op;
    op.function = n.function;
    op.params = genes_read(n.params, f.genes);
    if (f.canonical) op.params = f.canonical(op.params);
    op.inputs = std::move(inputs);
    op.genome_node = i;
    std::vector<StructureKey> input_keys;
    for (const Operand& in : op.inputs) input_keys.push_back(key_of(in));
    op.key = operation_key(op.function, op.params, input_keys);
    const auto [it, inserted] = merged.try_emplace(op.key, static_cast<int>(ph.ops.size()));
    if (inserted) ph.ops.push_back(std::move(op));
    out = Operand::op(it->second);
  }
  ph.output = value.empty() ? Operand::plane(0) : value.back();
  ph.output_key = key_of(ph.output);
  ph.key = ph.output_key;
  // The global threshold's key is the thesis' (output and threshold), so a run limited to it is unchanged.
  switch (ph.endpoint.kind) {
    case EndpointKind::global_threshold:
      ph.key.mix(ph.threshold);
      break;
    case EndpointKind::otsu:
      ph.key.mix(std::uint64_t{0x6f747375});
      break;
    case EndpointKind::adaptive:
      ph.key.mix(std::uint64_t{0x61647074})
          .mix(static_cast<std::uint64_t>(ph.endpoint.block_radius))
          .mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(ph.endpoint.offset)));
      break;
  }
  return ph;
}

}  // namespace cgpip
