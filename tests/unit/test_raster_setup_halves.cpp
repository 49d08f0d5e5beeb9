// The triangle set-up's short gradient paths in the 32-bit forms (as ARMv6-M and ARMv7-M
// compile them: 64-bit products from halves, the multiply-accumulate of fx__grad_rnd in
// 32-bit words): setup_fast_cases.h against the exact definitions.
#define FX_MUL64_HALVES 1
#include "setup_fast_cases.h"

static_assert(FX_MUL_HALVES, "the 32-bit forms");

TEST(RasterSetupHalves, GradRndIsGradScaled) { setup_fast::check_grad_rnd(41, 400000); }
TEST(RasterSetupHalves, GradRndTies) { setup_fast::check_grad_rnd_ties(43); }
TEST(RasterSetupHalves, GradFastIsGrad) { setup_fast::check_grad_fast(42, 400000); }
TEST(RasterSetupHalves, TexelCoords) { setup_fast::check_texel_coords(44, 1000000); }
