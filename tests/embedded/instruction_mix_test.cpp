// The instruction mix from QEMU's exec log, on a log written by hand in
// QEMU 7.2's format, and the cycle model on a mix of known counts.
#include "embedded/host/instruction_mix.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "embedded/host/cycle_model.hpp"

namespace hst::embedded {
namespace {

using C = InstructionClass;

double count(const SectionMix& m, C c) { return m.counts[static_cast<int>(c)]; }

TEST(InstructionMix, ClassifiesAsTheCycleTablesGroup) {
  EXPECT_EQ(classify("ldr.w", "r3, [r2, #0xd88]").kind, C::kMemory);
  EXPECT_TRUE(classify("ldr", "r3, [pc, #0x14]").literal);
  EXPECT_EQ(classify("ldrd", "r0, r1, [r3]").kind, C::kMemoryDouble);
  const Decoded pop = classify("pop.w", "{r4, r5, r6, pc}");
  EXPECT_EQ(pop.kind, C::kMemoryMultiple);
  EXPECT_EQ(pop.words, 4);
  EXPECT_TRUE(pop.transfers_control);
  EXPECT_FALSE(classify("push", "{r4, lr}").transfers_control);
  EXPECT_EQ(classify("vpush", "{d8, d9}").words, 4);
  for (const char* branch : {"b", "bl", "bx", "bls", "blt", "beq.w", "cbz", "cbnz", "tbb"}) {
    EXPECT_EQ(classify(branch, "r0").kind, C::kBranch) << branch;
    EXPECT_TRUE(classify(branch, "r0").transfers_control) << branch;
  }
  for (const char* alu : {"bic", "bics", "bfi", "mov.w", "it", "addle.w", "uadd8"}) {
    EXPECT_EQ(classify(alu, "r0, r1").kind, C::kAlu) << alu;
  }
  EXPECT_EQ(classify("mla", "r0, r1, r2, r3").kind, C::kMultiplyAccumulate);
  EXPECT_EQ(classify("umull", "r0, r1, r2, r3").kind, C::kMultiplyLong);
  EXPECT_EQ(classify("vfma.f32", "s0, s1, s2").kind, C::kFpMultiplyAccumulate);
  EXPECT_EQ(classify("vmul.f32", "s0, s1, s2").kind, C::kFpArithmetic);
  EXPECT_EQ(classify("vdiv.f64", "d0, d1, d2").kind, C::kFpDoubleDivide);
  EXPECT_EQ(classify("vmov", "r0, r1, d0").kind, C::kFpTransferPair);
  EXPECT_EQ(classify("vmovle.f32", "s0, s1").kind, C::kFpSimple);
  EXPECT_EQ(classify("vldr", "s15, [pc, #8]").kind, C::kMemory);
}

// A step with two iterations: the loop block runs three times (taken,
// taken, then falling through), QEMU stops once before a block and rewinds
// another after its first instruction.
constexpr const char* kLog = R"(----------------
IN: main
0x00000100:  f7ff fffe  bl       #0x200

Trace 0: 0x7f0000000100 [00000000/00000100/00000110/ff020200] main
----------------
IN: hst_mix_step_begins
0x00000200:  4770       bx       lr

Trace 0: 0x7f0000000200 [00000000/00000200/00000110/ff020200] hst_mix_step_begins
----------------
IN: main
0x00000104:  6813       ldr      r3, [r2]
0x00000106:  6854       ldr      r4, [r2, #4]
0x00000108:  4b05       ldr      r3, [pc, #0x14]
0x0000010a:  f7ff fffe  bl       #0x300

Trace 0: 0x7f0000000300 [00000000/00000104/00000110/ff020200] main
----------------
IN: hst_mix_iteration_mark
0x00000300:  bf00       nop
0x00000302:  4770       bx       lr

Trace 0: 0x7f0000000400 [00000000/00000300/00000110/ff020200] hst_mix_iteration_mark
----------------
IN: main
0x0000010e:  3301       adds     r3, #1
0x00000110:  2b0a       cmp      r3, #0xa
0x00000112:  d1fc       bne      #0x10e

Trace 0: 0x7f0000000500 [00000000/0000010e/00000110/ff020200] main
Trace 0: 0x7f0000000500 [00000000/0000010e/00000110/ff020200] main
Stopped execution of TB chain before 0x7f0000000500 [0000010e] main
Trace 0: 0x7f0000000500 [00000000/0000010e/00000110/ff020200] main
Trace 0: 0x7f0000000500 [00000000/0000010e/00000110/ff020200] main
cpu_io_recompile: rewound execution of TB to 00000110
----------------
IN: main
0x00000110:  2b0a       cmp      r3, #0xa
0x00000112:  d1fc       bne      #0x10e

Trace 0: 0x7f0000000600 [00000000/00000110/00000110/ff038201] main
----------------
IN: main
0x00000114:  f7ff fffe  bl       #0x300

Trace 0: 0x7f0000000700 [00000000/00000114/00000110/ff020200] main
Trace 0: 0x7f0000000400 [00000000/00000300/00000110/ff020200] hst_mix_iteration_mark
----------------
IN: main
0x00000118:  2000       movs     r0, #0
0x0000011a:  f7ff fffe  bl       #0x400

Trace 0: 0x7f0000000800 [00000000/00000118/00000110/ff020200] main
----------------
IN: hst_mix_step_ends
0x00000400:  4770       bx       lr

Trace 0: 0x7f0000000900 [00000000/00000400/00000110/ff020200] hst_mix_step_ends
Trace 0: 0x7f0000000100 [00000000/00000100/00000110/ff020200] main
)";

TEST(InstructionMix, CountsWhatAStepExecutedInItsParts) {
  ExecLogReader reader;
  std::istringstream in(kLog);
  for (std::string line; std::getline(in, line);) reader.line(line);
  const InstructionMix& mix = reader.mix();
  ASSERT_EQ(mix.step_instructions.size(), 1u);
  // A mark's own block belongs to the part before it. 4 and the first
  // mark's 2; the loop 3 + 3 + 1 (rewound) + 2, its bl and the second
  // mark's 2; then 2 and the end mark's 1.
  EXPECT_EQ(mix.step_instructions[0], 4 + 2 + 9 + 1 + 2 + 2 + 1);
  EXPECT_EQ(mix.iterations.instructions(), 9 + 1 + 2);
  EXPECT_EQ(mix.fixed.instructions(), 4 + 2 + 2 + 1);
  EXPECT_EQ(count(mix.fixed, C::kMemory), 1);
  EXPECT_EQ(count(mix.fixed, C::kMemoryPipelined), 2);  // each after another load
  EXPECT_EQ(mix.fixed.literal_loads, 1);
  // Taken in the iterations: bne twice (the stopped block ran later, to the
  // same place), the bl into the second mark and its return; the rewound
  // bne did not run and the last one fell through.
  EXPECT_EQ(mix.iterations.taken_branches, 2 + 1 + 1);
  EXPECT_EQ(count(mix.iterations, C::kBranch), 3 + 1 + 1);
  // In the rest: the calls of the first mark and of the end mark, and their returns.
  EXPECT_EQ(mix.fixed.taken_branches, 4);
}

TEST(InstructionMix, ABlockNeverTranslatedIsAnError) {
  ExecLogReader reader;
  EXPECT_THROW(reader.line("Trace 0: 0x7f00 [00000000/00000100/00000110/ff020200] main"),
               std::runtime_error);
}

TEST(CycleModel, CortexM4CyclesFromTheCounts) {
  SectionMix m;
  m.counts[static_cast<int>(C::kAlu)] = 10;
  m.counts[static_cast<int>(C::kMemory)] = 4;
  m.counts[static_cast<int>(C::kMemoryPipelined)] = 2;
  m.counts[static_cast<int>(C::kMemoryMultiple)] = 1;
  m.multiple_words = 3;
  m.counts[static_cast<int>(C::kFpMultiplyAccumulate)] = 2;
  m.taken_branches = 2;
  m.literal_loads = 1;
  const Cycles c = cycles_of(m, cycle_model("cortex-m4f"));
  const double issue = 10 + 4 * 2 + 2 * 1 + (1 + 3) + 2 * 3;  // 30
  EXPECT_DOUBLE_EQ(c.nominal, issue + 2 * 2);                 // refill 2
  EXPECT_DOUBLE_EQ(c.pessimistic, issue + 2 * 3 + (2 + 1) * 5);
  m.counts[static_cast<int>(C::kFpDoubleArithmetic)] = 1;  // no double FPU on the M4F
  EXPECT_THROW(cycles_of(m, cycle_model("cortex-m4f")), std::runtime_error);
  EXPECT_NO_THROW(cycles_of(m, cycle_model("cortex-m7")));
}

}  // namespace
}  // namespace hst::embedded
