// test_arith_line.cpp — test_arith.cpp's checks on the other first estimate of the
// reciprocals: the line and two Newton steps that replace the 512-byte table where neither
// the perspective divides nor the fast forms are built (the minimal configuration,
// fx_arith.h). The exact reciprocals must give the same bits from it.
#define FX_CONFIG_FAST_PATHS 0
#define FX_CONFIG_PERSPECTIVE 0
#define FX_CONFIG_TEXTURE 0
#include "test_arith.cpp"

static_assert(!FX__RECIP_TABLE, "the line form");
