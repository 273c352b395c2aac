#include "shader_interface.h"

#include <algorithm>
#include <map>
#include <string>

#include "copvk/engine/error.h"

namespace copvk {
namespace {

// SPIR-V opcodes, decorations and storage classes (the SPIR-V specification, section 3).
enum Op : std::uint32_t {
  kOpTypeInt = 21,
  kOpTypeFloat = 22,
  kOpTypeVector = 23,
  kOpTypeMatrix = 24,
  kOpTypeImage = 25,
  kOpTypeSampledImage = 27,
  kOpTypeArray = 28,
  kOpTypeStruct = 30,
  kOpTypePointer = 32,
  kOpConstant = 43,
  kOpVariable = 59,
  kOpDecorate = 71,
  kOpMemberDecorate = 72,
};
enum Decoration : std::uint32_t {
  kSpecId = 1,
  kBlock = 2,
  kBufferBlock = 3,
  kArrayStride = 6,
  kMatrixStride = 7,
  kBinding = 33,
  kDescriptorSet = 34,
  kOffset = 35,
};
enum StorageClass : std::uint32_t {
  kUniformConstant = 0,
  kUniform = 2,
  kPushConstant = 9,
  kStorageBuffer = 12,
};
constexpr std::uint32_t kMagic = 0x07230203, kDimBuffer = 5;

[[noreturn]] void fail(const std::string& what) { fail_device("internal: SPIR-V " + what); }

struct Module {
  std::map<std::uint32_t, std::vector<std::uint32_t>> types;  // id -> opcode, operands
  std::map<std::uint32_t, std::uint32_t> constants;           // id -> first value word
  std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>>
      decorations;  // id -> kind -> value
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> member_offsets;
  struct Variable {
    std::uint32_t id, pointer, storage;
  };
  std::vector<Variable> variables;

  const std::vector<std::uint32_t>& type(std::uint32_t id) const {
    const auto it = types.find(id);
    if (it == types.end()) fail("refers to an undeclared type");
    return it->second;
  }
  bool decorated(std::uint32_t id, std::uint32_t kind) const {
    const auto it = decorations.find(id);
    return it != decorations.end() && it->second.count(kind);
  }
  std::uint32_t decoration(std::uint32_t id, std::uint32_t kind) const {
    if (!decorated(id, kind)) fail("lacks a decoration the interface needs");
    return decorations.at(id).at(kind);
  }

  // The bytes a value of type `id` spans in a block laid out by its Offset and stride
  // decorations.
  std::uint32_t size(std::uint32_t id) const {
    const auto& t = type(id);
    switch (t[0]) {
      case kOpTypeInt:
      case kOpTypeFloat:
        return t[1] / 8;
      case kOpTypeVector:
        return t[2] * size(t[1]);
      case kOpTypeMatrix:
        return t[2] * decoration(id, kMatrixStride);
      case kOpTypeArray:
        return constants.at(t[2]) * decoration(id, kArrayStride);
      case kOpTypeStruct: {
        std::uint32_t end = 0;
        for (std::uint32_t m = 0; m + 1 < t.size(); ++m) {
          const auto offset = member_offsets.find({id, m});
          if (offset == member_offsets.end()) fail("block member without an Offset");
          end = std::max(end, offset->second + size(t[m + 1]));
        }
        return end;
      }
    }
    fail("push constants of a type the interface reader does not size");
  }
};

Module read_module(std::span<const std::uint32_t> words) {
  if (words.size() < 5 || words[0] != kMagic) fail("module has no SPIR-V header");
  Module m;
  for (std::size_t at = 5; at < words.size();) {
    const std::uint32_t count = words[at] >> 16, op = words[at] & 0xffff;
    if (count == 0 || at + count > words.size()) fail("module is truncated");
    const std::span<const std::uint32_t> w = words.subspan(at + 1, count - 1);
    const std::size_t needs = op == kOpVariable || op == kOpMemberDecorate || op == kOpConstant ? 3
                              : op == kOpDecorate                                               ? 2
                              : op >= kOpTypeInt && op <= kOpTypePointer                        ? 1
                                                                                                : 0;
    if (w.size() < needs) fail("instruction is shorter than its opcode needs");
    switch (op) {
      case kOpTypeInt:
      case kOpTypeFloat:
      case kOpTypeVector:
      case kOpTypeMatrix:
      case kOpTypeImage:
      case kOpTypeSampledImage:
      case kOpTypeArray:
      case kOpTypeStruct:
      case kOpTypePointer: {
        std::vector<std::uint32_t> t{op};
        t.insert(t.end(), w.begin() + 1, w.end());
        m.types[w[0]] = std::move(t);
        break;
      }
      case kOpConstant:
        m.constants[w[1]] = w[2];
        break;
      case kOpVariable:
        m.variables.push_back({w[1], w[0], w[2]});
        break;
      case kOpDecorate:
        m.decorations[w[0]][w[1]] = w.size() > 2 ? w[2] : 0;
        break;
      case kOpMemberDecorate:
        if (w[2] == kOffset && w.size() > 3) m.member_offsets[{w[0], w[1]}] = w[3];
        break;
    }
    at += count;
  }
  return m;
}

TexelType texel_type(const Module& m, std::uint32_t sampled_type) {
  const auto& t = m.type(sampled_type);
  if (t[0] == kOpTypeFloat) return TexelType::Float;
  if (t[0] == kOpTypeInt) return t[2] ? TexelType::Int : TexelType::Uint;
  fail("texel buffer of an unknown sampled type");
}

}  // namespace

ShaderInterface shader_interface(std::span<const std::uint32_t> spirv) {
  const Module m = read_module(spirv);
  ShaderInterface out;
  for (const auto& [id, kinds] : m.decorations)
    if (kinds.count(kSpecId))
      out.specialization_constants = std::max(out.specialization_constants, kinds.at(kSpecId) + 1);
  for (const Module::Variable& v : m.variables) {
    const auto& pointer = m.type(v.pointer);  // OpTypePointer: storage class, pointee
    const std::uint32_t pointee = pointer[2];
    if (v.storage == kPushConstant) {
      out.push_constant_bytes = m.size(pointee);
      continue;
    }
    if (v.storage != kUniformConstant && v.storage != kUniform && v.storage != kStorageBuffer)
      continue;
    if (!m.decorated(v.id, kBinding)) continue;
    if (m.decoration(v.id, kDescriptorSet) != 0) fail("binding outside descriptor set 0");
    ShaderBinding b;
    b.binding = m.decoration(v.id, kBinding);
    if (v.storage == kStorageBuffer || m.decorated(pointee, kBufferBlock)) {
      b.kind = BindingKind::StorageBuffer;
    } else if (v.storage == kUniform) {
      b.kind = BindingKind::UniformBuffer;
    } else {
      const auto* image = &m.type(pointee);
      if ((*image)[0] == kOpTypeSampledImage) image = &m.type((*image)[1]);
      // OpTypeImage: sampled type, dim, depth, arrayed, multisampled, sampled (2: storage)
      if ((*image)[0] != kOpTypeImage || (*image)[2] != kDimBuffer || (*image)[6] == 2)
        fail("binding of a kind the engine does not use (only buffers and sampled texel buffers)");
      b.kind = BindingKind::UniformTexelBuffer;
      b.texel = texel_type(m, (*image)[1]);
    }
    out.bindings.push_back(b);
  }
  std::sort(out.bindings.begin(), out.bindings.end(),
            [](const ShaderBinding& a, const ShaderBinding& b) { return a.binding < b.binding; });
  for (std::size_t i = 0; i < out.bindings.size(); ++i)
    if (out.bindings[i].binding != i) fail("bindings are not numbered 0, 1, 2, ...");
  return out;
}

}  // namespace copvk
