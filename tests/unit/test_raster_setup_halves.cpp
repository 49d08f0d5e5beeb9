// The triangle set-up's short paths in the 32-bit forms (as ARMv6-M and ARMv7-M compile
// them: 64-bit products from halves, the multiply-accumulate of fx__grad_rnd in 32-bit
// words, no 64-bit divide: the edge set-up's 32-bit paths): setup_fast_cases.h against the
// exact definitions, with the set-up compiled here from its source in those forms.
#define FX_MUL64_HALVES 1
#define FX_HAVE_DIV64 0
#include "setup_fast_cases.h"

extern "C" {
#include "math/fx_arith.c"
#include "raster/fx_setup.c"
}

static_assert(FX_MUL_HALVES && !FX_HAVE_DIV64, "the 32-bit forms");

TEST(RasterSetupHalves, GradRndIsGradScaled) { setup_fast::check_grad_rnd(41, 400000); }
TEST(RasterSetupHalves, GradRndTies) { setup_fast::check_grad_rnd_ties(43); }
TEST(RasterSetupHalves, GradFastIsGrad) { setup_fast::check_grad_fast(42, 400000); }
TEST(RasterSetupHalves, TexelCoords) { setup_fast::check_texel_coords(44, 1000000); }
TEST(RasterSetupHalves, TriSetupIsDefinition) { setup_fast::check_tri_setup(45, 300000); }
TEST(RasterSetupHalves, Recip32Div32) { setup_fast::check_recip32_div32(46, 3000000); }
TEST(RasterSetupHalves, RoundShift64Lo) { setup_fast::check_round_shift64_lo(47, 2000000); }
