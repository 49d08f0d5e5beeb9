// The triangle set-up's short gradient paths in the host's forms (64-bit products):
// setup_fast_cases.h against the exact definitions. test_raster_setup_halves.cpp runs
// the same cases in the 32-bit forms.
#include "setup_fast_cases.h"

TEST(RasterSetupFast, GradRndIsGradScaled) { setup_fast::check_grad_rnd(31, 400000); }
TEST(RasterSetupFast, GradRndTies) { setup_fast::check_grad_rnd_ties(33); }
TEST(RasterSetupFast, GradFastIsGrad) { setup_fast::check_grad_fast(32, 400000); }
TEST(RasterSetupFast, TexelCoords) { setup_fast::check_texel_coords(34, 1000000); }
TEST(RasterSetupFast, TriSetupIsDefinition) { setup_fast::check_tri_setup(35, 300000); }
TEST(RasterSetupFast, Recip32Div32) { setup_fast::check_recip32_div32(36, 3000000); }
TEST(RasterSetupFast, RoundShift64Lo) { setup_fast::check_round_shift64_lo(37, 2000000); }
