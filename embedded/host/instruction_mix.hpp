// The executed instruction mix of a controller firmware's steps, from
// QEMU's exec log (-d in_asm,exec,nochain): each translated block's
// instructions sorted into the classes of the cycle model (cycle_model.hpp),
// counted at each execution of the block, with the taken branches and the
// literal loads. The firmware marks where a step begins and ends and each
// iteration of its solve (target_runtime.hpp), so that the mix splits into
// the iterations and the rest of a step, as the bound does.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hst::embedded {

enum class InstructionClass {
  kAlu,                   // data processing, moves, compares, IT, hints
  kBranch,                // B, BL, BX, CBZ, TBB, and whatever writes the PC
  kMemory,                // a load or store of one word or less, FP ones too
  kMemoryPipelined,       // the same right after another memory access
  kMemoryDouble,          // LDRD, STRD
  kMemoryMultiple,        // LDM, STM, PUSH, POP, VLDM, VSTM, VPUSH, VPOP
  kMultiply,              // MUL
  kMultiplyAccumulate,    // MLA, MLS
  kMultiplyLong,          // UMULL, SMULL, UMLAL, SMLAL and the DSP multiplies
  kDivide,                // SDIV, UDIV
  kFpSimple,              // VMOV, VABS, VNEG, VCMP, VCVT, VMRS, VMSR
  kFpTransferPair,        // VMOV between two core registers and the FPU
  kFpArithmetic,          // VADD, VSUB, VMUL, VNMUL in single precision
  kFpMultiplyAccumulate,  // VMLA, VMLS, VFMA, VFMS and their negations
  kFpDivide,              // VDIV, VSQRT
  kFpDoubleArithmetic,    // the same four in double (the M7's FPU)
  kFpDoubleMultiplyAccumulate,
  kFpDoubleDivide,
};
inline constexpr int kInstructionClasses = 18;

struct SectionMix {
  std::array<double, kInstructionClasses> counts{};
  double multiple_words = 0;  // the words LDM and the like move, over all of them
  double taken_branches = 0;  // control transfers that left the fall-through
  double literal_loads = 0;   // loads PC-relative: from flash on a part
  double instructions() const;
  SectionMix& operator+=(const SectionMix& other);
};

// One disassembled instruction as QEMU prints it: "ldr.w", "r3, [pc, #8]".
struct Decoded {
  InstructionClass kind = InstructionClass::kAlu;
  int words = 0;  // for kMemoryMultiple
  bool literal = false;
  bool transfers_control = false;
};
Decoded classify(std::string_view mnemonic, std::string_view operands);

struct InstructionMix {
  SectionMix fixed;                       // a step's instructions outside its iterations
  SectionMix iterations;                  // between a solve's first and last iteration mark
  std::vector<double> step_instructions;  // each marked step's count, to check
};

// Reads the log line by line. Blocks are keyed by their guest PC, flags and
// compile flags; a block QEMU stopped before executing, or rewound, counts
// only what it executed.
class ExecLogReader {
 public:
  void line(std::string_view text);
  const InstructionMix& mix() const { return mix_; }

 private:
  struct Block {
    std::uint32_t pc = 0;
    std::vector<std::uint32_t> addresses;  // of each instruction
    std::vector<Decoded> decoded;
    std::uint32_t fall_through = 0;  // the address after its last instruction
    SectionMix mix;                  // all of it executed once
  };
  struct Key {
    std::uint32_t pc, flags, cflags;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return (std::size_t{k.pc} << 20) ^ (std::size_t{k.flags} << 8) ^ k.cflags;
    }
  };

  void instruction(std::string_view text);
  void executed(std::string_view text);
  void uncount_from(std::uint32_t address);
  void apply_mark();
  enum class Mark { kNone, kStepBegins, kStepEnds, kIteration };

  std::unordered_map<Key, Block, KeyHash> blocks_;
  Block translated_;  // the last block printed, executed next
  bool in_block_ = false;
  const Block* last_ = nullptr;  // the block executed last, while its end is open
  SectionMix pending_;           // since the last mark
  Mark pending_mark_ = Mark::kNone;
  const Block* marked_block_ = nullptr;
  bool in_step_ = false;
  int marks_ = 0;  // iteration marks in this step
  double step_count_ = 0;
  InstructionMix mix_;
};

}  // namespace hst::embedded
