#include "embedded/host/instruction_mix.hpp"

#include <algorithm>
#include <charconv>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace hst::embedded {
namespace {

using C = InstructionClass;

bool starts_with(std::string_view s, std::string_view prefix) { return s.starts_with(prefix); }
bool starts_with_any(std::string_view s, std::initializer_list<std::string_view> prefixes) {
  return std::any_of(prefixes.begin(), prefixes.end(),
                     [&](std::string_view p) { return s.starts_with(p); });
}

bool is_condition(std::string_view s) {
  for (std::string_view c : {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls",
                             "ge", "lt", "gt", "le", "al"}) {
    if (s == c) return true;
  }
  return false;
}

std::string_view without_width(std::string_view m) {
  if (m.ends_with(".w") || m.ends_with(".n")) m.remove_suffix(2);
  return m;
}

bool is_branch(std::string_view m) {
  for (std::string_view b : {"b", "bl", "blx", "bx", "cbz", "cbnz", "tbb", "tbh"}) {
    if (m == b) return true;
  }
  return (m.size() == 3 && m[0] == 'b' && is_condition(m.substr(1))) ||
         (m.size() == 4 && starts_with(m, "bx") && is_condition(m.substr(2)));
}

// Registers in a list "{r4, r5, lr}"; a d register is two words.
int list_words(std::string_view operands) {
  const auto open = operands.find('{'), close = operands.find('}');
  if (open == std::string_view::npos || close == std::string_view::npos) return 1;
  const std::string_view list = operands.substr(open + 1, close - open - 1);
  int words = 0;
  std::size_t at = 0;
  while (at < list.size()) {
    while (at < list.size() && (list[at] == ' ' || list[at] == ',')) ++at;
    if (at < list.size()) words += list[at] == 'd' ? 2 : 1;
    while (at < list.size() && list[at] != ',') ++at;
  }
  return std::max(words, 1);
}

bool names_pc(std::string_view operands) {
  const auto open = operands.find('{'), close = operands.find('}');
  if (open != std::string_view::npos && close != std::string_view::npos) {
    return operands.substr(open, close - open).find("pc") != std::string_view::npos;
  }
  return starts_with(operands, "pc");
}

Decoded classify_fp(std::string_view mnemonic, std::string_view operands) {
  const auto dot = mnemonic.find('.');
  const std::string_view op = mnemonic.substr(0, dot);
  const bool dbl = dot != std::string_view::npos && mnemonic.find("f64") != std::string_view::npos;
  Decoded d;
  if (starts_with_any(op, {"vldm", "vstm", "vpush", "vpop"})) {
    d.kind = C::kMemoryMultiple;
    d.words = list_words(operands);
  } else if (starts_with_any(op, {"vldr", "vstr"})) {
    d.kind = C::kMemory;
    d.literal = operands.find("[pc") != std::string_view::npos;
  } else if (starts_with_any(
                 op, {"vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms"})) {
    d.kind = dbl ? C::kFpDoubleMultiplyAccumulate : C::kFpMultiplyAccumulate;
  } else if (starts_with_any(op, {"vdiv", "vsqrt"})) {
    d.kind = dbl ? C::kFpDoubleDivide : C::kFpDivide;
  } else if (starts_with_any(op, {"vmul", "vnmul", "vadd", "vsub"})) {
    d.kind = dbl ? C::kFpDoubleArithmetic : C::kFpArithmetic;
  } else if (starts_with(op, "vmov") && std::count(operands.begin(), operands.end(), ',') >= 2) {
    d.kind = C::kFpTransferPair;  // two core registers and one d or two s registers
  } else {
    d.kind = C::kFpSimple;
  }
  return d;
}

std::uint32_t hex(std::string_view s) {
  if (starts_with(s, "0x")) s.remove_prefix(2);
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value, 16);
  if (error != std::errc()) throw std::runtime_error("not a hex number: " + std::string(s));
  (void)end;
  return value;
}

bool is_hex_halfword(std::string_view s) {
  return s.size() == 4 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string_view next_word(std::string_view& s) {
  const auto begin = s.find_first_not_of(' ');
  if (begin == std::string_view::npos) return s = {}, std::string_view{};
  s.remove_prefix(begin);
  const auto end = std::min(s.find(' '), s.size());
  const std::string_view word = s.substr(0, end);
  s.remove_prefix(end);
  return word;
}

void add_one(SectionMix& mix, const Decoded& d, double times) {
  mix.counts[static_cast<int>(d.kind)] += times;
  if (d.kind == C::kMemoryMultiple) mix.multiple_words += times * d.words;
  if (d.literal) mix.literal_loads += times;
}

}  // namespace

double SectionMix::instructions() const {
  double sum = 0;
  for (double c : counts) sum += c;
  return sum;
}

SectionMix& SectionMix::operator+=(const SectionMix& other) {
  for (int i = 0; i < kInstructionClasses; ++i) counts[i] += other.counts[i];
  multiple_words += other.multiple_words;
  taken_branches += other.taken_branches;
  literal_loads += other.literal_loads;
  return *this;
}

Decoded classify(std::string_view mnemonic, std::string_view operands) {
  const auto first = operands.find_first_not_of(' ');
  operands = first == std::string_view::npos ? std::string_view{} : operands.substr(first);
  if (starts_with(mnemonic, "v")) return classify_fp(mnemonic, operands);
  const std::string_view m = without_width(mnemonic);
  Decoded d;
  if (is_branch(m)) {
    d.kind = C::kBranch;
    d.transfers_control = true;
    return d;
  }
  if (starts_with_any(m, {"ldrd", "strd"})) {
    d.kind = C::kMemoryDouble;
  } else if (starts_with_any(m, {"ldm", "stm", "push", "pop"})) {
    d.kind = C::kMemoryMultiple;
    d.words = list_words(operands);
    d.transfers_control = starts_with_any(m, {"ldm", "pop"}) && names_pc(operands);
  } else if (starts_with_any(m, {"ldr", "str"})) {
    d.kind = C::kMemory;
    d.literal = operands.find("[pc") != std::string_view::npos;
    d.transfers_control = starts_with(m, "ldr") && starts_with(operands, "pc");
  } else if (starts_with(m, "mul")) {
    d.kind = C::kMultiply;
  } else if (starts_with_any(m, {"mla", "mls"})) {
    d.kind = C::kMultiplyAccumulate;
  } else if (starts_with_any(m, {"umull", "smull", "umlal", "smlal", "umaal", "smul", "smla",
                                 "smmul", "smmla", "smuad", "smlad", "smusd", "smlsd"})) {
    d.kind = C::kMultiplyLong;
  } else if (starts_with_any(m, {"sdiv", "udiv"})) {
    d.kind = C::kDivide;
  } else {
    d.transfers_control = starts_with(operands, "pc,");  // mov pc, add pc
  }
  return d;
}

void ExecLogReader::line(std::string_view text) {
  if (starts_with(text, "Trace ")) return executed(text);
  if (starts_with(text, "0x")) return instruction(text);
  if (starts_with(text, "IN:")) {
    translated_ = Block{};
    in_block_ = true;
  } else if (text.empty()) {
    in_block_ = false;
  } else if (starts_with(text, "Stopped execution of TB chain")) {
    if (last_ != nullptr) uncount_from(last_->pc);  // it did not start
    if (pending_mark_ != Mark::kNone && marked_block_ == last_) pending_mark_ = Mark::kNone;
    last_ = nullptr;
  } else if (const auto at = text.find("rewound execution of TB to ");
             at != std::string_view::npos) {
    uncount_from(hex(text.substr(at + 27, 8)));
    last_ = nullptr;
  }
}

void ExecLogReader::instruction(std::string_view text) {
  if (!in_block_) return;
  std::string_view rest = text;
  const std::uint32_t address = hex(next_word(rest).substr(0, 10));
  next_word(rest);  // the first halfword
  std::string_view mnemonic = next_word(rest);
  int size = 2;
  if (is_hex_halfword(mnemonic)) {
    mnemonic = next_word(rest);
    size = 4;
  }
  Decoded d = classify(mnemonic, rest);
  if (d.kind == C::kMemory && !translated_.decoded.empty()) {
    const C before = translated_.decoded.back().kind;
    if (before == C::kMemory || before == C::kMemoryPipelined || before == C::kMemoryDouble)
      d.kind = C::kMemoryPipelined;
  }
  if (translated_.addresses.empty()) translated_.pc = address;
  translated_.addresses.push_back(address);
  translated_.decoded.push_back(d);
  translated_.fall_through = address + size;
  add_one(translated_.mix, d, 1);
}

void ExecLogReader::executed(std::string_view text) {
  const auto open = text.find('['), close = text.find(']');
  if (open == std::string_view::npos || close == std::string_view::npos) return;
  std::string_view fields = text.substr(open + 1, close - open - 1);  // cs_base/pc/flags/cflags
  std::uint32_t f[4] = {};
  for (int i = 0; i < 4; ++i) {
    const auto slash = fields.find('/');
    f[i] = hex(fields.substr(0, slash));
    fields = slash == std::string_view::npos ? std::string_view{} : fields.substr(slash + 1);
  }
  const Key key{f[1], f[2], f[3]};
  if (!translated_.addresses.empty() && translated_.pc == key.pc) {
    blocks_[key] = std::move(translated_);
    translated_ = Block{};
  }
  const auto found = blocks_.find(key);
  if (found == blocks_.end()) {
    throw std::runtime_error("the exec log runs a block at " + std::to_string(key.pc) +
                             " it never translated");
  }
  if (last_ != nullptr && last_->decoded.back().transfers_control &&
      key.pc != last_->fall_through) {
    pending_.taken_branches += 1;
  }
  if (pending_mark_ != Mark::kNone) apply_mark();
  const Block& block = found->second;
  if (in_step_) {
    pending_ += block.mix;
    step_count_ += block.mix.instructions();
  }
  last_ = &block;
  const std::string_view symbol = text.substr(std::min(close + 2, text.size()));
  if (symbol == "hst_mix_step_begins") pending_mark_ = Mark::kStepBegins;
  if (symbol == "hst_mix_step_ends") pending_mark_ = Mark::kStepEnds;
  if (symbol == "hst_mix_iteration_mark") pending_mark_ = Mark::kIteration;
  if (pending_mark_ != Mark::kNone) marked_block_ = &block;
}

// The last block executed only the instructions before `address`.
void ExecLogReader::uncount_from(std::uint32_t address) {
  if (last_ == nullptr || !in_step_) return;
  for (std::size_t i = 0; i < last_->addresses.size(); ++i) {
    if (last_->addresses[i] < address) continue;
    add_one(pending_, last_->decoded[i], -1);
    step_count_ -= 1;
  }
}

// A mark takes effect once its block has run: QEMU may stop before it.
void ExecLogReader::apply_mark() {
  const Mark mark = pending_mark_;
  pending_mark_ = Mark::kNone;
  if (mark == Mark::kStepBegins) {
    in_step_ = true;
    pending_ = SectionMix{};
    marks_ = 0;
    step_count_ = 0;
    return;
  }
  if (!in_step_) return;
  if (mark == Mark::kIteration) {
    (marks_++ > 0 ? mix_.iterations : mix_.fixed) += pending_;
  } else {
    mix_.fixed += pending_;
    mix_.step_instructions.push_back(step_count_);
    in_step_ = false;
  }
  pending_ = SectionMix{};
}

}  // namespace hst::embedded
